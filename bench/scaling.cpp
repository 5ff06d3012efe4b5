// Scaling with the mesh and the threads: the Cornell box at one resolution
// (19 r^2 patches, 38 r^2 triangles), built once, solved at 1 and at 2
// threads with the same seed and budget (threshold 0: the whole budget is
// spent). Prints one CSV line (no header unless --header):
//
//   hemirad_bench_scaling RESOLUTION RAYS STRATEGY    (or --header)
//
// Columns: the scene build (Embree BVH and patch tables) time, time per
// transport ray at 1 and 2 threads and their ratio, and the engine's peak
// memory: the resident-set high-water mark of the scene build and the
// solves, above what the process held before them (the VTK source and the
// scene description), in bytes per patch. One resolution per process, so the
// high-water mark is this run's. The two thread counts give bitwise the same
// radiosity (checked here: the program fails otherwise).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "HemiRadSceneBuilder.h"
#include "hemirad/criteria.h"
#include "hemirad/scene.h"
#include "hemirad/solver.h"
#include "vtkCornellBoxSource.h"
#include "vtkNew.h"
#include "vtkPolyData.h"

using namespace hemirad;

namespace {

double since(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

// VmRSS or VmHWM of this process, bytes.
double statusBytes(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::atof(line.c_str() + std::string(key).size()) * 1024.0;
  return 0.0;
}

// Resets the high-water mark to the current resident set (Linux clear_refs 5).
void resetPeak() { std::ofstream("/proc/self/clear_refs") << "5"; }

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--header") {
    std::printf(
        "resolution,triangles,patches,strategy,build_s,transport_rays,ns_per_ray_1t,"
        "ns_per_ray_2t,speedup_2t,engine_peak_mib,bytes_per_patch\n");
    return 0;
  }
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s RESOLUTION RAYS STRATEGY | --header\n", argv[0]);
    return 2;
  }
  const int resolution = std::atoi(argv[1]);
  const uint64_t rays = std::strtoull(argv[2], nullptr, 10);
  const std::string strategy = argv[3];

  vtkNew<vtkCornellBoxSource> source;
  source->SetResolution(resolution);
  source->Update();
  adapter::BuiltScene built = adapter::buildScene(source->GetOutput(), adapter::MaterialArrays{});
  const size_t triangles = built.description.triangles.size();

  resetPeak();
  const double before = statusBytes("VmRSS:");
  auto t0 = std::chrono::steady_clock::now();
  Scene scene(built.description);
  const double buildSeconds = since(t0);

  double nsPerRay[2] = {0, 0};
  uint64_t transport = 0;
  std::vector<glm::dvec3> radiosity[2];
  for (int t = 0; t < 2; ++t) {
    auto sampler = makeSampler(strategyNamed(strategy), CriterionOptions{}, HemisphereOptions{});
    SolverOptions o;
    o.rays = rays;
    o.seed = 7;
    o.threads = t + 1;
    o.convergenceThreshold = 0.0;
    o.maxIterations = 30;
    const SolverResult r = solve(scene, *sampler, o);
    nsPerRay[t] = 1e9 * r.seconds / static_cast<double>(r.transportRayCount);
    transport = r.transportRayCount;
    radiosity[t] = r.radiosity;
  }
  const double peak = statusBytes("VmHWM:") - before;
  if (radiosity[0] != radiosity[1]) {
    std::fprintf(stderr, "1 and 2 threads differ: the solve is not deterministic\n");
    return 1;
  }
  const size_t patches = scene.patchCount();
  std::printf("%d,%zu,%zu,%s,%.4f,%llu,%.1f,%.1f,%.3f,%.1f,%.0f\n", resolution, triangles, patches,
              strategy.c_str(), buildSeconds, static_cast<unsigned long long>(transport),
              nsPerRay[0], nsPerRay[1], nsPerRay[0] / nsPerRay[1], peak / (1024.0 * 1024.0),
              peak / static_cast<double>(patches));
  return 0;
}
