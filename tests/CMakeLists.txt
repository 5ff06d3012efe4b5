find_package(GTest REQUIRED)

add_executable(hemirad_core_tests
  core/test_sampling.cpp
  core/test_scene.cpp
  core/test_solver.cpp
  core/test_hemisphere.cpp
  core/test_strategies.cpp
  core/test_ray_plan.cpp)
target_link_libraries(hemirad_core_tests PRIVATE hemirad_core GTest::gtest GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(hemirad_core_tests PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)

if(HEMIRAD_BUILD_PARAVIEW)
  add_subdirectory(python)
endif()
