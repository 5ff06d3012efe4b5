// Google Benchmark micro-kernels of the engine: the pieces whose cost the
// end-to-end figures add up (hemisphere sampling, subdivision, criterion
// evaluation, tracing). Public headers of hemirad_core only; fixed seeds.
//
//   hemirad_bench_micro_kernels [--benchmark_min_time=0.1] [--benchmark_filter=REGEX]
//       [--benchmark_format=csv|json] [--benchmark_out=FILE --benchmark_out_format=csv|json]
//
// Rates are per call ("items" where a call handles many rays). The machine is
// shared: compare kernels within one run, not across runs.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <memory>
#include <string>
#include <vector>

#include "hemirad/centroid_tree.h"
#include "hemirad/criteria.h"
#include "hemirad/hemisphere_sampler.h"
#include "hemirad/rng.h"
#include "hemirad/sampler.h"
#include "hemirad/sampling.h"
#include "hemirad/scene.h"
#include "hemirad/spherical_triangle.h"
#include "scenes.h"

using namespace hemirad;
using V = glm::dvec3;

namespace {

// ---------------------------------------------------------------- scenes

// Adds an axis-aligned-then-turned box (five faces, no bottom, normals
// outward), each face m x m patches and a surface of its own.
void addBox(SceneDescription& d, V centre, V half, double angle, int m, V rho, int64_t surface) {
  const double c = std::cos(angle), s = std::sin(angle);
  auto at = [&](double x, double y, double z) {
    return V(centre.x + c * x * half.x - s * y * half.y, centre.y + s * x * half.x + c * y * half.y,
             centre.z + z * half.z);
  };
  const size_t first = d.triangles.size();
  test::addQuad(d, at(-1, -1, 1), at(1, -1, 1), at(1, 1, 1), at(-1, 1, 1), m, rho, V(0), surface);
  test::addQuad(d, at(-1, -1, -1), at(1, -1, -1), at(1, -1, 1), at(-1, -1, 1), m, rho, V(0),
                surface + 1);
  test::addQuad(d, at(1, -1, -1), at(1, 1, -1), at(1, 1, 1), at(1, -1, 1), m, rho, V(0),
                surface + 2);
  test::addQuad(d, at(1, 1, -1), at(-1, 1, -1), at(-1, 1, 1), at(1, 1, 1), m, rho, V(0),
                surface + 3);
  test::addQuad(d, at(-1, 1, -1), at(-1, -1, -1), at(-1, -1, 1), at(-1, 1, 1), m, rho, V(0),
                surface + 4);
  // Outward: away from the box's centre.
  for (size_t t = first; t < d.triangles.size(); ++t) {
    auto& tri = d.triangles[t];
    const V a = d.points[tri[0]], b = d.points[tri[1]], e = d.points[tri[2]];
    if (glm::dot(glm::cross(b - a, e - a), (a + b + e) / 3.0 - centre) < 0)
      std::swap(tri[1], tri[2]);
  }
}

// Cornell-like: a unit room open at y = 0 (floor z = 0, ceiling, back, red
// left and green right walls, m x m patches each, normals inward), a light
// just below the ceiling facing down, a short and a tall turned box.
SceneDescription cornellLike(int m) {
  SceneDescription d;
  const V white(0.73, 0.71, 0.68), red(0.63, 0.065, 0.05), green(0.14, 0.45, 0.09);
  test::addQuad(d, V(0, 0, 0), V(1, 0, 0), V(1, 1, 0), V(0, 1, 0), m, white, V(0), 0);  // floor
  test::addQuad(d, V(0, 0, 1), V(0, 1, 1), V(1, 1, 1), V(1, 0, 1), m, white, V(0), 1);  // ceiling
  test::addQuad(d, V(0, 1, 0), V(1, 1, 0), V(1, 1, 1), V(0, 1, 1), m, white, V(0), 2);  // back
  test::addQuad(d, V(0, 0, 0), V(0, 1, 0), V(0, 1, 1), V(0, 0, 1), m, red, V(0), 3);    // left
  test::addQuad(d, V(1, 0, 0), V(1, 0, 1), V(1, 1, 1), V(1, 1, 0), m, green, V(0), 4);  // right
  test::orientTowards(d, V(0.5));
  // The light, facing down.
  const size_t light = d.triangles.size();
  test::addQuad(d, V(0.4, 0.4, 0.999), V(0.6, 0.4, 0.999), V(0.6, 0.6, 0.999), V(0.4, 0.6, 0.999),
                1, V(0.78), V(50, 38, 13), 5);
  for (size_t t = light; t < d.triangles.size(); ++t) {
    auto& tri = d.triangles[t];
    if (glm::cross(d.points[tri[1]] - d.points[tri[0]], d.points[tri[2]] - d.points[tri[0]]).z > 0)
      std::swap(tri[1], tri[2]);
  }
  addBox(d, V(0.32, 0.35, 0.15), V(0.15, 0.15, 0.15), -0.3, std::max(1, m / 4), white, 10);
  addBox(d, V(0.68, 0.65, 0.3), V(0.15, 0.15, 0.3), 0.3, std::max(1, m / 4), white, 20);
  return d;
}

// The floor patch nearest (0.5, 0.25): it sees the light, both boxes and
// every wall, so every criterion has something to subdivide.
uint32_t floorPatch(const Scene& scene) {
  uint32_t best = 0;
  double bestD = 1e300;
  const V target = V(0.5, 0.25, 0.0) - scene.center();
  for (uint32_t i = 0; i < scene.patchCount(); ++i) {
    const Patch& p = scene.patch(i);
    if (p.normal.z < 0.99 || std::abs(p.centroid.z - target.z) > 1e-6) continue;
    const double dd = glm::length(p.centroid - target);
    if (dd < bestD) bestD = dd, best = i;
  }
  return best;
}

const Scene& cornellScene(int m) {
  static std::unique_ptr<Scene> scenes[129];
  if (!scenes[m]) scenes[m] = std::make_unique<Scene>(cornellLike(m));
  return *scenes[m];
}

// ---------------------------------------------------------------- sampling

// Pre-drawn uniforms, so the kernels below time the mapping, not the RNG.
std::vector<double> uniforms(size_t n) {
  const Philox4x32 gen(7);
  std::vector<double> u(n);
  for (size_t i = 0; i < n; i += 4) {
    const auto w = RayRandom(gen, {0, 0, i}).uniforms(0);
    for (size_t k = 0; k < 4 && i + k < n; ++k) u[i + k] = w[k];
  }
  return u;
}

void BM_CosineHemisphere(benchmark::State& state) {
  const std::vector<double> u = uniforms(1 << 14);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sampleCosineHemisphere(u[i], u[i + 1]));
    i = (i + 2) & ((1 << 14) - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CosineHemisphere);

void BM_Philox4x32Block(benchmark::State& state) {
  const Philox4x32 gen(7);
  uint64_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(RayRandom(gen, {1, 2, i++}).uniforms(1));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Philox4x32Block);

// Descends `levels` times into child `which` of the 4-way subdivision.
SphericalTriangle descend(SphericalTriangle t, int which, int levels) {
  for (int k = 0; k < levels; ++k) t = t.children()[which];
  return t;
}

// Leaves of a subdivided hemisphere: a level-0 quarter (large); the
// level-3 leaf with the lowest max cos (thin, along the horizon); a level-5
// leaf at the pole (small).
SphericalTriangle horizonLeaf() {
  const auto initial = initialHemisphere();  // one array: begin and end of the same one
  std::vector<SphericalTriangle> level(initial.begin(), initial.end());
  for (int k = 0; k < 3; ++k) {
    std::vector<SphericalTriangle> next;
    for (const auto& t : level)
      for (const auto& c : t.children()) next.push_back(c);
    level = next;
  }
  SphericalTriangle best = level[0];
  double bestCos = 2.0;
  for (const auto& t : level)
    if (t.maxCosine() < bestCos) best = t, bestCos = t.maxCosine();
  return best;
}
SphericalTriangle leaf(int which) {
  const SphericalTriangle q = initialHemisphere()[0];
  switch (which) {
    case 0:
      return q;
    case 1:
      return horizonLeaf();
    default:
      return descend(q, 0, 5);
  }
}
const char* kLeafName[] = {"large", "horizon", "small"};

// The direct (inversion) map of a leaf, cosine-weighted: the cost of one
// hemisphere-sampled direction inside its leaf.
void BM_TriangleSamplerCosine(benchmark::State& state) {
  const SphericalTriangle t = leaf(static_cast<int>(state.range(0)));
  const TriangleSampler s(t);
  const PhiloxPoints points(3);
  uint64_t i = 0;
  double u[2];
  for (auto _ : state) {
    points.get({1, 0, i++}, kDirectionU, 2, u);
    benchmark::DoNotOptimize(s.sampleCosine(u[0], u[1]));
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(kLeafName[state.range(0)]);
}
BENCHMARK(BM_TriangleSamplerCosine)->DenseRange(0, 2)->ArgName("leaf");

void BM_TriangleSamplerSetup(benchmark::State& state) {
  const SphericalTriangle t = leaf(1);
  for (auto _ : state) benchmark::DoNotOptimize(TriangleSampler(t));
}
BENCHMARK(BM_TriangleSamplerSetup);

void BM_ProjectedSolidAngle(benchmark::State& state) {
  const SphericalTriangle t = descend(initialHemisphere()[1], 2, 3);
  for (auto _ : state) {
    benchmark::DoNotOptimize(t);
    benchmark::DoNotOptimize(t.projectedSolidAngle());
  }
}
BENCHMARK(BM_ProjectedSolidAngle);

void BM_SolidAngle(benchmark::State& state) {
  const SphericalTriangle t = descend(initialHemisphere()[1], 2, 3);
  for (auto _ : state) {
    benchmark::DoNotOptimize(t);
    benchmark::DoNotOptimize(t.solidAngle());
  }
}
BENCHMARK(BM_SolidAngle);

// ------------------------------------------------------- subdivision

struct CriterionCase {
  const char* name;
  std::unique_ptr<Criterion> (*make)(const CriterionOptions&);
  Subdivision subdivision;
};
const CriterionCase kCriteria[] = {
    {"LocalDensity/Regular", makeLocalDensityCriterion, Subdivision::Regular},
    {"LocalDensity/Adaptive", makeLocalDensityCriterion, Subdivision::Adaptive},
    {"GlobalDensity/Regular", makeGlobalDensityCriterion, Subdivision::Regular},
    {"GlobalDensity/Adaptive", makeGlobalDensityCriterion, Subdivision::Adaptive},
    {"VisibleSurface", makeVisibleSurfaceCriterion, Subdivision::Adaptive},
    {"VisibleSurfaceNeighbours", makeVisibleSurfaceNeighboursCriterion, Subdivision::Adaptive},
    {"Auto", makeAutoCriterion, Subdivision::Adaptive},
};

// One patch's hemisphere (MaxLevel 3) on the Cornell-like scene, 16 x 16
// patches a wall; the criterion's once-per-solve prepare() is not timed.
void BM_BuildHemisphere(benchmark::State& state) {
  const CriterionCase& c = kCriteria[state.range(0)];
  const Scene& scene = cornellScene(16);
  CriterionOptions o;
  o.subdivision = c.subdivision;
  o.maxLevel = 3;
  auto criterion = c.make(o);
  criterion->prepare(scene);
  const uint32_t patch = floorPatch(scene);
  PatchHemisphere h;
  for (auto _ : state) {
    h = criterion->build(scene, patch);
    benchmark::DoNotOptimize(h.leaves.data());
  }
  state.counters["leaves"] = static_cast<double>(h.leaves.size());
  state.counters["probes"] = static_cast<double>(h.probeRays);
  state.SetLabel(c.name);
}
BENCHMARK(BM_BuildHemisphere)
    ->DenseRange(0, 6)
    ->ArgName("criterion")
    ->Unit(benchmark::kMicrosecond);

// GlobalDensity's query: patches whose centroid lies in one level-2
// pyramid of the floor patch's hemisphere, on the Cornell-like scene with
// m x m patches a wall (the tree holds every patch centroid).
void BM_CentroidTreeCountInPyramid(benchmark::State& state) {
  const Scene& scene = cornellScene(static_cast<int>(state.range(0)));
  std::vector<V> pts;
  std::vector<uint32_t> ids;
  for (uint32_t i = 0; i < scene.patchCount(); ++i) {
    pts.push_back(scene.patch(i).centroid);
    ids.push_back(i);
  }
  const CentroidTree tree(pts, ids);
  const uint32_t patch = floorPatch(scene);
  const Frame f(scene.patch(patch).normal);
  const SphericalTriangle t = descend(initialHemisphere()[1], 3, 2);
  const V a = f.toWorld(t.a), b = f.toWorld(t.b), c = f.toWorld(t.c);
  const V apex = scene.probeOrigin(patch);
  uint32_t found = 0;
  for (auto _ : state) benchmark::DoNotOptimize(found = tree.countInPyramid(apex, a, b, c, patch));
  state.counters["patches"] = static_cast<double>(scene.patchCount());
  state.counters["inside"] = found;
}
BENCHMARK(BM_CentroidTreeCountInPyramid)->Arg(8)->Arg(32)->Arg(128)->ArgName("m");

// ------------------------------------------------ HemisphereSampler

// VisibleSurface (MaxLevel 3, UniformFraction 0.2) prepared once on the
// Cornell-like scene; one patch gets `rays` rays in the iteration.
struct PreparedSampler {
  const Scene& scene = cornellScene(16);
  std::unique_ptr<Sampler> sampler;
  uint32_t patch = 0;
  PhiloxPoints gen{13};
  PreparedSampler() {
    CriterionOptions co;
    co.maxLevel = 3;
    sampler = makeSampler(strategyNamed("VisibleSurface"), co, HemisphereOptions{});
    sampler->prepare(scene);
    patch = floorPatch(scene);
  }
};
PreparedSampler& prepared() {
  static PreparedSampler p;
  return p;
}

void BM_HemisphereBeginIteration(benchmark::State& state) {
  PreparedSampler& p = prepared();
  std::vector<uint64_t> counts(p.scene.patchCount(), 0);
  counts[p.patch] = static_cast<uint64_t>(state.range(0));
  uint32_t stream = 0;
  for (auto _ : state) p.sampler->beginIteration(counts, stream++ & 0xFFFFFF, p.gen);
  state.counters["leaves"] = p.sampler->complexity(p.patch);
  state.counters["patches"] = static_cast<double>(p.scene.patchCount());
}
BENCHMARK(BM_HemisphereBeginIteration)->Arg(16)->Arg(1024)->ArgName("rays");

void BM_HemisphereSample(benchmark::State& state) {
  PreparedSampler& p = prepared();
  const auto rays = static_cast<uint64_t>(state.range(0));
  std::vector<uint64_t> counts(p.scene.patchCount(), 0);
  counts[p.patch] = rays;
  p.sampler->beginIteration(counts, 1, p.gen);
  std::vector<DirectionSample> out(rays);
  for (auto _ : state) {
    p.sampler->sample(p.patch, rays, 0, rays, p.gen, 1, out.data());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(rays));
  state.counters["leaves"] = p.sampler->complexity(p.patch);
}
BENCHMARK(BM_HemisphereSample)->Arg(1024)->ArgName("rays");

void BM_UniformSample(benchmark::State& state) {
  const Scene& scene = cornellScene(16);
  UniformSampler sampler;
  const PhiloxPoints gen(13);
  const auto rays = static_cast<uint64_t>(state.range(0));
  std::vector<DirectionSample> out(rays);
  for (auto _ : state) {
    sampler.sample(floorPatch(scene), rays, 0, rays, gen, 1, out.data());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(rays));
}
BENCHMARK(BM_UniformSample)->Arg(1024)->ArgName("rays");

// ------------------------------------------------------------ tracing

// Scene::trace of diffuse rays (uniform points of random patches, cosine
// directions, drawn beforehand) on the Cornell-like scene, m x m a wall.
void BM_SceneTrace(benchmark::State& state) {
  const Scene& scene = cornellScene(static_cast<int>(state.range(0)));
  struct Ray {
    V o, d;
    uint32_t patch, tri;
  };
  std::vector<Ray> rays(1 << 14);
  const Philox4x32 gen(17);
  for (size_t i = 0; i < rays.size(); ++i) {
    const auto u = RayRandom(gen, {0, 0, i}).uniforms(0);
    const auto w = RayRandom(gen, {0, 0, i}).uniforms(1);
    const auto p =
        static_cast<uint32_t>(std::min<double>(scene.patchCount() - 1, u[0] * scene.patchCount()));
    const SurfacePoint sp = scene.samplePoint(p, u[1], u[2], u[3]);
    const V n = scene.triangleNormal(sp.triangle);
    rays[i] = {sp.position + scene.triangleOffset(sp.triangle) * n,
               Frame(n).toWorld(sampleCosineHemisphere(w[0], w[1])), p, sp.triangle};
  }
  size_t i = 0, hits = 0;
  for (auto _ : state) {
    const Ray& r = rays[i];
    const Hit h = scene.trace(r.o, r.d, r.patch, r.tri);
    hits += h.patch != kNoPatch;
    benchmark::DoNotOptimize(h);
    i = (i + 1) & (rays.size() - 1);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["triangles"] = static_cast<double>(scene.triangleCount());
  state.counters["hit_fraction"] = static_cast<double>(hits) / state.iterations();
}
BENCHMARK(BM_SceneTrace)->Arg(8)->Arg(32)->Arg(128)->ArgName("m");

}  // namespace

BENCHMARK_MAIN();
