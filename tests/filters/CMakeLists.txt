# C++ tests of the VTK layer (label filters): vtkHemisphereRadiosity and
# vtkCornellBoxSource through their public API, and the scene builder
# (hemirad::adapter::buildScene, filters/HemiRadSceneBuilder.h), linked like
# bench/ links the filters library, with the engine (hemirad_core) for its
# settings table and tone map.
add_executable(hemirad_filter_tests test_hemisphere_radiosity.cpp test_error_report.cpp
                                    test_polygons.cpp test_input_checks.cpp)
target_include_directories(hemirad_filter_tests PRIVATE ${CMAKE_SOURCE_DIR}/filters)
target_link_libraries(hemirad_filter_tests PRIVATE HemiRad::Filters hemirad_core VTK::CommonCore
                      VTK::CommonDataModel VTK::CommonExecutionModel GTest::gtest GTest::gtest_main)
gtest_discover_tests(hemirad_filter_tests PROPERTIES LABELS filters DISCOVERY_TIMEOUT 60)
