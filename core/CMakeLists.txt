# libhemirad: the engine. C++17, Embree 3, GLM, TBB; no VTK.
add_library(hemirad_core STATIC
  src/centroid_tree.cpp
  src/batch.cpp
  src/direct_light.cpp
  src/criteria.cpp
  src/distribution.cpp
  src/hemisphere_neighbours.cpp
  src/hemisphere_sampler.cpp
  src/memory.cpp
  src/philox_points.cpp
  src/sobol_points.cpp
  src/ray_plan.cpp
  src/ray_caster.cpp
  src/geometry_checks.cpp
  src/view_factors.cpp
  src/sampling.cpp
  src/scene.cpp
  src/settings.cpp
  src/shooting_estimator.cpp
  src/bidirectional_estimator.cpp
  src/solver.cpp
  src/spherical_triangle.cpp
  src/strategy.cpp
  src/tone_map.cpp
  src/uniform_sampler.cpp)
add_library(HemiRad::core ALIAS hemirad_core)
target_include_directories(hemirad_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hemirad_core PUBLIC glm::glm TBB::tbb PRIVATE embree)
target_compile_options(hemirad_core PRIVATE -Wall -Wextra)
