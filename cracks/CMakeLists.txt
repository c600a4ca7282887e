add_library(cracks
  src/crack_spec.cpp
)
add_library(crackmesh::cracks ALIAS cracks)
target_include_directories(cracks
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src)
target_link_libraries(cracks PUBLIC geometry surface)
set_target_properties(cracks PROPERTIES OUTPUT_NAME crackmesh_cracks POSITION_INDEPENDENT_CODE ON)
