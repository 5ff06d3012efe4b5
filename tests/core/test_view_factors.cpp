// View factors (issue 16): analytic factors within statistical bounds of
// the batches' standard errors, exact invariants (row sum + sky + back = 1
// for cosine sampling, reciprocity of the bidirectional combination to
// rounding, closure), determinism, and the refusals.
//
// The bounds: 32 batches give a Student t with 31 degrees of freedom, which
// passes 5 with probability 2e-5; a polygon's discretisation of a disc or a
// sphere adds the stated tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "hemirad/criteria.h"
#include "hemirad/hemisphere_sampler.h"
#include "hemirad/sampler.h"
#include "hemirad/strategy.h"
#include "hemirad/view_factors.h"
#include "scenes.h"

using namespace hemirad;
using namespace hemirad::test;

namespace {

std::unique_ptr<Sampler> sampler(Strategy s = Strategy::Uniform) {
  CriterionOptions co;
  co.maxLevel = 2;
  return makeSampler(s, co, HemisphereOptions{});
}

ViewFactorOptions options(uint64_t raysPerPatch, EstimatorKind estimator, uint64_t seed = 1) {
  ViewFactorOptions o;
  o.raysPerPatch = raysPerPatch;
  o.batches = 32;
  o.estimator = estimator;
  o.seed = seed;
  return o;
}

ViewFactorResult run(const SceneDescription& d, const ViewFactorOptions& o,
                     Strategy s = Strategy::Uniform) {
  const Scene scene(d);
  auto smp = sampler(s);
  return computeViewFactors(scene, *smp, o);
}

/// F_ij and its standard error (0, 0 when the pair has no entry).
std::pair<double, double> factor(const ViewFactorResult& r, uint32_t i, uint32_t j) {
  for (uint64_t e = r.rowOffsets[i]; e < r.rowOffsets[i + 1]; ++e)
    if (r.columns[e] == j) return {r.factor[e], r.stdError[e]};
  return {0.0, 0.0};
}

/// A disc of radius r at height z, one patch of `segments` triangles,
/// facing up or down.
void addDisc(SceneDescription& d, double r, double z, bool up, int segments) {
  const uint32_t patch = static_cast<uint32_t>(d.reflectance.size());
  const uint32_t centre = static_cast<uint32_t>(d.points.size());
  d.points.push_back({0.0, 0.0, z});
  for (int k = 0; k < segments; ++k) {
    const double a = 2.0 * kPi * k / segments;
    d.points.push_back({r * std::cos(a), r * std::sin(a), z});
  }
  for (int k = 0; k < segments; ++k) {
    uint32_t b = centre + 1 + k, c = centre + 1 + (k + 1) % segments;
    if (!up) std::swap(b, c);
    d.triangles.push_back({centre, b, c});
    d.trianglePatch.push_back(patch);
  }
  d.reflectance.push_back(glm::dvec3(0.5));
  d.emission.push_back(glm::dvec3(0.0));
  d.surfaceId.push_back(patch);
}

/// Coaxial discs of radii r1 (below) and r2 at distance h: F_12.
double coaxialDiscsF(double r1, double r2, double h) {
  const double R1 = r1 / h, R2 = r2 / h;
  const double X = 1.0 + (1.0 + R2 * R2) / (R1 * R1);
  return 0.5 * (X - std::sqrt(X * X - 4.0 * (R2 / R1) * (R2 / R1)));
}

void expectWithin(double value, double se, double exact, double tolerance, const char* what) {
  EXPECT_LE(std::abs(value - exact), 5.0 * se + tolerance)
      << what << ": " << value << " +- " << se << ", exact " << exact;
  EXPECT_GT(se, 0.0) << what;
}

}  // namespace

TEST(ViewFactors, ParallelSquaresMatchTheAnalyticFactor) {
  const double exact = parallelRectanglesF(1, 1, 1);  // 0.1998
  for (const auto est : {EstimatorKind::Shooting, EstimatorKind::Bidirectional})
    for (const auto pts : {PointSetKind::PseudoRandom, PointSetKind::Sobol}) {
      ViewFactorOptions o = options(1 << 14, est);
      o.points = pts;
      const ViewFactorResult r = run(parallelSquares(1.0), o);
      const auto [f, se] = factor(r, 0, 1);
      expectWithin(f, se, exact, 0.0, "F_12");
      EXPECT_LT(se, 0.005);
      EXPECT_NEAR(r.sky[0], 1.0 - f, 1e-12 + (est == EstimatorKind::Bidirectional ? 6 * se : 0));
      EXPECT_EQ(r.backFace[0], 0.0);
      EXPECT_EQ(r.reciprocal, est == EstimatorKind::Bidirectional);
    }
}

TEST(ViewFactors, PerpendicularSquaresAndCoaxialDiscs) {
  {
    const ViewFactorResult r =
        run(perpendicularSquares(), options(1 << 14, EstimatorKind::Bidirectional));
    const auto [f, se] = factor(r, 0, 1);
    expectWithin(f, se, 0.2000437, 0.0, "perpendicular F_12");
  }
  SceneDescription d;
  addDisc(d, 1.0, 0.0, true, 256);
  addDisc(d, 0.5, 1.0, false, 256);
  const ViewFactorResult r = run(d, options(1 << 14, EstimatorKind::Bidirectional));
  // The polygons' areas are 1e-4 below the discs': their factors within 1e-3.
  const auto [f12, se12] = factor(r, 0, 1);
  expectWithin(f12, se12, coaxialDiscsF(1.0, 0.5, 1.0), 1e-3, "discs F_12");
  const auto [f21, se21] = factor(r, 1, 0);
  expectWithin(f21, se21, 4.0 * coaxialDiscsF(1.0, 0.5, 1.0), 4e-3, "discs F_21");
}

// Inside a sphere F_ij = A_j / A. The mesh is a polyhedron, whose flat
// facets shift each pair's factor a little; over a cap of patches (here the
// upper half) they average out to within kFacets on this mesh (measured:
// the worst row 0.0041 from A_cap / A with 262144 rays a row, of which about
// 0.003 is the rays' noise). With
// pseudo-random cosine rays each ray of row i meets the cap or not, so the
// row's fraction to the cap has variance at most 1 / (4 N): the bound is 5
// of those standard deviations, plus kFacets.
TEST(ViewFactors, SphereInteriorSeesEachPatchByItsArea) {
  constexpr double kFacets = 0.005;
  constexpr uint64_t kRays = 16384;
  const SceneDescription d = sphereInterior(12, 24, 0.5, 2.0, 0.0);
  const Scene scene(d);
  auto smp = sampler();
  ViewFactorOptions o = options(kRays, EstimatorKind::Shooting);
  o.points = PointSetKind::PseudoRandom;
  const ViewFactorResult r = computeViewFactors(scene, *smp, o);
  double total = 0.0, upper = 0.0;
  for (const auto& p : scene.patches()) {
    total += p.area;
    if (p.centroid.z > 0.0) upper += p.area;
  }
  double worst = 0.0;
  for (uint32_t i = 0; i < scene.patchCount(); ++i) {
    double toUpper = 0.0;
    for (uint64_t e = r.rowOffsets[i]; e < r.rowOffsets[i + 1]; ++e)
      if (scene.patch(r.columns[e]).centroid.z > 0.0) toUpper += r.factor[e];
    worst = std::max(worst, std::abs(toUpper - upper / total));
    EXPECT_NEAR(r.rowSum[i], 1.0, 1e-12) << "row " << i;
    EXPECT_EQ(r.sky[i], 0.0);
  }
  std::printf("sphere: worst row %.5f from A_cap / A (bound %.5f)\n", worst,
              5.0 * 0.5 / std::sqrt(double(kRays)) + kFacets);
  EXPECT_LE(worst, 5.0 * 0.5 / std::sqrt(double(kRays)) + kFacets);
}

// Cosine sampling: a row's rays all land somewhere, so row sum + sky + back
// is 1 to rounding; the bidirectional combination is reciprocal to rounding.
TEST(ViewFactors, RowsAddUpAndTheCombinationIsReciprocal) {
  const SceneDescription box = openBox();
  const Scene scene(box);
  for (const auto est : {EstimatorKind::Shooting, EstimatorKind::Bidirectional}) {
    auto smp = sampler();
    const ViewFactorResult r = computeViewFactors(scene, *smp, options(2048, est));
    double worst = 0.0, worstSum = 0.0;
    for (uint32_t i = 0; i < scene.patchCount(); ++i) {
      if (est == EstimatorKind::Shooting)
        worstSum = std::max(worstSum, std::abs(r.rowSum[i] + r.sky[i] + r.backFace[i] - 1.0));
      for (uint64_t e = r.rowOffsets[i]; e < r.rowOffsets[i + 1]; ++e) {
        const uint32_t j = r.columns[e];
        const double gij = scene.patch(i).area * r.factor[e];
        const double gji = scene.patch(j).area * factor(r, j, i).first;
        worst = std::max(worst, std::abs(gij - gji) / gij);
      }
    }
    if (est == EstimatorKind::Shooting) {
      EXPECT_LT(worstSum, 1e-12);
      EXPECT_GT(worst, 1e-3);  // one-sided rows are not reciprocal
    } else {
      EXPECT_LT(worst, 1e-14);
    }
  }
}

// Closure in a closed enclosure: every row sums to 1, reciprocity is kept,
// and the correction reported is the largest applied (small: the estimate
// was unbiased).
TEST(ViewFactors, ClosureMakesRowsSumToOneAndKeepsReciprocity) {
  const Scene scene(furnace(3, 0.5, 1.0));
  auto smp = sampler();
  ViewFactorOptions o = options(2048, EstimatorKind::Bidirectional);
  const ViewFactorResult open = computeViewFactors(scene, *smp, o);
  o.closure = true;
  auto smp2 = sampler();
  const ViewFactorResult r = computeViewFactors(scene, *smp2, o);
  ASSERT_TRUE(r.closed);
  double worstSum = 0.0, worstRecip = 0.0, applied = 0.0, openSum = 0.0;
  for (uint32_t i = 0; i < scene.patchCount(); ++i) {
    EXPECT_EQ(r.sky[i], 0.0);
    worstSum = std::max(worstSum, std::abs(r.rowSum[i] - 1.0));
    openSum = std::max(openSum, std::abs(open.rowSum[i] - 1.0));
    for (uint64_t e = r.rowOffsets[i]; e < r.rowOffsets[i + 1]; ++e) {
      const uint32_t j = r.columns[e];
      const double gij = scene.patch(i).area * r.factor[e];
      worstRecip =
          std::max(worstRecip, std::abs(gij - scene.patch(j).area * factor(r, j, i).first) / gij);
      applied = std::max(applied, std::abs(r.factor[e] / open.factor[e] - 1.0));
    }
  }
  EXPECT_LT(worstSum, 1e-10);
  EXPECT_GT(openSum, 1e-4);  // there was something to correct
  EXPECT_LT(worstRecip, 1e-12);
  EXPECT_NEAR(r.largestCorrection, applied, 1e-12);
  EXPECT_LT(r.largestCorrection, 0.1);
  EXPECT_TRUE(r.warnings.empty());
}

// Subdivided hemispheres (static and dynamic) keep the factors unbiased.
TEST(ViewFactors, SubdividedHemispheresStayUnbiased) {
  const double exact = parallelRectanglesF(1, 1, 0.5);
  for (const Strategy s :
       {Strategy::LocalDensity, Strategy::VisibleSurface, Strategy::VisibleSurfaceDynamic}) {
    const ViewFactorResult r =
        run(parallelSquares(0.5), options(1 << 13, EstimatorKind::Bidirectional), s);
    const auto [f, se] = factor(r, 0, 1);
    expectWithin(f, se, exact, 0.0, strategySpec(s).name);
  }
}

// A small patch far from a large one: its factor from the large patch is
// estimated from its own rays too (reciprocity), much more precisely than
// from the few lines the large patch sends it.
TEST(ViewFactors, TheCombinationHelpsSmallPatches) {
  SceneDescription d;
  using V = glm::dvec3;
  addQuad(d, V(0, 0, 0), V(4, 0, 0), V(4, 4, 0), V(0, 4, 0), 1, V(0.5), V(0), 0);
  addQuad(d, V(1.9, 1.9, 3), V(1.9, 2.1, 3), V(2.1, 2.1, 3), V(2.1, 1.9, 3), 1, V(0.5), V(0), 1);
  const double se1 = factor(run(d, options(4096, EstimatorKind::Shooting)), 0, 1).second;
  const ViewFactorResult r = run(d, options(4096, EstimatorKind::Bidirectional));
  const auto [f, se2] = factor(r, 0, 1);
  EXPECT_LT(se2, 0.1 * se1);
  // F_big,small = (a_small / a_big) F_small,big; F_small,big is nearly that
  // of a point 3 above the centre of the 4 x 4 square (four 2 x 2 corner
  // rectangles), within 2% for a patch of 0.2 x 0.2.
  const double A = 2.0 / 3.0, s = std::sqrt(1.0 + A * A);
  const double point = 4.0 * (2.0 * A / s * std::atan(A / s)) / (2.0 * kPi);
  expectWithin(f, se2, 0.04 / 16.0 * point, 0.02 * 0.04 / 16.0 * point, "F_big,small");
}

TEST(ViewFactors, BitwiseTheSameOnAnyNumberOfThreads) {
  const SceneDescription box = openBox();
  ViewFactorOptions o = options(1024, EstimatorKind::Bidirectional);
  o.threads = 1;
  const ViewFactorResult a = run(box, o, Strategy::VisibleSurface);
  o.threads = 2;
  const ViewFactorResult b = run(box, o, Strategy::VisibleSurface);
  EXPECT_EQ(a.columns, b.columns);
  EXPECT_EQ(a.factor, b.factor);
  EXPECT_EQ(a.stdError, b.stdError);
  EXPECT_EQ(a.sky, b.sky);
}

TEST(ViewFactors, ARowSelectionComputesOnlyThoseRows) {
  const SceneDescription box = openBox();
  ViewFactorOptions o = options(1024, EstimatorKind::Bidirectional);
  o.rows = {4, 9};
  const ViewFactorResult r = run(box, o);
  EXPECT_FALSE(r.reciprocal);
  for (uint32_t i = 0; i + 1 < r.rowOffsets.size(); ++i) {
    const bool wanted = i == 4 || i == 9;
    EXPECT_EQ(r.computed[i], wanted ? 1 : 0);
    EXPECT_EQ(r.rowOffsets[i + 1] > r.rowOffsets[i], wanted) << i;
  }
  // The same rows as the whole one-sided computation.
  o.rows.clear();
  o.estimator = EstimatorKind::Shooting;
  const ViewFactorResult all = run(box, o);
  EXPECT_EQ(factor(r, 4, 0), factor(all, 4, 0));
  EXPECT_EQ(r.sky[9], all.sky[9]);
}

TEST(ViewFactors, RefusalsNameTheProblem) {
  const SceneDescription box = openBox();
  ViewFactorOptions o = options(1024, EstimatorKind::Bidirectional);
  o.rows = {100000};
  try {
    run(box, o);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("patch 100000"), std::string::npos) << e.what();
  }
  o.rows.clear();
  o.memoryLimitMiB = 0.001;
  try {
    run(box, o);
    FAIL() << "no error";
  } catch (const std::length_error& e) {
    EXPECT_NE(std::string(e.what()).find("MemoryLimit"), std::string::npos) << e.what();
  }
}

// Two patches that see only each other: a symmetric scaling meets both row
// targets only if t_1 a_1 = t_2 a_2, which noise breaks. The scales then
// drift apart (their product, the factor, settles), and with few rays the
// drift overflowed to inf * 0 = NaN (a fuzzer's finding). The closure must
// stop with finite factors and say that it could not meet the targets.
TEST(ViewFactors, ClosureWithoutASymmetricScalingStaysFinite) {
  const Scene scene(parallelSquares(1.0));
  int inconsistent = 0;
  for (uint64_t seed = 1; seed <= 64; ++seed) {
    ViewFactorOptions o = options(4, EstimatorKind::Bidirectional, seed);
    o.batches = 2;
    auto s1 = sampler();
    const ViewFactorResult open = computeViewFactors(scene, *s1, o);
    const double t0 = 1.0 - open.sky[0] - open.backFace[0];
    const double t1 = 1.0 - open.sky[1] - open.backFace[1];
    o.closure = true;
    auto s2 = sampler();
    const ViewFactorResult r = computeViewFactors(scene, *s2, o);
    for (size_t e = 0; e < r.entries(); ++e)
      ASSERT_TRUE(std::isfinite(r.factor[e]) && std::isfinite(r.stdError[e])) << "seed " << seed;
    ASSERT_TRUE(std::isfinite(r.largestCorrection)) << "seed " << seed;
    if (r.entries() == 2 && t0 > 0.0 && t1 > 0.0 && std::abs(std::log(t0 / t1)) > std::log(1.5)) {
      ++inconsistent;
      // The factor settles at the geometric mean of what the two rows ask.
      EXPECT_NEAR(factor(r, 0, 1).first, std::sqrt(t0 * t1), 1e-9) << "seed " << seed;
      ASSERT_FALSE(r.warnings.empty()) << "seed " << seed;
      EXPECT_NE(r.warnings[0].find("closure"), std::string::npos) << r.warnings[0];
    }
  }
  EXPECT_GE(inconsistent, 3);  // the case was met
}

// Fewer rays a row than Batches (the table allows 2): as many batches as
// rays, as the solve does, not an error.
TEST(ViewFactors, FewerRaysThanBatchesRunFewerBatches) {
  ViewFactorOptions o = options(3, EstimatorKind::Bidirectional);  // Batches 32
  const ViewFactorResult r = run(test::parallelSquares(1.0), o);
  EXPECT_EQ(r.batches, 3u);
  EXPECT_EQ(r.transportRays, 6u);  // 3 a row, 2 rows
  for (size_t e = 0; e < r.entries(); ++e) EXPECT_TRUE(std::isfinite(r.factor[e]));
}
