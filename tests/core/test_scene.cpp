#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "hemirad/criteria.h"
#include "hemirad/sampler.h"
#include "hemirad/solver.h"
#include "hemirad/strategy.h"
#include "hemirad/view_factors.h"
#include "scenes.h"

using namespace hemirad;

namespace {
std::string errorOf(const SceneDescription& d) {
  try {
    Scene s(d);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(SceneInput, RejectsReflectanceOutsideZeroOne) {
  SceneDescription d = hemirad::test::parallelSquares(1);
  d.patchLabel = {10, 11};
  d.reflectance[1] = glm::dvec3(0.5, 1.0, 0.5);
  const std::string m = errorOf(d);
  EXPECT_NE(m.find("cell 11"), std::string::npos) << m;
  EXPECT_NE(m.find("Reflectance channel 1 is 1"), std::string::npos) << m;
  d.reflectance[1] = glm::dvec3(-0.1);
  EXPECT_NE(errorOf(d).find("is -0.1"), std::string::npos);
  d.reflectance[1] = glm::dvec3(std::nan(""));
  EXPECT_NE(errorOf(d).find("is nan"), std::string::npos) << errorOf(d);
}

// Patches come in the filter's canonical order, not in cell order: the
// message names the bad cell of the lowest id, and counts the others.
TEST(SceneInput, BadMaterialsNameTheLowestCellAndCountTheRest) {
  SceneDescription d = hemirad::test::furnace(2, 0.5, 1.0);
  for (size_t p = 0; p < d.reflectance.size(); ++p)
    d.patchLabel.push_back(static_cast<int64_t>(100 - p));
  d.reflectance[3] = glm::dvec3(1.5);
  d.emission[7] = glm::dvec3(-1.0);
  d.reflectance[9] = glm::dvec3(2.0);
  const std::string m = errorOf(d);
  EXPECT_EQ(m.rfind("cell 91: Reflectance channel 0 is 2;", 0), 0u) << m;
  EXPECT_NE(m.find("(and 2 other cells with a bad material)"), std::string::npos) << m;
  d.reflectance[9] = glm::dvec3(0.5);
  d.reflectance[3] = glm::dvec3(0.5);
  EXPECT_EQ(errorOf(d).find("other"), std::string::npos) << errorOf(d);
  EXPECT_EQ(errorOf(d).rfind("cell 93: Emission channel 0 is -1;", 0), 0u) << errorOf(d);
}

TEST(SceneInput, RejectsBadEmission) {
  SceneDescription d = hemirad::test::parallelSquares(1);
  d.emission[0] = glm::dvec3(1, -2, 1);
  EXPECT_NE(errorOf(d).find("Emission channel 1 is -2"), std::string::npos) << errorOf(d);
  d.emission[0] = glm::dvec3(1, 1, std::numeric_limits<double>::infinity());
  EXPECT_NE(errorOf(d).find("Emission channel 2 is inf"), std::string::npos) << errorOf(d);
}

TEST(SceneInput, RejectsNonFinitePoints) {
  SceneDescription d = hemirad::test::parallelSquares(1);
  d.points[5].y = std::nan("");
  EXPECT_NE(errorOf(d).find("point 5 (of patch 1) has a non-finite coordinate (0, nan, "),
            std::string::npos)
      << errorOf(d);
}

TEST(SceneInput, RejectsBadIndices) {
  SceneDescription d = hemirad::test::parallelSquares(1);
  d.triangles[0][2] = 99;
  EXPECT_NE(errorOf(d).find("refers to point 99"), std::string::npos) << errorOf(d);
}

TEST(SceneInput, ZeroAreaPatchesTakeNoPart) {
  SceneDescription d = hemirad::test::parallelSquares(1);
  // A collinear (zero-area) patch that emits.
  const uint32_t b = static_cast<uint32_t>(d.points.size());
  d.points.insert(d.points.end(), {{0, 0, 0.5}, {0.5, 0, 0.5}, {1, 0, 0.5}});
  d.triangles.push_back({b, b + 1, b + 2});
  d.trianglePatch.push_back(2);
  d.reflectance.push_back(glm::dvec3(0.5));
  d.emission.push_back(glm::dvec3(3.0));
  d.surfaceId.push_back(2);
  Scene s(d);
  EXPECT_EQ(s.degeneratePatchCount(), 1u);
  EXPECT_EQ(s.patch(2).area, 0.0);
  UniformSampler u;
  SolverOptions o = test::baselineOptions();
  o.rays = 10000;
  const SolverResult r = solve(s, u, o);
  EXPECT_EQ(r.transportRays[2], 0u);
  EXPECT_NEAR(r.energy.emitted.x, 1.0, 1e-12);  // only the unit emitter
  EXPECT_LT(r.energy.balanceError(), 1e-9);
}

TEST(SceneInput, NoEmitterGivesZeroAndAWarning) {
  SceneDescription d = hemirad::test::parallelSquares(1);
  d.emission[0] = glm::dvec3(0.0);
  Scene s(d);
  UniformSampler u;
  SolverOptions o = test::baselineOptions();
  o.rays = 1000;
  const SolverResult r = solve(s, u, o);
  EXPECT_EQ(r.radiosity[0], glm::dvec3(0.0));
  EXPECT_EQ(r.radiosity[1], glm::dvec3(0.0));
  EXPECT_EQ(r.transportRayCount, 0u);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("no patch emits"), std::string::npos);
  EXPECT_EQ(r.energy.balanceError(), 0.0);
  // The only emitter has no area: it keeps its Radiosity = Emission, so
  // "no patch emits" would be wrong; the warning names it.
  SceneDescription flat = hemirad::test::parallelSquares(1);
  flat.patchLabel = {4, 5};
  flat.emission[1] = glm::dvec3(0.0);
  for (int v = 0; v < 4; ++v) flat.points[v] = glm::dvec3(0.5, 0.5, 0.0);  // the emitter's
  Scene fs(flat);
  ASSERT_EQ(fs.patch(0).area, 0.0);
  const SolverResult fr = solve(fs, u, o);
  ASSERT_FALSE(fr.warnings.empty());
  EXPECT_NE(fr.warnings[0].find("no light enters the scene: the 1 patch that emits has zero area "
                                "(the first: cell 4)"),
            std::string::npos)
      << fr.warnings[0];
}

TEST(SceneInput, EmptySceneIsNotAnError) {
  SceneDescription d;
  Scene s(d);
  UniformSampler u;
  SolverOptions o = test::baselineOptions();
  const SolverResult r = solve(s, u, o);
  EXPECT_TRUE(r.radiosity.empty());
}

TEST(SceneGeometry, PatchAreaNormalCentroid) {
  const SceneDescription d = hemirad::test::furnace(2, 0.5, 1.0);
  Scene s(d);
  ASSERT_EQ(s.patchCount(), 24u);
  for (const auto& p : s.patches()) {
    EXPECT_NEAR(p.area, 0.25, 1e-12);
    // Inward: the normal points to the cube centre (recentred at 0).
    EXPECT_LT(glm::dot(p.normal, p.centroid), 0.0);
  }
  EXPECT_NEAR(glm::length(s.center() - glm::dvec3(0.5)), 0.0, 1e-12);
}

TEST(SceneGeometry, TraceExcludesSourceAndReportsSide) {
  const SceneDescription d = hemirad::test::parallelSquares(1);
  Scene s(d);
  const glm::dvec3 c = s.center();
  // From the emitter's centre straight up: the receiver's front face.
  Hit h = s.trace(glm::dvec3(0.5, 0.5, 0.0) - c, glm::dvec3(0, 0, 1), 0);
  EXPECT_EQ(h.patch, 1u);
  EXPECT_TRUE(h.frontFace);
  EXPECT_NEAR(h.distance, 1.0, 1e-6);
  // From above the receiver downwards: its back face.
  h = s.trace(glm::dvec3(0.5, 0.5, 2.0) - c, glm::dvec3(0, 0, -1), kNoPatch);
  EXPECT_EQ(h.patch, 1u);
  EXPECT_FALSE(h.frontFace);
  // The same ray excluding the receiver reaches the emitter's back.
  h = s.trace(glm::dvec3(0.5, 0.5, 2.0) - c, glm::dvec3(0, 0, -1), 1);
  EXPECT_EQ(h.patch, 0u);
  h = s.trace(glm::dvec3(0.5, 0.5, 0.0) - c, glm::dvec3(1, 0, 0), 0);
  EXPECT_EQ(h.patch, kNoPatch);
}

TEST(SceneGeometry, SurfacesAreDerivedWithoutSurfaceIds) {
  // The furnace's faces are flat grids of patches with equal materials: one
  // surface per face (edges matched by coordinates: its quads share no point
  // ids). Across a cube edge the normals differ by 90 degrees: no joining.
  SceneDescription d = hemirad::test::furnace(4, 0.5, 1.0);
  d.surfaceId.clear();
  Scene s(d);
  std::set<int64_t> surfaces;
  for (const auto& p : s.patches()) surfaces.insert(p.surfaceId);
  EXPECT_EQ(surfaces.size(), 6u);
  for (uint32_t p = 0; p < s.patchCount(); ++p)  // a face is 16 consecutive patches
    EXPECT_EQ(s.patch(p).surfaceId, s.patch(p - p % 16).surfaceId);
  // A different reflectance splits a face.
  d.reflectance[5] = glm::dvec3(0.4);
  Scene t(d);
  std::set<int64_t> split;
  for (const auto& p : t.patches()) split.insert(p.surfaceId);
  EXPECT_EQ(split.size(), 7u);
  // Facets of a coarse sphere differ by more than a degree: all separate.
  SceneDescription sphere = hemirad::test::sphereInterior(6, 12, 0.5, 0.5, 1.0);
  Scene u(sphere);
  std::set<int64_t> facets;
  for (const auto& p : u.patches()) facets.insert(p.surfaceId);
  EXPECT_EQ(facets.size(), u.patchCount());
}

TEST(SceneGeometry, CoincidentCopiesAreFound) {
  using V = glm::dvec3;
  // The furnace's 4 x 4 floor (z = 0, facing +z) and a 2 x 2 copy of its
  // first quarter: the copy's 4 patches and the 4 floor patches under them.
  SceneDescription d = test::furnace(4, 0.5, 1.0);
  EXPECT_EQ(Scene(d).coincidentPatchCount(), 0u);
  SceneDescription copy = d;
  test::addQuad(copy, V(0, 0, 0), V(0.5, 0, 0), V(0.5, 0.5, 0), V(0, 0.5, 0), 2, V(0.5), V(1), 9);
  const Scene scene(copy);
  EXPECT_EQ(scene.coincidentPatchCount(), 8u);
  for (uint32_t p = 0; p < scene.patchCount(); ++p) {
    const uint32_t q = scene.patch(p).coincidentWith;
    if (q == kNoPatch) continue;
    EXPECT_NEAR(scene.patch(p).centroid.z, scene.patch(q).centroid.z, 1e-12);
    EXPECT_GT(glm::dot(scene.patch(p).normal, scene.patch(q).normal), 0.99);
  }
  // Back to back (a wall as two faces): not coincident one-sided, it is
  // two-sided (both faces then shoot and receive on both sides).
  SceneDescription back = d;
  test::addQuad(back, V(0, 0, 0), V(0, 0.5, 0), V(0.5, 0.5, 0), V(0.5, 0, 0), 1, V(0.5), V(1), 9);
  EXPECT_EQ(Scene(back).coincidentPatchCount(), 0u);
  SceneOptions two;
  two.twoSided = true;
  EXPECT_GT(Scene(back, two).coincidentPatchCount(), 0u);
  // A parallel copy lifted by 1e-3 of its size is a thin gap, not a copy.
  SceneDescription lifted = d;
  test::addQuad(lifted, V(0, 0, 1e-3), V(0.5, 0, 1e-3), V(0.5, 0.5, 1e-3), V(0, 0.5, 1e-3), 2,
                V(0.5), V(1), 9);
  EXPECT_EQ(Scene(lifted).coincidentPatchCount(), 0u);
}

// The ray tracer works in float; its triangle tests multiply three
// coordinates, so a scene of 1e-14 units (a part in metres, say) gave NaN and
// one of 1e15 lost its light. The Scene hands the tracer coordinates scaled
// by a power of two: a scene scaled by a power of two gives bitwise the same
// radiosity (W per unit^2, the same numbers) and view factors.
TEST(SceneGeometry, ResultsDoNotDependOnTheUnits) {
  const SceneDescription d = test::openBox();
  CriterionOptions co;
  co.maxLevel = 2;
  auto solveAt = [&](double s, Strategy strategy) {
    SceneDescription scaled = d;
    for (auto& p : scaled.points) p *= s;
    const Scene scene(scaled);
    auto sampler = makeSampler(strategy, co, HemisphereOptions{});
    SolverOptions o;
    o.rays = 20000;
    o.threads = 1;
    ViewFactorOptions v;
    v.raysPerPatch = 64;
    v.threads = 1;
    auto vfSampler = makeSampler(strategy, co, HemisphereOptions{});
    return std::make_pair(solve(scene, *sampler, o).radiosity,
                          computeViewFactors(scene, *vfSampler, v).factor);
  };
  for (const Strategy strategy : {Strategy::Uniform, Strategy::VisibleSurfaceNeighbours}) {
    const auto reference = solveAt(1.0, strategy);
    for (const int e : {-90, -45, 40, 90}) {
      const auto scaled = solveAt(std::ldexp(1.0, e), strategy);
      EXPECT_EQ(scaled.first, reference.first) << "radiosity, scale 2^" << e;
      EXPECT_EQ(scaled.second, reference.second) << "view factors, scale 2^" << e;
    }
  }
  // Beyond what doubles hold for areas and their variances: refused.
  for (const double s : {1e-32, 1e32}) {
    SceneDescription scaled = d;
    for (auto& p : scaled.points) p *= s;
    EXPECT_NE(errorOf(scaled).find("rescale the units"), std::string::npos) << errorOf(scaled);
  }
}
