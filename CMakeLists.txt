cmake_minimum_required(VERSION 3.25)
project(crackmesh VERSION 0.1.0 DESCRIPTION "Tetrahedral meshing of cracked solids" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(CRACKMESH_BUILD_TESTS "Build the GoogleTest suites" ON)
# AddressSanitizer and UndefinedBehaviorSanitizer on everything built here (make
# test-sanitize; its own build folder).
option(CRACKMESH_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(CRACKMESH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets (tests/fuzz; clang only): everything instrumented for coverage, with
# AddressSanitizer and UndefinedBehaviorSanitizer (scripts/fuzz.sh).
option(CRACKMESH_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(CRACKMESH_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# CGAL: header-only use of the kernel; keep its configuration quiet.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)
find_package(pugixml REQUIRED)
find_package(OpenCASCADE REQUIRED)

# -Wno-restrict: GCC 12 reports false positives inside std::string (GCC bug 105329).
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()

# One library per folder: public headers in include/, sources and private headers in src/.
function(crackmesh_library name)
  add_library(${name} ${ARGN})
  add_library(crackmesh::${name} ALIAS ${name})
  target_include_directories(${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
    PRIVATE src)
  set_target_properties(${name} PROPERTIES OUTPUT_NAME crackmesh_${name} POSITION_INDEPENDENT_CODE ON)
endfunction()

add_subdirectory(geometry)
add_subdirectory(surface)
add_subdirectory(cracks)
add_subdirectory(volume)
add_subdirectory(apps)
add_subdirectory(samples)

# `cmake --install`: the four libraries, their public headers, and a CMake package, so that
# another project can find_package(crackmesh) and link crackmesh::volume alone.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS geometry surface cracks fracture volume EXPORT crackmeshTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(lib geometry surface cracks volume)
  install(DIRECTORY ${lib}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(EXPORT crackmeshTargets NAMESPACE crackmesh:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/crackmesh)
configure_package_config_file(cmake/crackmeshConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/crackmeshConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/crackmesh)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/crackmeshConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/crackmeshConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/crackmeshConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/crackmesh)
install(TARGETS crackmesh RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(CRACKMESH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CRACKMESH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
