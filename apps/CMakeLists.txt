find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/version.h @ONLY)
add_executable(crackmesh
  main.cpp
  cmd_quality.cpp
  cmd_convert.cpp
  cmd_validate.cpp
  cmd_volume.cpp
  cmd_improve.cpp
  cmd_cad.cpp
)
target_include_directories(crackmesh PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(crackmesh PRIVATE geometry surface cracks volume CLI11::CLI11 nlohmann_json::nlohmann_json)
