find_package(OpenCASCADE REQUIRED)

add_library(surface
  src/surface.cpp
  src/cad.cpp
)
add_library(crackmesh::surface ALIAS surface)
target_include_directories(surface
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src)
target_include_directories(surface SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(surface PUBLIC geometry PRIVATE TKSTEP TKIGES TKXSBase TKShHealing TKMesh TKTopAlgo TKBRep
  TKGeomAlgo TKGeomBase TKG3d TKG2d TKMath TKernel)
set_target_properties(surface PROPERTIES OUTPUT_NAME crackmesh_surface POSITION_INDEPENDENT_CODE ON)
