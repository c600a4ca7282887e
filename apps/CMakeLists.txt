find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)

# The pipeline and scenario files, a library so that tests drive them directly.
add_library(crackmesh_app STATIC scenario.cpp pipeline.cpp report.cpp json_out.cpp sif.cpp grow.cpp grow_report.cpp)
target_include_directories(crackmesh_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(crackmesh_app PUBLIC geometry surface cracks fracture volume nlohmann_json::nlohmann_json PRIVATE yaml-cpp)

configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/version.h @ONLY)
add_executable(crackmesh
  main.cpp
  cmd_quality.cpp
  cmd_convert.cpp
  cmd_validate.cpp
  cmd_volume.cpp
  cmd_improve.cpp
  cmd_cad.cpp
  cmd_run.cpp
  cmd_sif.cpp
  cmd_grow.cpp
  cmd_remesh.cpp
)
target_include_directories(crackmesh PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(crackmesh PRIVATE crackmesh_app CLI11::CLI11)
