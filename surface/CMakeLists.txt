crackmesh_library(surface
  src/surface.cpp
  src/cad.cpp
  src/remesh.cpp
  src/planar.cpp
  src/primitive.cpp
  src/cleanup.cpp
  src/face_map.cpp
  src/sizing.cpp
  src/feature_size.cpp
  src/sharp_edges.cpp
)
target_include_directories(surface SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_include_directories(surface PRIVATE ${PROJECT_SOURCE_DIR}/geometry/private)
target_link_libraries(surface PUBLIC geometry PRIVATE CGAL::CGAL TKSTEP TKIGES TKBO TKPrim TKXSBase TKShHealing TKMesh TKTopAlgo TKBRep
  TKGeomAlgo TKGeomBase TKG3d TKG2d TKMath TKernel)
