find_package(GTest REQUIRED)
find_package(nlohmann_json REQUIRED)
include(GoogleTest)

# Real CAD parts and independent checkers live beside the repository; tests that need
# them skip when the folder is absent.
get_filename_component(CRACKMESH_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

# Each test's limit: 600 s, or CRACKMESH_TEST_TIMEOUT where it is set before the call.
function(crackmesh_test name)
  if(NOT CRACKMESH_TEST_TIMEOUT)
    set(CRACKMESH_TEST_TIMEOUT 600)
  endif()
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${name} PRIVATE GTest::gtest_main geometry surface cracks fracture volume crackmesh_samples)
  target_compile_definitions(${name} PRIVATE
    CRACKMESH_SHARED_DIR="${CRACKMESH_SHARED_DIR}"
    CRACKMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CRACKMESH_BIN="$<TARGET_FILE:crackmesh>"
    CRACKMESH_MAKE_SURFACE="$<TARGET_FILE:make_surface>"
    CRACKMESH_MAKE_CAD_SAMPLES="$<TARGET_FILE:make_cad_samples>"
    CRACKMESH_MAKE_STRESS_PARTS="$<TARGET_FILE:make_stress_parts>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${CRACKMESH_TEST_TIMEOUT})
endfunction()

crackmesh_test(geometry_tests
  geometry/predicates_test.cpp
  geometry/intersect_test.cpp
  geometry/quality_test.cpp
  geometry/io_roundtrip_test.cpp
  geometry/io_errors_test.cpp
  geometry/surface_check_test.cpp
)
target_link_libraries(geometry_tests PRIVATE CGAL::CGAL)

crackmesh_test(volume_tests volume/validate_test.cpp volume/mesher_test.cpp volume/improve_test.cpp
  volume/aabb_tree_test.cpp)
crackmesh_test(surface_tests surface/surface_test.cpp surface/cad_test.cpp surface/stress_parts_test.cpp)
add_dependencies(surface_tests make_cad_samples make_stress_parts)
crackmesh_test(cracks_tests cracks/crack_spec_test.cpp cracks/insert_test.cpp cracks/growth_test.cpp
  cracks/curved_crack_test.cpp)
crackmesh_test(app_tests apps/cli_test.cpp apps/interop_test.cpp apps/limits_test.cpp)
target_link_libraries(app_tests PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(app_tests crackmesh make_surface)

# The growth tests run CalculiX nine times on meshes of 23-42k tets, some 50-60 s a solve on
# one core of this machine: 600 s is too close (Grow.PennyInItsPlane... hit it twice of three).
set(CRACKMESH_TEST_TIMEOUT 1500)
crackmesh_test(scenario_tests apps/scenario_test.cpp apps/sif_test.cpp apps/grow_test.cpp)
unset(CRACKMESH_TEST_TIMEOUT)
target_link_libraries(scenario_tests PRIVATE crackmesh_app nlohmann_json::nlohmann_json)
add_dependencies(scenario_tests crackmesh)

# The installed package works for another project (samples/library_example); not in a
# sanitizer build, whose libraries need the sanitizers' runtime in the other project too.
if(NOT CRACKMESH_SANITIZE)
  add_test(NAME Install.FindPackageAndLinkVolumeAlone
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_and_use.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(Install.FindPackageAndLinkVolumeAlone PROPERTIES TIMEOUT 600)
endif()
