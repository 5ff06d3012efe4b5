// The engine knowledge the VTK filter used to hold: the memory estimate and
// refusal (memory.h) against hand-computed scenes, and the tone map of
// RadiosityColor (tone_map.h): white point, white balance, clamping, sRGB.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hemirad/criteria.h"
#include "hemirad/memory.h"
#include "hemirad/scene.h"
#include "hemirad/tone_map.h"
#include "scenes.h"

using namespace hemirad;

namespace {

// Four patches, seven points, four triangles: 0 a reflecting quad (two
// triangles), 1 an emitting black triangle, 2 a reflecting patch without
// triangles, 3 a black non-emitting triangle. Patches 0 and 1 can shoot.
SceneDescription fourPatches() {
  SceneDescription d;
  d.points.assign(7, glm::dvec3(0.0));
  d.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 5}};
  d.trianglePatch = {0, 0, 1, 3};
  d.reflectance = {glm::dvec3(0.5), glm::dvec3(0.0), glm::dvec3(0.5), glm::dvec3(0.0)};
  d.emission = {glm::dvec3(0.0), glm::dvec3(1.0), glm::dvec3(0.0), glm::dvec3(0.0)};
  return d;
}

MemoryPlan plan(Strategy s, int maxLevel, Subdivision sub = Subdivision::Adaptive,
                uint64_t rays = 1000, uint32_t batches = 4) {
  CriterionOptions c;
  c.maxLevel = maxLevel;
  c.subdivision = sub;
  SolverOptions o;
  o.rays = rays;
  o.batches = batches;
  return memoryPlan(s, c, HemisphereOptions{}, o);
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST(Memory, EstimateOfAHandCountedScene) {
  const SceneDescription d = fourPatches();
  const MemoryCounts c = memoryCounts(d);
  EXPECT_EQ(c.triangles, 4u);
  EXPECT_EQ(c.points, 7u);
  EXPECT_EQ(c.patches, 4u);
  EXPECT_EQ(c.shooting, 2u);
  // scene: the fixed cost, 292 B x 4 triangles + 24 B x 7 points + the per-patch bytes x 4.
  const MemoryEstimate u = estimateMemory(d, plan(Strategy::Uniform, 8));
  EXPECT_EQ(kBytesPerTriangle, 292.0);
  EXPECT_EQ(u.scene, kFixedBytes + 292.0 * 4 + 24.0 * 7 + kSceneBytesPerPatch * 4);
  EXPECT_EQ(u.solver, kSolverBytesPerPatch * 4);
  EXPECT_EQ(u.hemispheres, 0.0);
  EXPECT_EQ(u.leafBound, 0u);
  EXPECT_EQ(u.total(), u.scene + u.solver);
  // VisibleSurface at MaxLevel 1 with 1000 rays: 250 probe rays for each of
  // the 2 patches that can shoot, more than the 13 vertices of the complete
  // subdivision: its 4^2 leaves each.
  const MemoryEstimate vs = estimateMemory(d, plan(Strategy::VisibleSurface, 1));
  EXPECT_EQ(vs.probeLimit, 250u);
  EXPECT_EQ(vs.leafBound, 32u);
  EXPECT_EQ(vs.hemispheres, kHemisphereBytesPerPatch * 4 + kBytesPerLeaf * 32);
  EXPECT_GE(kBytesPerLeaf, sizeof(HemisphereRegion) + sizeof(TriangleSampler) + 32);
  EXPECT_EQ(vs.rayLog, 0.0);
  EXPECT_EQ(vs.total(), u.total() + vs.hemispheres);
  // The Dynamic variant also logs 8 B per ray of an iteration: 1000 / 4 + 1.
  const MemoryEstimate dyn = estimateMemory(d, plan(Strategy::VisibleSurfaceDynamic, 1));
  EXPECT_EQ(dyn.rayLog, 8.0 * 251);
  EXPECT_EQ(dyn.hemispheres, vs.hemispheres + 8.0 * 251);
  // The sampler's leaf cap bounds the leaves.
  MemoryPlan capped = plan(Strategy::VisibleSurface, 1);
  capped.maxLeaves = 20;
  EXPECT_EQ(estimateMemory(d, capped).leafBound, 20u);
  EXPECT_EQ(plan(Strategy::Auto, 8).maxLeaves, HemisphereOptions{}.maxLeaves);
}

TEST(Memory, TheProbeLimitBoundsTheLeaves) {
  // 32 rays: 16 probe rays, 8 for each patch that shoots. The vertex-probe
  // criteria: the 5 initial probes and one split (3 midpoints), 7 leaves;
  // VisibleSurfaceNeighbours: 4 centres and one split (3 new), 7 leaves;
  // GlobalDensity counts centroids (no probes): 4^4 leaves at MaxLevel 3;
  // Auto takes 1/8 of the limit, 1: below its 10 first probes, none.
  const SceneDescription d = fourPatches();
  const std::pair<Strategy, uint64_t> cases[] = {{Strategy::LocalDensity, 14},
                                                 {Strategy::VisibleSurface, 14},
                                                 {Strategy::VisibleSurfaceNeighbours, 14},
                                                 {Strategy::GlobalDensity, 512},
                                                 {Strategy::Auto, 0}};
  for (const auto& [strategy, leaves] : cases) {
    SCOPED_TRACE(kStrategies[static_cast<size_t>(strategy)].name);
    const MemoryEstimate e =
        estimateMemory(memoryCounts(d), plan(strategy, 3, Subdivision::Adaptive, 32));
    EXPECT_EQ(e.probeLimit, 8u);
    EXPECT_EQ(e.leafBound, leaves);
  }
  // 1e6 rays on 500,000 shooting patches (the 8 GB for 311k patches
  // with Auto): one probe ray each, no leaves at all.
  MemoryCounts many;
  many.triangles = 1000000;
  many.points = 500000;
  many.patches = many.shooting = 500000;
  const MemoryEstimate a =
      estimateMemory(many, plan(Strategy::Auto, 3, Subdivision::Adaptive, 1000000));
  EXPECT_EQ(a.probeLimit, 1u);
  EXPECT_EQ(a.leafBound, 0u);
}

TEST(Memory, CriteriaBoundTheirOwnLeaves) {
  // Each criterion's maxLeaves against its build on a scene, at growing
  // probe limits: never below what it builds; Regular LocalDensity splits
  // everywhere, so it reaches the bound.
  const SceneDescription d = test::openBox();
  const Scene scene(d);
  for (const StrategySpec& s : kStrategies) {
    if (!s.criterion) continue;
    for (const Subdivision sub : {Subdivision::Regular, Subdivision::Adaptive}) {
      CriterionOptions o;
      o.maxLevel = 3;
      o.subdivision = sub;
      std::unique_ptr<Criterion> c = s.criterion(o);
      c->prepare(scene);
      for (const uint64_t limit : {uint64_t{4}, uint64_t{8}, uint64_t{20}, uint64_t{100},
                                   uint64_t{1000}, uint64_t{100000}}) {
        SCOPED_TRACE(std::string(s.name) + " limit " + std::to_string(limit));
        c->setProbeLimit(limit);
        for (uint32_t p = 0; p < scene.patchCount(); ++p) {
          const size_t built = c->build(scene, p).leaves.size();
          EXPECT_LE(built, c->maxLeaves(limit));
          if (s.id == Strategy::LocalDensity && sub == Subdivision::Regular)
            EXPECT_EQ(built, c->maxLeaves(limit));
        }
      }
    }
  }
  // The complete subdivision to MaxLevel 3: 256 leaves from its 145 vertices.
  CriterionOptions o;
  o.maxLevel = 3;
  const auto vs = makeVisibleSurfaceCriterion(o);
  EXPECT_EQ(vs->maxLeaves(4), 0u);
  EXPECT_EQ(vs->maxLeaves(5), 4u);
  EXPECT_EQ(vs->maxLeaves(8), 7u);
  EXPECT_EQ(vs->maxLeaves(145), 256u);
  EXPECT_LT(vs->maxLeaves(144), 256u);
}

// GlobalDensity's leaves are estimated from a sample of its patches, made
// without the ray tracer: every patch sampled (at most kLeafSamples shoot)
// gives exactly what the sampler builds; a sample of some gives at least the
// built total and a few percent more, far below the bound of every split.
TEST(Memory, GlobalDensityLeavesAreEstimatedFromASample) {
  CriterionOptions o;
  o.maxLevel = 3;
  o.densityThreshold = 4;
  auto built = [&](const SceneDescription& d) {
    const Scene scene(d);
    auto c = makeGlobalDensityCriterion(o);
    c->prepare(scene);
    uint64_t leaves = 0;
    for (uint32_t p = 0; p < scene.patchCount(); ++p)
      if (scene.patch(p).canShoot()) leaves += c->build(scene, p).leaves.size();
    return leaves;
  };
  const auto criterion = makeGlobalDensityCriterion(o);
  // The open box: 5 walls of 3 x 3 quads and a plate, 46 patches, all sampled.
  const SceneDescription box = test::openBox();
  const uint64_t boxLeaves = built(box);
  ASSERT_LT(boxLeaves, 46u * 256u);  // adaptive: not every split
  const LeafSample all = criterion->sampledLeaves(box, kLeafSamples);
  EXPECT_EQ(all.patches, 46u);
  EXPECT_EQ(all.total, static_cast<double>(boxLeaves));
  EXPECT_EQ(all.standardError, 0.0);
  // The furnace, 6 faces of 12 x 12 quads, 864 patches: 128 of them sampled.
  const SceneDescription furnace = test::furnace(12, 0.5, 1.0);
  const double total = static_cast<double>(built(furnace));
  const LeafSample some = criterion->sampledLeaves(furnace, kLeafSamples);
  EXPECT_EQ(some.patches, kLeafSamples);
  EXPECT_GT(some.standardError, 0.0);
  EXPECT_LE(std::abs(some.total - total), 3.0 * some.standardError);
  EXPECT_LE(some.total + 2.0 * some.standardError, 1.1 * total);
  EXPECT_LT(total, 0.75 * 864 * 256);
  // estimateMemory takes the sample's total plus two standard errors where
  // that is below the bound, and says so.
  const MemoryPlan global =
      memoryPlan(Strategy::GlobalDensity, o, HemisphereOptions{}, SolverOptions{});
  const MemoryEstimate e = estimateMemory(furnace, global);
  EXPECT_TRUE(e.sampled);
  EXPECT_FALSE(e.leafCapPassed);
  EXPECT_EQ(leafRefusal(e, global), "");
  EXPECT_EQ(e.leafBound, static_cast<uint64_t>(std::ceil(some.total + 2.0 * some.standardError)));
  const MemoryEstimate bound = estimateMemory(memoryCounts(furnace), global);
  EXPECT_FALSE(bound.sampled);
  EXPECT_EQ(bound.leafBound, 864u * 256u);
  EXPECT_DOUBLE_EQ(bound.hemispheres - e.hemispheres,
                   kBytesPerLeaf * static_cast<double>(bound.leafBound - e.leafBound));
  EXPECT_TRUE(has(memoryRefusal(e, global, MemoryLimit{1}),
                  "for about " + std::to_string(e.leafBound) +
                      " leaves at MaxLevel 3 (from a sample of the patches)), more than"));
  // Clearly past the sampler's cap: refused before the subdivision is built.
  MemoryPlan capped = global;
  capped.maxLeaves = static_cast<uint64_t>(0.5 * total);
  const MemoryEstimate ec = estimateMemory(furnace, capped);
  EXPECT_TRUE(ec.leafCapPassed);
  EXPECT_EQ(leafRefusal(ec, capped),
            "the hemisphere subdivision would need about " +
                std::to_string(static_cast<uint64_t>(std::llround(some.total))) +
                " leaves (estimated from 128 patches' subdivisions), more than the limit of " +
                std::to_string(capped.maxLeaves) +
                "; lower MaxLevel, raise DensityThreshold or use the Uniform strategy");
  capped.maxLeaves = static_cast<uint64_t>(total);  // within the sample's error: built
  EXPECT_FALSE(estimateMemory(furnace, capped).leafCapPassed);
  // Regular subdivision takes every split: the bound is exact, no sample.
  o.subdivision = Subdivision::Regular;
  EXPECT_LT(makeGlobalDensityCriterion(o)->sampledLeaves(furnace, kLeafSamples).total, 0.0);
}

TEST(Memory, PlanFollowsTheStrategyTable) {
  for (const StrategySpec& s : kStrategies) {
    SCOPED_TRACE(s.name);
    const MemoryPlan p = plan(s.id, 3, Subdivision::Regular);
    EXPECT_EQ(p.hemispheres(), s.criterion != nullptr);
    EXPECT_EQ(p.coarser != nullptr, s.criterion != nullptr);
    EXPECT_EQ(p.dynamic, s.sampler == &makeDynamicHemisphereSampler);
    EXPECT_EQ(p.maxLevel, 3);
    EXPECT_EQ(p.probeBudget, 500u);
  }
  EXPECT_EQ(plan(Strategy::VisibleSurface, 0).coarser, nullptr);
  EXPECT_THROW(plan(static_cast<Strategy>(99), 3), std::invalid_argument);
}

TEST(Memory, RefusalNamesTheEstimateTheLimitAndOnlyUsefulAdvice) {
  const SceneDescription d = fourPatches();
  // MaxLevel 8 with 2^24 rays: 2^22 probe rays a patch, more than the
  // complete subdivision's 131585 vertices: 2 x 4^9 leaves.
  const MemoryPlan vs = plan(Strategy::VisibleSurface, 8, Subdivision::Adaptive, 1u << 24);
  const MemoryEstimate e = estimateMemory(d, vs);
  ASSERT_EQ(e.leafBound, 524288u);
  const double mib = e.total() / (1 << 20);
  EXPECT_EQ(memoryRefusal(e, vs, MemoryLimit{}), "");                                // no limit
  EXPECT_EQ(memoryRefusal(e, vs, MemoryLimit{static_cast<uint64_t>(mib) + 1}), "");  // fits
  const std::string m = memoryRefusal(e, vs, MemoryLimit{100});
  EXPECT_EQ(m, "the solve would need about " + formatMiB(e.total()) +
                   " (estimate: scene and ray-tracing index " + formatMiB(e.scene) + ", solver " +
                   formatMiB(e.solver) + ", hemispheres " + formatMiB(e.hemispheres) +
                   " for up to 524288 leaves at MaxLevel 8 and 4194304 probe rays a patch), more "
                   "than MemoryLimit 100 MiB; lower MaxLevel, use the Uniform strategy or raise "
                   "MemoryLimit");
  // Regular or Adaptive, the bound is the same: Adaptive is never advised.
  for (const Strategy s : {Strategy::VisibleSurface, Strategy::LocalDensity})
    for (const Subdivision sub : {Subdivision::Regular, Subdivision::Adaptive})
      EXPECT_FALSE(has(memoryRefusal(e, plan(s, 8, sub, 1u << 24), MemoryLimit{100}), "Adaptive"));
  // The automatic limit says so.
  EXPECT_TRUE(has(memoryRefusal(e, vs, MemoryLimit{100, true}),
                  "more than MemoryLimit 100 MiB (automatic: 3/4 of the physical memory); "));
}

TEST(Memory, AdviceNamesOnlyWhatLowersTheEstimate) {
  // Many patches, each with few probe rays: the probes bound the leaves, so
  // fewer Rays help and a lower MaxLevel does not (until it is below what
  // the probes allow).
  MemoryCounts many;
  many.triangles = 200000;
  many.points = 100000;
  many.patches = many.shooting = 100000;
  const MemoryPlan probeBound = plan(Strategy::VisibleSurface, 3, Subdivision::Adaptive, 4000000);
  const MemoryEstimate ep = estimateMemory(many, probeBound);
  EXPECT_EQ(ep.probeLimit, 20u);
  EXPECT_TRUE(ep.fewerRaysHelp);
  EXPECT_FALSE(ep.lowerLevelHelps);
  const std::string mp = memoryRefusal(ep, probeBound, MemoryLimit{10});
  EXPECT_TRUE(has(mp,
                  "; lower Rays (the subdivision's probes are half of them), use the Uniform "
                  "strategy or raise MemoryLimit"))
      << mp;
  EXPECT_FALSE(has(mp, "MaxLevel,")) << mp;
  // GlobalDensity shoots no probes: fewer Rays never lower its leaves.
  const MemoryPlan global = plan(Strategy::GlobalDensity, 3, Subdivision::Adaptive, 4000000);
  const std::string mg = memoryRefusal(estimateMemory(many, global), global, MemoryLimit{10});
  EXPECT_TRUE(has(mg, "; lower MaxLevel, use the Uniform strategy or raise MemoryLimit")) << mg;
  EXPECT_FALSE(has(mg, "Rays")) << mg;
}

TEST(Memory, AdviceFollowsWhatDominates) {
  // A big mesh with Uniform: only a coarser mesh (or the limit) helps.
  SceneDescription big;
  big.points.assign(3, glm::dvec3(0.0));
  const uint32_t n = 1u << 18;
  big.triangles.assign(n, {0, 1, 2});
  big.trianglePatch.resize(n);
  for (uint32_t i = 0; i < n; ++i) big.trianglePatch[i] = i;
  big.reflectance.assign(n, glm::dvec3(0.5));
  big.emission.assign(n, glm::dvec3(0.0));
  const MemoryPlan uniform = plan(Strategy::Uniform, 3);
  const MemoryEstimate eu = estimateMemory(big, uniform);
  const std::string mu = memoryRefusal(eu, uniform, MemoryLimit{100});
  EXPECT_TRUE(has(mu, "; use a coarser mesh (fewer triangles and patches) or raise MemoryLimit"));
  EXPECT_FALSE(has(mu, "MaxLevel")) << mu;
  // MaxLevel 0 with probes enough: 4 leaves a patch outweigh its triangle
  // and state, but MaxLevel cannot go lower and fewer Rays would not change
  // the 4 leaves until the patches have under 5 probes each... which half
  // the Rays does not reach here.
  const MemoryPlan level0 =
      plan(Strategy::VisibleSurface, 0, Subdivision::Adaptive, uint64_t{1} << 26);
  const MemoryEstimate e0 = estimateMemory(big, level0);
  ASSERT_GT(e0.hemispheres, e0.scene + e0.solver);
  EXPECT_TRUE(has(memoryRefusal(e0, level0, MemoryLimit{100}),
                  "; use the Uniform strategy or raise MemoryLimit"));
  // A Dynamic strategy's ray log dominating: fewer rays per batch help, MaxLevel does not.
  const MemoryPlan log =
      plan(Strategy::VisibleSurfaceDynamic, 0, Subdivision::Adaptive, uint64_t{1} << 31, 2);
  const MemoryEstimate el = estimateMemory(fourPatches(), log);
  const std::string m = memoryRefusal(el, log, MemoryLimit{100});
  EXPECT_TRUE(has(m, "; lower Rays or raise Batches")) << m;
  EXPECT_FALSE(has(m, "MaxLevel,")) << m;
  EXPECT_TRUE(has(m, "raise MemoryLimit")) << m;
  // At 64 batches (the most), raising them cannot help.
  const MemoryPlan log64 =
      plan(Strategy::VisibleSurfaceDynamic, 0, Subdivision::Adaptive, uint64_t{1} << 37, 64);
  const std::string m64 =
      memoryRefusal(estimateMemory(fourPatches(), log64), log64, MemoryLimit{100});
  EXPECT_TRUE(has(m64, "; lower Rays (a Dynamic")) << m64;
  EXPECT_FALSE(has(m64, "Batches")) << m64;
}

TEST(Memory, OutOfMemoryNamesTheStepTheEstimateAndTheAdvice) {
  const MemoryPlan vs = plan(Strategy::VisibleSurface, 8, Subdivision::Adaptive, 1u << 24);
  const MemoryEstimate e = estimateMemory(fourPatches(), vs);
  EXPECT_EQ(outOfMemory("solving", e, vs, MemoryLimit{4096}),
            "out of memory while solving: the estimate was " + formatMiB(e.total()) +
                " (MemoryLimit 4096 MiB); lower MaxLevel, use the Uniform strategy or free memory "
                "for it");
  EXPECT_EQ(outOfMemory("reading the mesh", e, vs, MemoryLimit{}),
            "out of memory while reading the mesh: the estimate was " + formatMiB(e.total()) +
                "; lower MaxLevel, use the Uniform strategy or free memory for it");
}

TEST(Memory, FormatMiB) {
  EXPECT_EQ(formatMiB(1.5 * (1 << 20)), "1.5 MiB");
  EXPECT_EQ(formatMiB(2048.0 * (1 << 20)), "2048 MiB");
}

namespace {

Patch patch(double area, glm::dvec3 emission = glm::dvec3(0.0)) {
  Patch p;
  p.area = area;
  p.emission = emission;
  return p;
}

ToneMapOptions noBalance() {
  ToneMapOptions o;
  o.whiteBalance = false;
  return o;
}

}  // namespace

TEST(ToneMap, SrgbEncodingOfKnownValues) {
  EXPECT_EQ(srgbByte(0.0), 0);
  EXPECT_EQ(srgbByte(1.0), 255);
  EXPECT_EQ(srgbByte(0.001), 3);       // linear segment: 12.92 c
  EXPECT_EQ(srgbByte(0.0031308), 10);  // the knee
  EXPECT_EQ(srgbByte(0.18), 118);      // 1.055 c^(1/2.4) - 0.055
  EXPECT_EQ(srgbByte(0.5), 188);
  EXPECT_EQ(srgbByte(0.9), 243);
  // Clamped to [0, 1]; non-finite values are black.
  EXPECT_EQ(srgbByte(-1.0), 0);
  EXPECT_EQ(srgbByte(7.0), 255);
  EXPECT_EQ(srgbByte(std::nan("")), 0);
  EXPECT_EQ(srgbByte(INFINITY), 0);
  EXPECT_DOUBLE_EQ(luminance({1, 0, 0}), 0.2126);
  EXPECT_DOUBLE_EQ(luminance({0, 1, 0}), 0.7152);
  EXPECT_DOUBLE_EQ(luminance({0, 0, 1}), 0.0722);
}

TEST(ToneMap, WhitePointIsThe90thPercentileOfNonEmitters) {
  // Grey radiosities 1..10 on non-emitting patches: the 90th percentile
  // (linear between order statistics) is 9 + 0.1 (10 - 9) = 9.1. A bright
  // emitter and a patch without area do not count.
  std::vector<Patch> patches;
  std::vector<glm::dvec3> radiosity;
  for (int i = 1; i <= 10; ++i) {
    patches.push_back(patch(1.0));
    radiosity.push_back(glm::dvec3(i));
  }
  patches.push_back(patch(1.0, glm::dvec3(100.0)));
  radiosity.push_back(glm::dvec3(100.0));
  patches.push_back(patch(0.0));
  radiosity.push_back(glm::dvec3(1000.0));
  ToneMap t = makeToneMap(patches, radiosity, noBalance());
  EXPECT_NEAR(t.whitePoint, 9.1, 1e-12);
  EXPECT_EQ(t.scale, glm::dvec3(1.0 / t.whitePoint));
  // The white point is white, the brightest saturates, half of it is 188.
  EXPECT_EQ(t(glm::dvec3(t.whitePoint)), (std::array<uint8_t, 3>{255, 255, 255}));
  EXPECT_EQ(t(glm::dvec3(100.0)), (std::array<uint8_t, 3>{255, 255, 255}));
  EXPECT_EQ(t(glm::dvec3(0.5 * t.whitePoint)), (std::array<uint8_t, 3>{188, 188, 188}));
  EXPECT_EQ(t(glm::dvec3(-1.0)), (std::array<uint8_t, 3>{0, 0, 0}));
  // Exposure +1 doubles; an explicit white point is used as it is.
  ToneMapOptions o = noBalance();
  o.exposure = 1.0;
  o.whitePoint = 4.0;
  t = makeToneMap(patches, radiosity, o);
  EXPECT_EQ(t.whitePoint, 4.0);
  EXPECT_EQ(t.scale, glm::dvec3(0.5));
  // When every patch emits, the percentile is over all of them.
  const std::vector<Patch> lamps(3, patch(1.0, glm::dvec3(1.0)));
  t = makeToneMap(lamps, {glm::dvec3(1.0), glm::dvec3(2.0), glm::dvec3(3.0)}, noBalance());
  EXPECT_NEAR(t.whitePoint, 2.8, 1e-12);
  // Nothing lit: no white point, everything black.
  t = makeToneMap({patch(1.0)}, {glm::dvec3(0.0)}, noBalance());
  EXPECT_EQ(t.whitePoint, 0.0);
  EXPECT_EQ(t(glm::dvec3(5.0)), (std::array<uint8_t, 3>{0, 0, 0}));
}

TEST(ToneMap, WhiteBalanceMakesTheLightsColourWhite) {
  // The lamp (2, 1, 0.5) W/m^2 on 2 m^2: power (4, 2, 1) W, luminance
  // y = 2.353; the balance is power / y (luminance 1).
  const glm::dvec3 lamp(2.0, 1.0, 0.5);
  const std::vector<Patch> patches = {patch(2.0, lamp), patch(1.0), patch(1.0)};
  const std::vector<glm::dvec3> radiosity = {lamp, 0.3 * lamp, 0.1 * lamp};
  const ToneMap t = makeToneMap(patches, radiosity, ToneMapOptions{});
  const glm::dvec3 power(4.0, 2.0, 1.0);
  const double y = luminance(power);
  EXPECT_NEAR(y, 2.353, 1e-12);
  const glm::dvec3 balance = power / y;
  EXPECT_NEAR(luminance(balance), 1.0, 1e-15);
  // Balanced, the lamp's colour is grey: lamp / balance = y / 2. The white
  // point is the 90th percentile of the two receivers' balanced luminance,
  // 0.05 y + 0.9 (0.15 y - 0.05 y) = 0.14 y.
  EXPECT_NEAR(t.whitePoint, 0.14 * y, 1e-12);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(t.scale[c], 1.0 / (t.whitePoint * balance[c]), 1e-12);
  // Light of the lamp's colour comes out grey.
  const auto grey = t(0.2 * lamp);
  EXPECT_EQ(grey[0], grey[1]);
  EXPECT_EQ(grey[1], grey[2]);
  EXPECT_GT(grey[0], 0);
  EXPECT_LT(grey[0], 255);
  // A light without a blue channel cannot be balanced: the colours stay as they are.
  const std::vector<Patch> yellow = {patch(1.0, glm::dvec3(1.0, 1.0, 0.0)), patch(1.0)};
  const ToneMap u =
      makeToneMap(yellow, {glm::dvec3(1.0, 1.0, 0.0), glm::dvec3(0.5)}, ToneMapOptions{});
  EXPECT_EQ(u.scale, glm::dvec3(1.0 / u.whitePoint));
}
