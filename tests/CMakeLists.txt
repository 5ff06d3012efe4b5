find_package(GTest REQUIRED)

add_executable(hemirad_core_tests
  core/test_sampling.cpp
  core/test_points.cpp
  core/test_variance_reduction.cpp
  core/test_target_error.cpp
  core/test_view_factors.cpp
  core/test_scene.cpp
  core/test_solver.cpp
  core/test_hemisphere.cpp
  core/test_strategies.cpp
  core/test_ray_plan.cpp
  core/test_distributed.cpp
  core/test_checksums.cpp
  core/test_spherical_inversion.cpp
  core/test_settings.cpp
  core/test_memory_tone_map.cpp)
target_link_libraries(hemirad_core_tests PRIVATE hemirad_core GTest::gtest GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(hemirad_core_tests PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)

if(HEMIRAD_BUILD_PARAVIEW)
  add_subdirectory(filters)
  add_subdirectory(python)
endif()

# A short libFuzzer run (about a minute, clang build in build-fuzz/): bad
# bytes must be rejected cleanly, results finite, energy conserved. A fixed
# seed and count of inputs, so that it is the same run on every machine; look
# for new findings with scripts/fuzz.sh --seconds N (DEVELOPING.md).
find_program(HEMIRAD_CLANGXX clang++)
if(HEMIRAD_CLANGXX AND NOT HEMIRAD_SANITIZE AND NOT HEMIRAD_FUZZ)
  add_test(NAME fuzz.short COMMAND ${CMAKE_SOURCE_DIR}/scripts/fuzz.sh --runs 100000 -seed=1)
  set_tests_properties(fuzz.short PROPERTIES LABELS fuzz TIMEOUT 900 RUN_SERIAL TRUE)
endif()

# Formatting (.clang-format) of every C++ file and the size of every function
# in core/ and filters/ (at most 100 lines): scripts/lint.py.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME lint COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/lint.py)
  set_tests_properties(lint PROPERTIES LABELS lint TIMEOUT 300)
endif()
