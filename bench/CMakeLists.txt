# Benchmarks. Ratios measured in one run; see bench/README.md.
add_executable(hemirad_bench_engine_overhead engine_overhead.cpp)
target_link_libraries(hemirad_bench_engine_overhead PRIVATE hemirad_core embree TBB::tbb)
target_include_directories(hemirad_bench_engine_overhead PRIVATE ${CMAKE_SOURCE_DIR}/tests/core)
# The suspicious-geometry checks (core/src/geometry_checks.h) as a share of
# the solve: it calls the engine's private detail::geometryWarnings.
add_executable(hemirad_bench_geometry_checks geometry_checks.cpp)
target_link_libraries(hemirad_bench_geometry_checks PRIVATE hemirad_core)
target_include_directories(hemirad_bench_geometry_checks PRIVATE ${CMAKE_SOURCE_DIR}/tests/core)
if(HEMIRAD_BUILD_TESTING)
  # A quick run under the bench label: it checks the program works, not a speed.
  add_test(NAME bench.engine_overhead.quick COMMAND hemirad_bench_engine_overhead 200000 1)
  set_tests_properties(bench.engine_overhead.quick PROPERTIES LABELS bench TIMEOUT 300)
  # Checks the program works (and the timed checks say what the solves said), not a speed.
  add_test(NAME bench.geometry_checks.quick COMMAND hemirad_bench_geometry_checks 20000 1)
  set_tests_properties(bench.geometry_checks.quick PROPERTIES LABELS bench TIMEOUT 300)
  if(HEMIRAD_BUILD_PARAVIEW)
    # bench/run.sh --quick into the build tree: runs the whole pipeline, checks
    # it works (not a speed), keeps the committed results untouched.
    add_test(NAME bench.quick COMMAND ${CMAKE_SOURCE_DIR}/bench/run.sh --quick ${CMAKE_BINARY_DIR}/bench-quick)
    set_tests_properties(bench.quick PROPERTIES LABELS bench TIMEOUT 900 RUN_SERIAL TRUE)
  endif()
endif()

# The programs below that read .vtp scenes or the Cornell box use the VTK
# adapter (hemirad::adapter::buildScene, filters/HemiRadSceneBuilder.h) from
# the filters library, HemiRad::Filters.
function(hemirad_bench_uses_filters target)
  target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR}/filters)
  target_link_libraries(${target} PRIVATE HemiRad::Filters)
endfunction()

# The reference solver reads .vtp scenes through the VTK adapter.
if(HEMIRAD_BUILD_PARAVIEW)
  add_executable(hemirad_reference reference_solver.cpp)
  hemirad_bench_uses_filters(hemirad_reference)
  target_link_libraries(hemirad_reference PRIVATE hemirad_core TBB::tbb VTK::IOXML VTK::CommonDataModel)
endif()

# Google Benchmark micro-kernels of the engine (libbenchmark-dev): sampling,
# subdivision, criteria, tracing. Public headers of hemirad_core only.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(hemirad_bench_micro_kernels micro_kernels.cpp)
  target_link_libraries(hemirad_bench_micro_kernels PRIVATE hemirad_core benchmark::benchmark)
  target_include_directories(hemirad_bench_micro_kernels PRIVATE ${CMAKE_SOURCE_DIR}/tests/core)
  if(HEMIRAD_BUILD_TESTING)
    # Every kernel once, briefly: checks the program works, not a speed.
    add_test(NAME bench.micro_kernels.quick
             COMMAND hemirad_bench_micro_kernels --benchmark_min_time=0.001)
    set_tests_properties(bench.micro_kernels.quick PROPERTIES LABELS bench TIMEOUT 300)
  endif()
else()
  message(STATUS "Google Benchmark not found: hemirad_bench_micro_kernels is not built")
endif()

# The VTK-only baseline: the same uniform shooting with first hits from
# vtkStaticCellLocator, vtkCellLocator (VTK::CommonDataModel), vtkOBBTree
# (VTK::FiltersGeneral) and vtkModifiedBSPTree (VTK::FiltersFlowPaths in
# ParaView 5.11), against the engine on the same triangles and rays.
if(HEMIRAD_BUILD_PARAVIEW)
  add_executable(hemirad_bench_vtk_baseline vtk_baseline.cpp)
  hemirad_bench_uses_filters(hemirad_bench_vtk_baseline)
  target_include_directories(hemirad_bench_vtk_baseline PRIVATE ${CMAKE_SOURCE_DIR}/tests/core)
  target_link_libraries(hemirad_bench_vtk_baseline PRIVATE hemirad_core TBB::tbb VTK::IOXML
                        VTK::CommonDataModel VTK::FiltersFlowPaths VTK::FiltersGeneral)
  if(HEMIRAD_BUILD_TESTING)
    # A quick run under the bench label: it checks the program works (and that
    # the reliable locators miss no ray in the closed furnace), not a speed.
    add_test(NAME bench.vtk_baseline.quick
             COMMAND hemirad_bench_vtk_baseline 20000 1 ${CMAKE_SOURCE_DIR}/data/cornell_box_r4.vtp)
    set_tests_properties(bench.vtk_baseline.quick PROPERTIES LABELS bench TIMEOUT 300)
  endif()
endif()

# Scaling with the mesh (Cornell box resolutions) and with the threads: build
# time, time per ray at 1 and 2 threads, peak memory per patch (bench/run.sh
# runs one process per resolution).
if(HEMIRAD_BUILD_PARAVIEW)
  add_executable(hemirad_bench_scaling scaling.cpp)
  hemirad_bench_uses_filters(hemirad_bench_scaling)
  target_link_libraries(hemirad_bench_scaling PRIVATE hemirad_core TBB::tbb VTK::CommonDataModel)
  if(HEMIRAD_BUILD_TESTING)
    # Checks the program works (and 1 and 2 threads agree bitwise), not a speed.
    add_test(NAME bench.scaling.quick COMMAND hemirad_bench_scaling 3 20000 VisibleSurface)
    set_tests_properties(bench.scaling.quick PROPERTIES LABELS bench TIMEOUT 300)
  endif()
endif()
