# libFuzzer harness (clang only; see scripts/fuzz.sh).
add_executable(hemirad_fuzz_solve fuzz_solve.cpp)
target_link_libraries(hemirad_fuzz_solve PRIVATE hemirad_core)
target_compile_options(hemirad_fuzz_solve PRIVATE -fsanitize=fuzzer)
target_link_options(hemirad_fuzz_solve PRIVATE -fsanitize=fuzzer)
