# A project of its own that uses one crackmesh stage as a library: after
#   cmake --install build --prefix PREFIX
# configure it with -DCMAKE_PREFIX_PATH=PREFIX. The tests build and run it.
cmake_minimum_required(VERSION 3.25)
project(crackmesh_library_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(crackmesh 0.1 REQUIRED)
add_executable(fill_cube fill_cube.cpp)
target_link_libraries(fill_cube PRIVATE crackmesh::volume)
