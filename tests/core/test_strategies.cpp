// Every hemisphere strategy, regular and adaptive, with and without
// UniformFraction, is unbiased: analytic cases within statistical bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <glm/geometric.hpp>

#include "hemirad/criteria.h"
#include "hemirad/hemisphere_sampler.h"
#include "hemirad/solver.h"
#include "scenes.h"

using namespace hemirad;

namespace {

struct Config {
  const char* name;
  bool visible;
  Subdivision subdivision;
  double uniformFraction;
};

const Config kConfigs[] = {
    {"LocalDensity/Regular", false, Subdivision::Regular, 0.2},
    {"LocalDensity/Regular/UF0", false, Subdivision::Regular, 0.0},
    {"LocalDensity/Adaptive", false, Subdivision::Adaptive, 0.2},
    {"VisibleSurface/Adaptive", true, Subdivision::Adaptive, 0.2},
    {"VisibleSurface/Adaptive/UF0", true, Subdivision::Adaptive, 0.0},
};

std::unique_ptr<HemisphereSampler> makeSampler(const Config& c, int maxLevel = 2) {
  CriterionOptions co;
  co.subdivision = c.subdivision;
  co.maxLevel = maxLevel;
  co.densityThreshold = 1.0;
  HemisphereOptions ho;
  ho.uniformFraction = c.uniformFraction;
  return std::make_unique<HemisphereSampler>(
      c.visible ? makeVisibleSurfaceCriterion(co) : makeLocalDensityCriterion(co), ho);
}

SolverResult run(const Scene& scene, Sampler& sampler, uint64_t rays, uint64_t seed,
                 double threshold = 1e-6) {
  SolverOptions o;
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
  for (const auto& c : kConfigs) {
    auto sampler = makeSampler(c);
    const SolverResult r = run(scene, *sampler, rays, 31);
    double e2 = 0.0, mean = 0.0;
    for (const auto& b : r.radiosity) {
      e2 += std::pow(b.x / 2.0 - 1.0, 2) / r.radiosity.size();
      mean += b.x / r.radiosity.size();
    }
    EXPECT_LT(std::sqrt(e2), bound) << c.name;
    EXPECT_NEAR(mean, 2.0, 2e-5) << c.name;
    EXPECT_LT(r.energy.balanceError(), 1e-9) << c.name;
    EXPECT_GT(r.subdivisionRayCount, 0u) << c.name;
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
      // And the error is that of a ray estimate, not wild: within 4x binomial.
      EXPECT_LT(sd, 4 * std::sqrt(cs.F * (1 - cs.F) / rays)) << c.name;
    }
  }
}

TEST(Strategies, SubdivisionIsDeterministicAndCounted) {
  const SceneDescription d = hemirad::test::furnace(4, 0.5, 1.0);
  Scene scene(d);
  auto a = makeSampler(kConfigs[3]);
  auto b = makeSampler(kConfigs[3]);
  const Philox4x32 gen(1);
  const uint64_t ra = a->prepare(scene, gen), rb = b->prepare(scene, gen);
  EXPECT_EQ(ra, rb);
  for (uint32_t p = 0; p < scene.patchCount(); ++p) {
    ASSERT_EQ(a->hemisphere(p).leaves.size(), b->hemisphere(p).leaves.size());
    EXPECT_EQ(a->complexity(p), static_cast<double>(a->hemisphere(p).leaves.size()));
    double phi = 0.0;
    for (const auto& l : a->hemisphere(p).leaves) phi += l.projected;
    EXPECT_NEAR(phi, kPi, 1e-9);
  }
}

TEST(Strategies, AWallHidingClutterFoolsDensityNotVisibleSurface) {
  // The paper's figure 5: an emitter faces a wall; behind the wall, a cluster
  // of small patches. Probe rays towards the wall cross the wall and the
  // clutter (high local density) but see one surface (the wall). The share
  // of rays LocalDensity (regular) sends towards the wall is larger than
  // VisibleSurface's; both stay unbiased (the wall's irradiance agrees).
  using V = glm::dvec3;
  SceneDescription d;
  hemirad::test::addQuad(d, V(-1, -1, 0), V(1, -1, 0), V(1, 1, 0), V(-1, 1, 0), 1, V(0), V(1), 0);
  // The wall: x in [0.5, 1.5], z in [0.2, 2.2], facing -x (towards the emitter side).
  hemirad::test::addQuad(d, V(0.5, -1, 0.2), V(0.5, -1, 2.2), V(0.5, 1, 2.2), V(0.5, 1, 0.2), 1,
                         V(0.5), V(0), 1);
  // Clutter behind it: 6 x 6 small squares at x = 1.0, facing -x.
  hemirad::test::addQuad(d, V(1.0, -0.8, 0.4), V(1.0, -0.8, 2.0), V(1.0, 0.8, 2.0),
                         V(1.0, 0.8, 0.4), 6, V(0.5), V(0), 2);
  Scene scene(d);
  auto wallShare = [&](const Config& c) {
    auto s = makeSampler(c, 3);
    const Philox4x32 gen(5);
    s->prepare(scene, gen);
    s->beginIteration(std::vector<uint64_t>(scene.patchCount(), 100000), 0, gen);
    const auto rays = s->leafRays(0);
    const auto& leaves = s->hemisphere(0).leaves;
    const Frame f(scene.patch(0).normal);
    double toWall = 0.0, total = 0.0;
    for (size_t k = 0; k < leaves.size(); ++k) {
      const glm::dvec3 dir = f.toWorld(leaves[k].triangle.centroidDirection());
      const Hit h = scene.trace(scene.probeOrigin(0), dir, 0);
      total += rays[k];
      if (h.patch == 1) toWall += rays[k];
    }
    return toWall / total;
  };
  const double density = wallShare(kConfigs[1]);  // LocalDensity regular, UF 0
  const double visible = wallShare(kConfigs[4]);  // VisibleSurface, UF 0
  EXPECT_GT(density, 1.3 * visible) << density << " vs " << visible;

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
