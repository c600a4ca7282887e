# libFuzzer targets (configure with clang and -DCRACKMESH_FUZZ=ON; scripts/fuzz.sh).
# fuzz_reader: the mesh readers; fuzz_scenario: the scenario parser; fuzz_step: the STEP entry.
add_executable(fuzz_reader fuzz_reader.cpp)
target_link_libraries(fuzz_reader PRIVATE geometry)
add_executable(fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(fuzz_scenario PRIVATE crackmesh_app)
add_executable(fuzz_step fuzz_step.cpp)
target_link_libraries(fuzz_step PRIVATE surface)
foreach(target fuzz_reader fuzz_scenario fuzz_step)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
