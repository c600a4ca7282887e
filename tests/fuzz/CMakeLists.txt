# libFuzzer targets (configure with clang and -DCRACKMESH_FUZZ=ON; scripts/fuzz.sh).
add_executable(fuzz_reader fuzz_reader.cpp)
target_link_libraries(fuzz_reader PRIVATE geometry)
target_link_options(fuzz_reader PRIVATE -fsanitize=fuzzer)
