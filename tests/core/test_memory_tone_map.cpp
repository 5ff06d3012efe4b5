// The engine knowledge the VTK filter used to hold: the memory estimate and
// refusal (memory.h) against hand-computed scenes, and the tone map of
// RadiosityColor (tone_map.h): white point, white balance, clamping, sRGB.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hemirad/memory.h"
#include "hemirad/tone_map.h"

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
  // scene: 292 B x 4 triangles + 24 B x 7 points + 400 B x 4 patches; solver 310 B x 4.
  const MemoryEstimate u = estimateMemory(d, plan(Strategy::Uniform, 8));
  EXPECT_EQ(u.scene, 292.0 * 4 + 24.0 * 7 + 400.0 * 4);
  EXPECT_EQ(u.solver, 310.0 * 4);
  EXPECT_EQ(u.hemispheres, 0.0);
  EXPECT_EQ(u.leafBound, 0u);
  EXPECT_EQ(u.total(), 2936.0 + 1240.0);
  // VisibleSurface at MaxLevel 1: 4^2 leaves for each of the 2 patches that can shoot.
  const MemoryEstimate vs = estimateMemory(d, plan(Strategy::VisibleSurface, 1));
  EXPECT_EQ(vs.leafBound, 32u);
  EXPECT_EQ(vs.hemispheres, kBytesPerLeaf * 32);
  EXPECT_GE(kBytesPerLeaf, sizeof(HemisphereRegion) + sizeof(TriangleSampler) + 32);
  EXPECT_EQ(vs.rayLog, 0.0);
  EXPECT_EQ(vs.total(), 2936.0 + 1240.0 + kBytesPerLeaf * 32);
  // The Dynamic variant also logs 8 B per ray of an iteration: 1000 / 4 + 1.
  const MemoryEstimate dyn = estimateMemory(d, plan(Strategy::VisibleSurfaceDynamic, 1));
  EXPECT_EQ(dyn.rayLog, 8.0 * 251);
  EXPECT_EQ(dyn.hemispheres, kBytesPerLeaf * 32 + 8.0 * 251);
  // The sampler's leaf cap bounds the leaves.
  MemoryPlan capped = plan(Strategy::Auto, 1);
  capped.maxLeaves = 20;
  EXPECT_EQ(estimateMemory(d, capped).leafBound, 20u);
  EXPECT_EQ(plan(Strategy::Auto, 8).maxLeaves, HemisphereOptions{}.maxLeaves);
}

TEST(Memory, PlanFollowsTheStrategyTable) {
  for (const StrategySpec& s : kStrategies) {
    SCOPED_TRACE(s.name);
    const MemoryPlan p = plan(s.id, 3, Subdivision::Regular);
    EXPECT_EQ(p.hemispheres, s.criterion != nullptr);
    EXPECT_EQ(p.dynamic, s.sampler == &makeDynamicHemisphereSampler);
    EXPECT_EQ(p.maxLevel, 3);
    EXPECT_FALSE(plan(s.id, 3, Subdivision::Adaptive).adaptiveWouldHelp);
  }
  EXPECT_TRUE(plan(Strategy::LocalDensity, 3, Subdivision::Regular).adaptiveWouldHelp);
  EXPECT_TRUE(plan(Strategy::GlobalDensityDynamic, 3, Subdivision::Regular).adaptiveWouldHelp);
  EXPECT_FALSE(plan(Strategy::VisibleSurface, 3, Subdivision::Regular).adaptiveWouldHelp);
  EXPECT_FALSE(plan(Strategy::Auto, 3, Subdivision::Regular).adaptiveWouldHelp);
  EXPECT_THROW(plan(static_cast<Strategy>(99), 3), std::invalid_argument);
}

TEST(Memory, RefusalNamesTheEstimateTheLimitAndOnlyUsefulAdvice) {
  const SceneDescription d = fourPatches();
  // MaxLevel 8: 2 x 4^9 leaves = 524288 x kBytesPerLeaf (512 B: 256 MiB).
  const MemoryPlan vs = plan(Strategy::VisibleSurface, 8);
  const MemoryEstimate e = estimateMemory(d, vs);
  const double mib = kBytesPerLeaf * 524288 / (1 << 20);
  EXPECT_EQ(memoryRefusal(e, vs, MemoryLimit{}), "");                                // no limit
  EXPECT_EQ(memoryRefusal(e, vs, MemoryLimit{static_cast<uint64_t>(mib) + 1}), "");  // fits
  const std::string m = memoryRefusal(e, vs, MemoryLimit{100});
  const std::string need = formatMiB(kBytesPerLeaf * 524288);
  EXPECT_EQ(m, "the solve would need about " + need +
                   " (estimate: scene and ray-tracing index 0.0 MiB, solver 0.0 MiB, hemispheres " +
                   need +
                   " for up to 524288 leaves at MaxLevel 8), more than MemoryLimit 100 MiB; lower "
                   "MaxLevel, use the Uniform strategy or raise MemoryLimit");
  // VisibleSurface is always adaptive, so Regular does not make Adaptive advice right.
  const MemoryPlan vsRegular = plan(Strategy::VisibleSurface, 8, Subdivision::Regular);
  EXPECT_FALSE(has(memoryRefusal(e, vsRegular, MemoryLimit{100}), "Adaptive"));
  // LocalDensity honours Subdivision: Adaptive is advised when Regular is set, only then.
  const MemoryPlan ldRegular = plan(Strategy::LocalDensity, 8, Subdivision::Regular);
  EXPECT_TRUE(has(memoryRefusal(e, ldRegular, MemoryLimit{100}),
                  "lower MaxLevel, use Adaptive subdivision, use the Uniform strategy or raise "
                  "MemoryLimit"));
  const MemoryPlan ldAdaptive = plan(Strategy::LocalDensity, 8, Subdivision::Adaptive);
  EXPECT_FALSE(has(memoryRefusal(e, ldAdaptive, MemoryLimit{100}), "Adaptive"));
  // The automatic limit says so.
  EXPECT_TRUE(has(memoryRefusal(e, vs, MemoryLimit{100, true}),
                  "more than MemoryLimit 100 MiB (automatic: 3/4 of the physical memory); "));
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
  EXPECT_TRUE(has(memoryRefusal(eu, uniform, MemoryLimit{100}),
                  "; use a coarser mesh (fewer triangles and patches) or raise MemoryLimit"));
  // MaxLevel 0: 4 leaves a patch (1600 B) outweigh its triangle and state
  // (292 + 710 B), but MaxLevel cannot go lower.
  const MemoryPlan level0 = plan(Strategy::VisibleSurface, 0);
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
