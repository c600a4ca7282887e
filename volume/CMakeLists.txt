add_library(volume
  src/validate.cpp
)
add_library(crackmesh::volume ALIAS volume)
target_include_directories(volume
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src)
target_link_libraries(volume PUBLIC geometry)
set_target_properties(volume PROPERTIES OUTPUT_NAME crackmesh_volume POSITION_INDEPENDENT_CODE ON)
