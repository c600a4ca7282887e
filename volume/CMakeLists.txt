add_library(volume
  src/validate.cpp
  src/size_field.cpp
  src/aabb_tree.cpp
  src/input_check.cpp
  src/front_mesher.cpp
  src/advancing_front.cpp
  src/backtracking.cpp
  src/kernel_point.cpp
  src/improver.cpp
  src/smoothing.cpp
  src/edge_removal.cpp
  src/cavity_refill.cpp
)
add_library(crackmesh::volume ALIAS volume)
target_include_directories(volume
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src)
target_link_libraries(volume PUBLIC geometry)
set_target_properties(volume PROPERTIES OUTPUT_NAME crackmesh_volume POSITION_INDEPENDENT_CODE ON)
