// Every hemisphere strategy, regular and adaptive, with and without
// UniformFraction, is unbiased: analytic cases within statistical bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <glm/geometric.hpp>

#include "hemirad/criteria.h"
#include "hemirad/hemisphere_sampler.h"
#include "hemirad/points.h"
#include "hemirad/solver.h"
#include "scenes.h"

using namespace hemirad;

namespace {

struct Config {
  const char* name;
  const char* strategy;
  Subdivision subdivision;
  double uniformFraction;
  double densityThreshold;
  Allocation allocation = Allocation::Projected;
};

const Config kConfigs[] = {
    {"LocalDensity/Regular", "LocalDensity", Subdivision::Regular, 0.2, 1.0},
    {"LocalDensity/Regular/UF0", "LocalDensity", Subdivision::Regular, 0.0, 1.0},
    {"LocalDensity/Adaptive", "LocalDensity", Subdivision::Adaptive, 0.2, 1.0},
    {"VisibleSurface/Adaptive", "VisibleSurface", Subdivision::Adaptive, 0.2, 1.0},
    {"VisibleSurface/Adaptive/UF0", "VisibleSurface", Subdivision::Adaptive, 0.0, 1.0},
    {"GlobalDensity/Regular", "GlobalDensity", Subdivision::Regular, 0.2, 1.0},
    {"GlobalDensity/Adaptive/UF0", "GlobalDensity", Subdivision::Adaptive, 0.0, 4.0},
    {"GlobalDensityDynamic/Regular", "GlobalDensityDynamic", Subdivision::Regular, 0.2, 1.0},
    {"GlobalDensityDynamic/Regular/UF0", "GlobalDensityDynamic", Subdivision::Regular, 0.0, 1.0},
    {"VisibleSurfaceDynamic/UF0", "VisibleSurfaceDynamic", Subdivision::Adaptive, 0.0, 1.0},
    {"VisibleSurfaceNeighbours", "VisibleSurfaceNeighbours", Subdivision::Adaptive, 0.2, 1.0},
    {"VisibleSurfaceNeighbours/UF0", "VisibleSurfaceNeighbours", Subdivision::Adaptive, 0.0, 1.0},
    {"Auto", "Auto", Subdivision::Adaptive, 0.2, 1.0},
    {"Auto/UF0", "Auto", Subdivision::Adaptive, 0.0, 1.0},
    {"LocalDensity/Adaptive/UF0", "LocalDensity", Subdivision::Adaptive, 0.0, 1.0},
    {"GlobalDensityDynamic/Adaptive", "GlobalDensityDynamic", Subdivision::Adaptive, 0.2, 4.0},
    {"VisibleSurfaceDynamic", "VisibleSurfaceDynamic", Subdivision::Adaptive, 0.2, 1.0},
    // The paper's allocation as written (equal rays per leaf / by score).
    {"LocalDensity/Regular/PerLeaf", "LocalDensity", Subdivision::Regular, 0.2, 1.0,
     Allocation::PerLeaf},
    {"VisibleSurface/PerLeaf/UF0", "VisibleSurface", Subdivision::Adaptive, 0.0, 1.0,
     Allocation::PerLeaf},
    {"GlobalDensityDynamic/Regular/PerLeaf", "GlobalDensityDynamic", Subdivision::Regular, 0.2, 1.0,
     Allocation::PerLeaf},
};

std::unique_ptr<Sampler> makeSampler(const Config& c, int maxLevel = 2) {
  CriterionOptions co;
  co.subdivision = c.subdivision;
  co.maxLevel = maxLevel;
  co.densityThreshold = c.densityThreshold;
  HemisphereOptions ho;
  ho.uniformFraction = c.uniformFraction;
  ho.allocation = c.allocation;
  return makeSampler(strategyNamed(c.strategy), co, ho);
}

HemisphereSampler& hemi(std::unique_ptr<Sampler>& s) {
  return dynamic_cast<HemisphereSampler&>(*s);
}

SolverResult run(const Scene& scene, Sampler& sampler, uint64_t rays, uint64_t seed,
                 double threshold = 1e-6) {
  SolverOptions o = test::baselineOptions();
  o.rays = rays;
  o.seed = seed;
  o.convergenceThreshold = threshold;
  return solve(scene, sampler, o);
}

}  // namespace

TEST(Strategies, FurnaceIsUnbiasedAndNotNoisierThanUniform) {
  // verification.md: plain shooting gives RMSE ~ rho sqrt(P/N); a hemisphere
  // strategy must not be noisier. 1.5x that bound fails with negligible
  // probability for an unbiased estimator (384 patches: RMSE known to ~4%),
  // and a bias of a few percent on any group of patches would exceed it.
  const SceneDescription d = hemirad::test::furnace(8, 0.5, 1.0);
  Scene scene(d);
  const uint64_t rays = 800000;
  const double bound = 1.5 * 0.5 * std::sqrt(384.0 / rays);
  auto rmse = [](const SolverResult& r) {
    double e2 = 0.0;
    for (const auto& b : r.radiosity) e2 += std::pow(b.x / 2.0 - 1.0, 2) / r.radiosity.size();
    return std::sqrt(e2);
  };
  for (const auto& c : kConfigs) {
    auto sampler = makeSampler(c);
    const SolverResult r = run(scene, *sampler, rays, 31);
    double mean = 0.0;
    for (const auto& b : r.radiosity) mean += b.x / r.radiosity.size();
    EXPECT_LT(rmse(r), bound) << c.name;
    // No bias floor: the error scales as 1/sqrt(transport rays). Both runs
    // stop at threshold 1e-3 (truncation 1e-3, far below both errors); the
    // expected ratio is sqrt of the transport rays' ratio (probe rays come
    // out of the budget). Each RMSE is known to ~4-10% (per config), so 0.6x
    // and 1.6x of the expectation are beyond 5 sigma.
    auto more = makeSampler(c);
    auto fewer = makeSampler(c);
    const SolverResult big = run(scene, *more, rays, 33, 1e-3);
    const SolverResult small = run(scene, *fewer, rays / 4, 34, 1e-3);
    const double expected = std::sqrt(double(big.transportRayCount) / small.transportRayCount);
    const double ratio = rmse(small) / rmse(big);
    EXPECT_GT(ratio, 0.6 * expected) << c.name << " " << ratio << " vs " << expected;
    EXPECT_LT(ratio, 1.6 * expected) << c.name << " " << ratio << " vs " << expected;
    EXPECT_NEAR(mean, 2.0, 2e-5) << c.name;
    EXPECT_LT(r.energy.balanceError(), 1e-9) << c.name;
    if (std::string(c.strategy).find("Global") == std::string::npos)
      EXPECT_GT(r.subdivisionRayCount, 0u) << c.name;  // GlobalDensity traces no probes
    EXPECT_LE(r.transportRayCount + r.subdivisionRayCount, rays) << c.name;
  }
}

TEST(Strategies, FormFactorsAreUnbiasedOverSeeds) {
  // The receiver's irradiance estimates F; over 40 seeds the mean error is
  // within 6 standard errors (from the seeds' own spread: Student t with 39
  // degrees of freedom exceeds 6 with probability ~5e-7) of zero. No
  // per-run binomial bound: complexity-driven allocation can be noisier than
  // cosine sampling where it misjudges (the paper's section 4), never biased.
  struct Case {
    SceneDescription d;
    double F;
  } cases[] = {{hemirad::test::parallelSquares(1.0), 0.199825},
               {hemirad::test::perpendicularSquares(), 0.200044}};
  const uint64_t rays = 40000;
  for (const auto& cs : cases) {
    Scene scene(cs.d);
    for (const auto& c : kConfigs) {
      auto sampler = makeSampler(c, 3);
      double sum = 0.0, sum2 = 0.0;
      const int seeds = 40;
      for (int s = 0; s < seeds; ++s) {
        const SolverResult r = run(scene, *sampler, rays, 200 + s);
        const double err = r.irradiance[1].x - cs.F;
        ASSERT_TRUE(std::isfinite(err)) << c.name;
        sum += err;
        sum2 += err * err;
      }
      const double mean = sum / seeds;
      const double sd = std::sqrt(std::max(0.0, sum2 / seeds - mean * mean));
      EXPECT_LT(std::abs(mean), 6 * sd / std::sqrt(seeds - 1.0) + 1e-12) << c.name;
      // With UniformFraction > 0 no leaf starves, so the error stays that of
      // a ray estimate: within 4x binomial. Without it, a criterion that
      // misjudges (GlobalDensity seeing one centroid) can be far noisier:
      // the failure of the paper's section 4 that UniformFraction prevents.
      if (c.uniformFraction > 0) EXPECT_LT(sd, 4 * std::sqrt(cs.F * (1 - cs.F) / rays)) << c.name;
    }
  }
}

TEST(Strategies, SubdivisionIsDeterministicAndCounted) {
  const SceneDescription d = hemirad::test::furnace(4, 0.5, 1.0);
  Scene scene(d);
  for (const auto& c : kConfigs) {
    auto a = makeSampler(c);
    auto b = makeSampler(c);
    const uint64_t ra = a->prepare(scene), rb = b->prepare(scene);
    EXPECT_EQ(ra, rb) << c.name;
    for (uint32_t p = 0; p < scene.patchCount(); ++p) {
      ASSERT_EQ(hemi(a).hemisphere(p).leaves.size(), hemi(b).hemisphere(p).leaves.size());
      EXPECT_EQ(a->complexity(p), static_cast<double>(hemi(a).hemisphere(p).leaves.size()));
      // Leaves tile the hemisphere (Auto keeps the closed furnace unsubdivided).
      if (std::string(c.strategy) == "Auto") {
        EXPECT_TRUE(hemi(a).hemisphere(p).leaves.empty());
        continue;
      }
      double phi = 0.0;
      for (const auto& l : hemi(a).hemisphere(p).leaves) phi += l.projected;
      EXPECT_NEAR(phi, kPi, 1e-9) << c.name;
    }
  }
}

namespace {

// The paper's figure 5: an emitter faces a wall; behind the wall, a cluster
// of small patches. Probe rays towards the wall cross the wall and the
// clutter (high local density) but see one surface (the wall).
SceneDescription wallHidingClutter() {
  using V = glm::dvec3;
  SceneDescription d;
  hemirad::test::addQuad(d, V(-1, -1, 0), V(1, -1, 0), V(1, 1, 0), V(-1, 1, 0), 1, V(0), V(1), 0);
  // The wall: x in [0.5, 1.5], z in [0.2, 2.2], facing -x (towards the emitter side).
  hemirad::test::addQuad(d, V(0.5, -1, 0.2), V(0.5, -1, 2.2), V(0.5, 1, 2.2), V(0.5, 1, 0.2), 1,
                         V(0.5), V(0), 1);
  // Clutter behind it: 6 x 6 small squares at x = 1.0, facing -x.
  hemirad::test::addQuad(d, V(1.0, -0.8, 0.4), V(1.0, -0.8, 2.0), V(1.0, 0.8, 2.0),
                         V(1.0, 0.8, 0.4), 6, V(0.5), V(0), 2);
  // A visible cluster on the other side, facing the emitter (+x).
  hemirad::test::addQuad(d, V(-1.0, -0.8, 0.4), V(-1.0, 0.8, 0.4), V(-1.0, 0.8, 2.0),
                         V(-1.0, -0.8, 2.0), 6, V(0.5), V(0), 3);
  // Every small square of both clusters is an object (surface) of its own.
  for (size_t i = 2; i < d.surfaceId.size(); ++i) d.surfaceId[i] = static_cast<int64_t>(10 + i);
  return d;
}

// Rays per steradian into leaves whose centre sees the wall, relative to
// the hemisphere's average.
double wallShare(const Scene& scene, const Config& c) {
  auto s = makeSampler(c, 3);
  const PhiloxPoints gen(5);
  s->prepare(scene);
  s->beginIteration(std::vector<uint64_t>(scene.patchCount(), 100000), 0, gen);
  const auto rays = hemi(s).expectedLeafRays(0);
  const auto& leaves = hemi(s).hemisphere(0).leaves;
  const Frame f(scene.patch(0).normal);
  auto onWall = [&](const glm::dvec3& local) {
    return scene.trace(scene.probeOrigin(0), f.toWorld(local), 0).patch == 1;
  };
  double wallRays = 0.0, wallOmega = 0.0, total = 0.0;
  for (size_t k = 0; k < leaves.size(); ++k) {
    const auto& t = leaves[k].triangle;
    total += rays[k];
    if (onWall(t.centroidDirection())) {
      wallRays += rays[k];
      wallOmega += leaves[k].solidAngle;
    }
  }
  return (wallRays / wallOmega) / (total / (2 * kPi));
}

// One iteration of the emitter's rays, traced for real, fed to observe();
// returns the share of the next iteration's rays that go towards the wall.
double shareAfterOneIteration(const Scene& scene, const Config& c) {
  auto s = makeSampler(c, 3);
  const PhiloxPoints gen(5);
  s->prepare(scene);
  s->beginBatch();
  std::vector<uint64_t> counts(scene.patchCount(), 0);
  counts[0] = 20000;
  s->beginIteration(counts, 0, gen);
  std::vector<DirectionSample> dirs(counts[0]);
  s->sample(0, counts[0], 0, counts[0], gen, 0, dirs.data());
  const Frame f(scene.patch(0).normal);
  std::vector<uint32_t> region(counts[0]), hit(counts[0]);
  for (size_t r = 0; r < dirs.size(); ++r) {
    region[r] = dirs[r].region;
    hit[r] = scene.trace(scene.probeOrigin(0), f.toWorld(dirs[r].local), 0).patch;
  }
  std::vector<uint64_t> offsets(scene.patchCount() + 1, counts[0]);
  offsets[0] = 0;
  IterationRays view;
  view.rayOffset = offsets.data();
  view.region = region.data();
  view.hitPatch = hit.data();
  view.patchCount = scene.patchCount();
  if (s->observes()) s->observe(view);
  s->beginIteration(counts, 1, gen);
  const auto rays = hemi(s).expectedLeafRays(0);
  const auto& leaves = hemi(s).hemisphere(0).leaves;
  double toWall = 0.0, total = 0.0;
  for (size_t k = 0; k < rays.size(); ++k) {
    const Hit h =
        scene.trace(scene.probeOrigin(0), f.toWorld(leaves[k].triangle.centroidDirection()), 0);
    total += rays[k];
    if (h.patch == 1) toWall += rays[k];
  }
  return toWall / total;
}

}  // namespace

TEST(Strategies, DynamicSteeringSendsFewerRaysTowardsAWallThatHidesClutter) {
  const Scene scene(wallHidingClutter());
  // Same UniformFraction (0.2): only the dynamic ratio differs.
  const double staticShare = shareAfterOneIteration(scene, kConfigs[5]);
  const double dynamicShare = shareAfterOneIteration(scene, kConfigs[7]);
  EXPECT_GT(staticShare, 0.0);
  EXPECT_LT(dynamicShare, 0.8 * staticShare) << dynamicShare << " vs " << staticShare;
}

TEST(Strategies, AWallHidingClutterFoolsDensityNotVisibleSurface) {
  // The share of rays LocalDensity (regular) sends towards the wall is
  // larger than VisibleSurface's.
  const Scene scene(wallHidingClutter());
  const double density = wallShare(scene, kConfigs[1]);  // LocalDensity regular, UF 0
  const double visible = wallShare(scene, kConfigs[4]);  // VisibleSurface, UF 0
  EXPECT_GT(density, 1.3 * visible)
      << "rays per sr on the wall, LocalDensity " << density << " vs VisibleSurface " << visible;
}

TEST(Strategies, DensityAndVisibleSurfaceAgreeOnTheWallBehindClutter) {
  // Both stay unbiased: the wall's irradiance agrees with Uniform's.
  const Scene scene(wallHidingClutter());
  UniformSampler uniform;
  const SolverResult ru = run(scene, uniform, 400000, 6);
  for (const Config& c : {kConfigs[1], kConfigs[4]}) {
    auto s = makeSampler(c, 3);
    const SolverResult r = run(scene, *s, 400000, 7);
    // Both estimate the same wall irradiance: within 6 combined standard errors.
    const double se = std::hypot(r.radiosityStdError[1].x, ru.radiosityStdError[1].x);
    EXPECT_NEAR(r.radiosity[1].x, ru.radiosity[1].x, 6 * se) << c.name;
  }
}

TEST(Strategies, ProjectedAllocationIsThePapersTimesTheMeanCosine) {
  // Same leaves either way; the Projected share of leaf k is the PerLeaf
  // share times Phi_k / Omega_k, renormalised: a_k / (p_k cos_k) is one
  // constant per patch.
  const SceneDescription d = hemirad::test::furnace(4, 0.5, 1.0);
  Scene scene(d);
  for (const char* strategy : {"LocalDensity", "VisibleSurface", "GlobalDensity"}) {
    for (Subdivision sub : {Subdivision::Regular, Subdivision::Adaptive}) {
      CriterionOptions co;
      co.subdivision = sub;
      HemisphereOptions projected, perLeaf;
      perLeaf.allocation = Allocation::PerLeaf;
      auto a = makeSampler(strategyNamed(strategy), co, projected);
      auto b = makeSampler(strategyNamed(strategy), co, perLeaf);
      const PhiloxPoints gen(5);
      a->prepare(scene);
      b->prepare(scene);
      bool horizonLighter = false, cosinesDiffer = false;
      for (uint32_t p = 0; p < scene.patchCount(); ++p) {
        const auto& la = hemi(a).hemisphere(p).leaves;
        const auto& lb = hemi(b).hemisphere(p).leaves;
        ASSERT_EQ(la.size(), lb.size());
        double sum = 0.0, constant = -1.0;
        for (size_t k = 0; k < la.size(); ++k) {
          const double cosK = la[k].projected / la[k].solidAngle;
          if (std::abs(cosK - la[0].projected / la[0].solidAngle) > 1e-9) cosinesDiffer = true;
          sum += la[k].allocation;
          if (lb[k].allocation <= 0.0) {
            EXPECT_EQ(la[k].allocation, 0.0);
            continue;
          }
          const double c =
              la[k].allocation / (lb[k].allocation * la[k].projected / la[k].solidAngle);
          if (constant < 0.0) constant = c;
          EXPECT_NEAR(c, constant, 1e-9 * constant) << strategy << " patch " << p << " leaf " << k;
          // A leaf that touches the horizon (a vertex with z = 0) loses share.
          const auto& t = la[k].triangle;
          if (std::min({t.a.z, t.b.z, t.c.z}) < 1e-12 && la[k].allocation < lb[k].allocation)
            horizonLighter = true;
        }
        if (!la.empty()) EXPECT_NEAR(sum, 1.0, 1e-12) << strategy;
      }
      // (Leaves all alike, as when nothing splits: the shares are the same.)
      EXPECT_EQ(horizonLighter, cosinesDiffer) << strategy;
    }
  }
}

TEST(Strategies, AutoCostsUniformPlusAPilotOnASimpleScene) {
  // In the furnace (closed, patches all alike) no pilot ray escapes and the
  // patches they reach are alike: Auto samples exactly like Uniform (same
  // random numbers) with the budget less its five pilot rays a patch, so the
  // results are bitwise those of Uniform given that smaller budget.
  const SceneDescription f = hemirad::test::furnace(4, 0.5, 1.0);
  Scene scene(f);
  CriterionOptions co;
  HemisphereOptions ho;
  auto automatic = makeSampler(strategyNamed("Auto"), co, ho);
  const SolverResult ra = run(scene, *automatic, 200000, 3, 1e-3);
  EXPECT_EQ(ra.subdivisionRayCount, 5 * scene.patchCount());
  for (uint32_t p = 0; p < scene.patchCount(); ++p) EXPECT_EQ(automatic->complexity(p), 0.0);
  UniformSampler uniform;
  const SolverResult ru = run(scene, uniform, 200000 - 5 * scene.patchCount(), 3, 1e-3);
  EXPECT_EQ(ra.radiosity, ru.radiosity);
  // Two facing squares: most pilot rays escape, and the one that does not
  // meets one patch; no contrast to exploit (a pilot that mostly escapes
  // no longer subdivides, measured to lose): plain cosine sampling.
  const SceneDescription sq = hemirad::test::parallelSquares(1.0);
  Scene open(sq);
  auto open1 = makeSampler(strategyNamed("Auto"), co, ho);
  const SolverResult ro = run(open, *open1, 200000, 3, 1e-3);
  EXPECT_EQ(ro.subdivisionRayCount, 5u);  // the black receiver never shoots: no pilot
  for (uint32_t p = 0; p < open.patchCount(); ++p) EXPECT_EQ(open1->complexity(p), 0.0);
}

TEST(Strategies, AutoIsUniformWhenRaysPerPatchAreTooFewForItsPilot) {
  // Auto spends at most 1/16 of a patch's mean ray share on probes; below
  // ten probes (its pilot and the initial vertices) it does not even pilot:
  // the whole budget is Uniform's, bitwise.
  const SceneDescription f = hemirad::test::furnace(4, 0.5, 1.0);
  Scene scene(f);
  const uint64_t rays = 16 * 9 * scene.patchCount();  // 9 probes' worth a patch
  auto automatic = makeSampler(strategyNamed("Auto"), CriterionOptions{}, HemisphereOptions{});
  const SolverResult ra = run(scene, *automatic, rays, 3, 1e-3);
  EXPECT_EQ(ra.subdivisionRayCount, 0u);
  UniformSampler uniform;
  const SolverResult ru = run(scene, uniform, rays, 3, 1e-3);
  EXPECT_EQ(ra.radiosity, ru.radiosity);
  // Ten probes' worth: the pilot runs (five rays a patch).
  auto piloted = makeSampler(strategyNamed("Auto"), CriterionOptions{}, HemisphereOptions{});
  EXPECT_EQ(run(scene, *piloted, 16 * 10 * scene.patchCount(), 3, 1e-3).subdivisionRayCount,
            5 * scene.patchCount());
}

TEST(Strategies, AutoSendsDenserRaysTowardsSmallPatches) {
  // A closed room whose floor is one large patch and whose ceiling is split
  // into 16 small ones (a 16x area ratio): seen from the floor the importance
  // 1 / sqrt(A) differs by 4x, so Auto subdivides the floor's hemisphere,
  // and per unit of cosine measure the leaves that see only the ceiling get
  // 4x the complexity share of those that see only a wall.
  using V = glm::dvec3;
  SceneDescription d;
  const V r(0.5), e(1.0);
  hemirad::test::addQuad(d, V(0, 0, 0), V(1, 0, 0), V(1, 0, 1), V(0, 0, 1), 1, r, e, 0);  // floor
  hemirad::test::addQuad(d, V(0, 1, 0), V(0, 1, 1), V(1, 1, 1), V(1, 1, 0), 4, r, e, 1);  // ceiling
  hemirad::test::addQuad(d, V(0, 0, 0), V(1, 0, 0), V(1, 1, 0), V(0, 1, 0), 1, r, e, 2);  // z = 0
  hemirad::test::addQuad(d, V(0, 0, 1), V(1, 0, 1), V(1, 1, 1), V(0, 1, 1), 1, r, e, 3);
  hemirad::test::addQuad(d, V(0, 0, 0), V(0, 0, 1), V(0, 1, 1), V(0, 1, 0), 1, r, e, 4);
  hemirad::test::addQuad(d, V(1, 0, 0), V(1, 1, 0), V(1, 1, 1), V(1, 0, 1), 1, r, e, 5);
  hemirad::test::orientTowards(d, V(0.5));
  Scene scene(d);
  ASSERT_EQ(scene.patchCount(), 21u);
  auto automatic = makeSampler(strategyNamed("Auto"), CriterionOptions{}, HemisphereOptions{});
  // The furnace answer holds whatever the allocation (E = 1, rho = 0.5: B = 2).
  const SolverResult res = run(scene, *automatic, 400000, 9, 1e-6);
  double mean = 0.0, area = 0.0;
  for (uint32_t p = 0; p < scene.patchCount(); ++p) {
    mean += res.radiosity[p].x * scene.patch(p).area;
    area += scene.patch(p).area;
  }
  EXPECT_NEAR(mean / area, 2.0, 2e-4);
  EXPECT_LT(res.energy.balanceError(), 1e-9);
  // The floor: its pilot's pole meets the ceiling, the others the walls.
  uint32_t floorPatch = 0;
  while (scene.patch(floorPatch).surfaceId != 0) ++floorPatch;
  const auto& leaves = hemi(automatic).hemisphere(floorPatch).leaves;
  ASSERT_FALSE(leaves.empty());
  // Leaves whose three vertices all see one side: exactly 4x.
  double c4 = 0.0, f1 = 0.0;
  for (const auto& l : leaves) {
    const double x = l.allocation / l.projected;
    if (std::abs(l.density - 4.0) < 1e-12) c4 = x;
    if (std::abs(l.density - 1.0) < 1e-12) f1 = x;
  }
  ASSERT_GT(c4, 0.0);
  ASSERT_GT(f1, 0.0);
  EXPECT_NEAR(c4 / f1, 4.0, 1e-9);
}

TEST(Strategies, SphereInteriorIsUnbiased) {
  // B_i = E_i + rho Ebar / (1 - rho) up to facets (see SphereInterior in
  // test_solver.cpp): the area-weighted mean exactly, per patch within the
  // reported standard error plus the facet allowance.
  const double rho = 0.6, E = 5.0;
  const SceneDescription d = hemirad::test::sphereInterior(12, 24, rho, 0.7, E);
  Scene scene(d);
  for (const auto& c : kConfigs) {
    auto sampler = makeSampler(c);
    const SolverResult r = run(scene, *sampler, 600000, 41);
    const auto cmp = hemirad::test::compareWithSphere(scene, r, rho);
    EXPECT_NEAR(cmp.meanB, cmp.exactMean, 1e-5 * cmp.exactMean) << c.name;
    EXPECT_LT(cmp.rmse, 1.5 * cmp.se + 0.01) << c.name;
    EXPECT_LT(cmp.se, 0.05) << c.name;
  }
}

TEST(Strategies, ProbesStayWithinHalfTheBudget) {
  // 384 patches and 20000 rays: 26 probes a patch at most. Subdivision stops
  // where the next split would pass a patch's share, so probes never take
  // more than half of Rays and transport always gets the rest; the estimate
  // stays the furnace's (B = 2, within the noise of 10000 rays: 1.5x the
  // verification.md RMSE bound, see FurnaceIsUnbiasedAndNotNoisierThanUniform).
  const SceneDescription d = hemirad::test::furnace(8, 0.5, 1.0);
  Scene scene(d);
  const uint64_t rays = 20000;
  for (const auto& c : kConfigs) {
    auto sampler = makeSampler(c, 3);
    const SolverResult r = run(scene, *sampler, rays, 5, 1e-3);
    EXPECT_LE(r.subdivisionRayCount, rays / 2) << c.name;
    EXPECT_LE(r.transportRayCount + r.subdivisionRayCount, rays) << c.name;
    EXPECT_GE(r.transportRayCount, rays / 2 - 1) << c.name;
    double e2 = 0.0;
    for (const auto& b : r.radiosity) e2 += std::pow(b.x / 2.0 - 1.0, 2) / r.radiosity.size();
    EXPECT_LT(std::sqrt(e2), 1.5 * 0.5 * std::sqrt(384.0 / r.transportRayCount)) << c.name;
  }
  // Below the initial five probes a patch keeps plain cosine sampling: with
  // 3000 rays (3 probes a patch) nothing is subdivided and nothing probed
  // (GlobalDensity traces no probes and still subdivides).
  for (const auto& c : kConfigs) {
    if (std::string(c.strategy).find("Global") != std::string::npos) continue;
    auto sampler = makeSampler(c, 3);
    const SolverResult r = run(scene, *sampler, 3000, 5, 1e-3);
    EXPECT_EQ(r.subdivisionRayCount, 0u) << c.name;
    for (uint32_t p = 0; p < scene.patchCount(); ++p) EXPECT_EQ(sampler->complexity(p), 0.0);
  }
}

TEST(Strategies, LeafLimitGivesAClearError) {
  const SceneDescription d = hemirad::test::furnace(4, 0.5, 1.0);
  Scene scene(d);
  CriterionOptions co;
  co.subdivision = Subdivision::Regular;
  co.maxLevel = 3;
  HemisphereOptions ho;
  ho.maxLeaves = 1000;  // 96 patches x 256 leaves would need 24576
  auto s = makeSampler(strategyNamed("LocalDensity"), co, ho);
  try {
    run(scene, *s, 10000, 1);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("more than 1000 leaves"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("MaxLevel"), std::string::npos);
  }
}

TEST(Strategies, SubdivisionReportsProgressAndStopsWhenAsked) {
  // 13824 patches: the hemispheres are built in groups of 2048, each followed
  // by a report from the calling thread. Stopping at the third report ends
  // the solve there: no transport, B = E, marked aborted, balanced.
  const SceneDescription d = hemirad::test::furnace(48, 0.5, 1.0);
  Scene scene(d);
  auto count = [&](int stopAt, int& reports) {
    auto sampler =
        makeSampler(strategyNamed("VisibleSurface"), CriterionOptions{}, HemisphereOptions{});
    SolverOptions o = test::baselineOptions();
    o.rays = 2000000;
    o.seed = 3;
    o.progress = [&](double, const std::string& phase) {
      if (phase.find("% of the patches") == std::string::npos) return true;
      return ++reports != stopAt;
    };
    return solve(scene, *sampler, o);
  };
  int all = 0;
  const SolverResult full = count(-1, all);
  EXPECT_EQ(all, 7);  // ceil(13824 / 2048)
  EXPECT_FALSE(full.aborted);
  int reports = 0;
  const SolverResult r = count(3, reports);
  EXPECT_EQ(reports, 3);
  EXPECT_TRUE(r.aborted);
  EXPECT_EQ(r.transportRayCount, 0u);
  for (const auto& b : r.radiosity) EXPECT_EQ(b, glm::dvec3(1.0));
  EXPECT_LT(r.energy.balanceError(), 1e-12);
}

TEST(Strategies, ASubdividedPatchsDensityIsOneOverItsRaysWeights) {
  // Sampler::relativeDensity of a subdivided patch must be the density its
  // rays were drawn with: 1 / the weight of a ray drawn in that direction,
  // in the leaf it was drawn in, and a density: its cosine-weighted mean
  // over the hemisphere (sum over leaves of f_k rho_k) is 1.
  const Scene scene(hemirad::test::openBox());
  for (const char* strategy : {"VisibleSurface", "LocalDensity", "VisibleSurfaceDynamic"}) {
    SCOPED_TRACE(strategy);
    CriterionOptions co;
    co.maxLevel = 4;
    auto sampler = makeSampler(strategyNamed(strategy), co, HemisphereOptions{});
    sampler->prepare(scene);
    const SobolPoints points(3);
    std::vector<uint64_t> counts(scene.patchCount());
    for (uint32_t p = 0; p < counts.size(); ++p) counts[p] = 37 + 101 * (p % 7);
    sampler->beginIteration(counts, 5, points);
    const HemisphereSampler& h = hemi(sampler);
    size_t subdivided = 0, rays = 0, boundary = 0;
    for (uint32_t p = 0; p < scene.patchCount(); ++p) {
      const auto& leaves = h.hemisphere(p).leaves;
      if (leaves.empty()) {
        EXPECT_EQ(sampler->relativeDensity(p, glm::dvec3(0.3, 0.2, 0.9)), 1.0);
        continue;
      }
      ++subdivided;
      double mean = 0.0;
      for (size_t k = 0; k < leaves.size(); ++k) {
        const glm::dvec3 c = leaves[k].triangle.centroidDirection();
        EXPECT_EQ(h.leafAt(p, c), k);
        mean += leaves[k].projected / kPi * sampler->relativeDensity(p, c);
      }
      EXPECT_NEAR(mean, 1.0, 1e-12);
      std::vector<DirectionSample> dirs(counts[p]);
      sampler->sample(p, counts[p], 0, counts[p], points, 5, dirs.data());
      for (const auto& d : dirs) {
        ++rays;
        // A direction on a leaf's edge may be found in its neighbour.
        if (h.leafAt(p, d.local) != d.region) {
          ++boundary;
          continue;
        }
        EXPECT_NEAR(sampler->relativeDensity(p, d.local) * d.weight, 1.0, 1e-12);
      }
    }
    EXPECT_GT(subdivided, 0u);
    EXPECT_LE(boundary, rays / 1000);
  }
}

TEST(Strategies, SubdividedPatchesTakePartInBidirectionalTransfersAndDirectLight) {
  // Unbiased with the densities of subdivided hemispheres at both ends of a
  // line. Both squares emit 1 and are black: each one's irradiance is F,
  // with bidirectional transfers (lines between two subdivided patches),
  // and with direct light on the parallel pair with the receiver black
  // (next-event rays weighed against a subdivided emitter's rays). Over 60
  // seeds the mean error is within 6 standard errors (Student t, 59 degrees
  // of freedom: P ~ 1e-7 to fail if unbiased), the lines really are mixed
  // (gathered power is nonzero) and mixing is less noisy than shooting
  // alone with the same sampler (bidirectional at most 0.9x its sd).
  struct Case {
    SceneDescription d;
    double F;
  } cases[] = {{hemirad::test::parallelSquares(1.0), hemirad::test::parallelRectanglesF(1, 1, 1)},
               {hemirad::test::perpendicularSquares(), 0.200044}};
  for (auto& cs : cases) cs.d.emission[1] = glm::dvec3(1.0);
  SceneDescription direct = hemirad::test::parallelSquares(1.0);
  const uint64_t rays = 6000;
  for (const char* strategy : {"LocalDensity", "VisibleSurface"}) {
    for (const auto& cs : cases) {
      Scene scene(cs.d);
      auto sampler = makeSampler(strategyNamed(strategy), CriterionOptions{}, HemisphereOptions{});
      double sd[2] = {0.0, 0.0};
      for (const EstimatorKind estimator :
           {EstimatorKind::Shooting, EstimatorKind::Bidirectional}) {
        SCOPED_TRACE(std::string(strategy) +
                     (estimator == EstimatorKind::Shooting ? " shooting" : " bidirectional"));
        double sum = 0.0, sum2 = 0.0, gathered = 0.0;
        const int seeds = 60;
        for (int s = 0; s < seeds; ++s) {
          SolverOptions o = hemirad::test::baselineOptions();
          o.rays = rays;
          o.seed = 700 + s;
          o.points = PointSetKind::Sobol;
          o.estimator = estimator;
          const SolverResult r = solve(scene, *sampler, o);
          ASSERT_LT(r.energy.balanceError(), 1e-9);
          gathered += std::abs(r.energy.gatheringSurplus.x);
          for (const uint32_t p : {0u, 1u}) {
            const double err = r.irradiance[p].x - cs.F;
            sum += err;
            sum2 += err * err;
          }
        }
        for (const uint32_t p : {0u, 1u}) ASSERT_GT(hemi(sampler).complexity(p), 0.0);
        const double n = 2.0 * seeds, mean = sum / n;
        const double var = std::max(0.0, sum2 / n - mean * mean);
        // The two patches' errors are correlated: the standard error is of
        // seeds pairs, at most sd / sqrt(seeds).
        EXPECT_LT(std::abs(mean), 6.0 * std::sqrt(var / (seeds - 1.0)) + 1e-12);
        sd[estimator == EstimatorKind::Bidirectional] = std::sqrt(var);
        if (estimator == EstimatorKind::Bidirectional) EXPECT_GT(gathered, 0.0);
      }
      EXPECT_LT(sd[1], 0.9 * sd[0]) << strategy;
    }
    Scene scene(direct);
    auto sampler = makeSampler(strategyNamed(strategy), CriterionOptions{}, HemisphereOptions{});
    const double F = hemirad::test::parallelRectanglesF(1, 1, 1);
    double sum = 0.0, sum2 = 0.0;
    const int seeds = 60;
    for (int s = 0; s < seeds; ++s) {
      SolverOptions o = hemirad::test::baselineOptions();
      o.rays = rays;
      o.seed = 900 + s;
      o.directLight = true;
      const SolverResult r = solve(scene, *sampler, o);
      ASSERT_LT(r.energy.balanceError(), 1e-9);
      const double err = r.irradiance[1].x - F;
      sum += err;
      sum2 += err * err;
    }
    ASSERT_GT(hemi(sampler).complexity(0), 0.0);
    const double mean = sum / seeds, var = std::max(0.0, sum2 / seeds - mean * mean);
    EXPECT_LT(std::abs(mean), 6.0 * std::sqrt(var / (seeds - 1.0)) + 1e-12) << strategy;
  }
}
