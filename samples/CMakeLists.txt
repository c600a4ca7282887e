# Sample models and the small programs that make them.
add_library(crackmesh_samples STATIC structured_box.cpp surfaces.cpp)
target_include_directories(crackmesh_samples PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(crackmesh_samples PUBLIC geometry)

add_executable(make_box_mesh make_box_mesh.cpp)
target_link_libraries(make_box_mesh PRIVATE crackmesh_samples)

add_executable(make_surface make_surface.cpp)
target_link_libraries(make_surface PRIVATE crackmesh_samples)

# CAD sample parts (STEP), made with OpenCASCADE primitives and booleans.
add_executable(make_cad_samples make_cad_samples.cpp)
target_include_directories(make_cad_samples SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(make_cad_samples PRIVATE TKSTEP TKIGES TKXSBase TKFillet TKBO TKPrim TKTopAlgo TKBRep TKGeomAlgo
  TKGeomBase TKG3d TKG2d TKMath TKernel)

# Parts that stress the surface stage: thin walls, tiny edges, fillet chains, B-spline and
# periodic faces, poles and apexes, near-coincident faces, other length units.
add_executable(make_stress_parts make_stress_parts.cpp)
target_include_directories(make_stress_parts SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(make_stress_parts PRIVATE TKSTEP TKIGES TKXSBase TKOffset TKFillet TKBO TKPrim TKTopAlgo TKBRep
  TKGeomAlgo TKGeomBase TKG3d TKG2d TKMath TKernel)
