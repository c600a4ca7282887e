add_library(surface
  src/surface.cpp
)
add_library(crackmesh::surface ALIAS surface)
target_include_directories(surface
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src)
target_link_libraries(surface PUBLIC geometry)
set_target_properties(surface PROPERTIES OUTPUT_NAME crackmesh_surface POSITION_INDEPENDENT_CODE ON)
