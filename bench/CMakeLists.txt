# Benchmarks. Ratios measured in one run; see bench/README.md.
add_executable(hemirad_bench_engine_overhead engine_overhead.cpp)
target_link_libraries(hemirad_bench_engine_overhead PRIVATE hemirad_core embree TBB::tbb)
target_include_directories(hemirad_bench_engine_overhead PRIVATE ${CMAKE_SOURCE_DIR}/tests/core)
if(HEMIRAD_BUILD_TESTING)
  # A quick run under the bench label: it checks the program works, not a speed.
  add_test(NAME bench.engine_overhead.quick COMMAND hemirad_bench_engine_overhead 200000 1)
  set_tests_properties(bench.engine_overhead.quick PROPERTIES LABELS bench TIMEOUT 300)
  if(HEMIRAD_BUILD_PARAVIEW)
    # bench/run.sh --quick into the build tree: runs the whole pipeline, checks
    # it works (not a speed), keeps the committed results untouched.
    add_test(NAME bench.quick COMMAND ${CMAKE_SOURCE_DIR}/bench/run.sh --quick ${CMAKE_BINARY_DIR}/bench-quick)
    set_tests_properties(bench.quick PROPERTIES LABELS bench TIMEOUT 900 RUN_SERIAL TRUE)
  endif()
endif()

# The reference solver reads .vtp scenes through the VTK adapter.
if(HEMIRAD_BUILD_PARAVIEW)
  add_executable(hemirad_reference reference_solver.cpp ${CMAKE_SOURCE_DIR}/filters/HemiRadSceneBuilder.cxx)
  target_include_directories(hemirad_reference PRIVATE ${CMAKE_SOURCE_DIR}/filters)
  target_link_libraries(hemirad_reference PRIVATE hemirad_core TBB::tbb VTK::IOXML VTK::CommonDataModel)
endif()
