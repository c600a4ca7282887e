# Sample models and the small programs that make them.
add_library(crackmesh_samples STATIC structured_box.cpp surfaces.cpp)
target_include_directories(crackmesh_samples PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(crackmesh_samples PUBLIC geometry)

add_executable(make_box_mesh make_box_mesh.cpp)
target_link_libraries(make_box_mesh PRIVATE crackmesh_samples)

add_executable(make_surface make_surface.cpp)
target_link_libraries(make_surface PRIVATE crackmesh_samples)
