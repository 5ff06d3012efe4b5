# Benchmarks. Ratios measured in one run; see bench/README.md.
add_executable(hemirad_bench_engine_overhead engine_overhead.cpp)
target_link_libraries(hemirad_bench_engine_overhead PRIVATE hemirad_core embree TBB::tbb)
target_include_directories(hemirad_bench_engine_overhead PRIVATE ${CMAKE_SOURCE_DIR}/tests/core)
if(HEMIRAD_BUILD_TESTING)
  # A quick run under the bench label: it checks the program works, not a speed.
  add_test(NAME bench.engine_overhead.quick COMMAND hemirad_bench_engine_overhead 200000 1)
  set_tests_properties(bench.engine_overhead.quick PROPERTIES LABELS bench TIMEOUT 300)
endif()
