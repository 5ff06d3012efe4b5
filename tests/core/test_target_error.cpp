// TargetError (issue 17): the solve adds batches until the estimated error
// (EstimatedError) reaches the target or Rays is spent; RadiosityError95 is
// a 95% interval. Checked on the furnace, whose answer is exact (B = 2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "hemirad/sampler.h"
#include "hemirad/solver.h"
#include "scenes.h"

using namespace hemirad;

namespace {

// The furnace without the control variate (which makes it exact at once).
SolverOptions options(double target, uint64_t rays, uint64_t seed) {
  SolverOptions o;
  o.controlVariate = false;
  o.targetError = target;
  o.rays = rays;
  o.seed = seed;
  o.convergenceThreshold = 1e-4;
  return o;
}

// Area-weighted relative RMS error against B = 2 (all patches alike).
double trueError(const SolverResult& r) {
  double e2 = 0.0;
  for (const auto& b : r.radiosity)
    for (int c = 0; c < 3; ++c) e2 += (b[c] - 2.0) * (b[c] - 2.0);
  return std::sqrt(e2 / (3.0 * r.radiosity.size())) / 2.0;
}

}  // namespace

TEST(TargetError, StudentQuantiles) {
  EXPECT_NEAR(studentT975(1), 12.7062047, 1e-6);
  EXPECT_NEAR(studentT975(7), 2.36462425, 1e-7);
  EXPECT_NEAR(studentT975(30), 2.04227246, 1e-7);
  EXPECT_NEAR(studentT975(31), 2.03951345, 1e-6);  // the expansion from here on
  EXPECT_NEAR(studentT975(60), 2.00029782, 1e-6);
  EXPECT_NEAR(studentT975(1000), 1.96233908, 1e-6);
  EXPECT_THROW(studentT975(0), std::invalid_argument);
}

TEST(TargetError, FurnaceReachesItsTarget) {
  // The true error within 1.25x the target (fixed seeds), the estimate at
  // most the target, the cap respected, for the baseline and the defaults;
  // targets below what the pilot batches reach, so that batches are added
  // (and, for the smallest, a series of larger batches replaces the pilot).
  const SceneDescription d = test::furnace(4, 0.5, 1.0);
  const Scene scene(d);
  for (const bool baseline : {true, false})
    for (const double target :
         baseline ? std::vector<double>{0.01, 0.005} : std::vector<double>{0.005, 0.0025}) {
      SCOPED_TRACE(std::string(baseline ? "baseline " : "defaults ") + std::to_string(target));
      UniformSampler sampler;
      SolverOptions o = options(target, 50000000, 7);
      if (baseline) {
        o.points = PointSetKind::PseudoRandom;
        o.estimator = EstimatorKind::Shooting;
        o.directLight = false;
      }
      const SolverResult r = solve(scene, sampler, o);
      EXPECT_TRUE(r.targetReached);
      EXPECT_LE(r.estimatedError, target);
      EXPECT_GT(r.estimatedError, 0.0);
      EXPECT_LT(trueError(r), 1.25 * target);
      EXPECT_LE(r.tracedRayCount, o.rays);
      EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
      ASSERT_FALSE(r.batchHistory.empty());
      EXPECT_EQ(r.batchHistory.back().relativeError, r.estimatedError);
      // More batches than the pilot's 8, and far fewer rays than the cap.
      EXPECT_GT(r.batchHistory.size(), 8u);
      EXPECT_LT(r.tracedRayCount, o.rays / 10);
    }
}

TEST(TargetError, TheCapStopsItWithAWarning) {
  const Scene scene(test::furnace(4, 0.5, 1.0));
  UniformSampler sampler;
  const SolverOptions o = options(0.001, 200000, 3);
  const SolverResult r = solve(scene, sampler, o);
  EXPECT_FALSE(r.targetReached);
  EXPECT_GT(r.estimatedError, 0.001);
  EXPECT_LE(r.tracedRayCount, o.rays);
  EXPECT_GT(r.tracedRayCount, o.rays * 9 / 10);  // the cap is used, not left over
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("TargetError 0.001 not reached"), std::string::npos)
      << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("raise Rays"), std::string::npos) << r.warnings[0];
}

TEST(TargetError, DeterministicForASeedOnAnyNumberOfThreads) {
  const Scene scene(test::openBox());
  UniformSampler sampler;
  SolverOptions o = options(0.004, 20000000, 5);
  o.controlVariate = true;
  o.threads = 1;
  const SolverResult one = solve(scene, sampler, o);
  o.threads = 2;
  const SolverResult two = solve(scene, sampler, o);
  EXPECT_TRUE(one.targetReached);
  EXPECT_GT(one.batchHistory.size(), 8u);  // batches were added
  EXPECT_EQ(one.tracedRayCount, two.tracedRayCount);
  EXPECT_EQ(one.estimatedError, two.estimatedError);
  EXPECT_EQ(0, std::memcmp(one.radiosity.data(), two.radiosity.data(),
                           one.radiosity.size() * sizeof(glm::dvec3)));
}

TEST(TargetError, Error95CoversTheAnswerNineteenTimesInTwenty) {
  // Over 40 seeds x 96 patches x 3 channels the half-width RadiosityError95
  // covers B = 2 for 93-97% of the values (their count's binomial sd is
  // 0.2% if independent; patches of one run are correlated, so allow the
  // issue's 2% either side), with the fixed 8 batches and with TargetError.
  const Scene scene(test::furnace(4, 0.5, 1.0));
  for (const double target : {0.0, 0.02}) {
    SCOPED_TRACE(target);
    double covered = 0.0, total = 0.0;
    for (uint64_t seed = 0; seed < 40; ++seed) {
      UniformSampler sampler;
      const SolverResult r = solve(scene, sampler, options(target, 200000, 100 + seed));
      for (size_t i = 0; i < r.radiosity.size(); ++i)
        for (int c = 0; c < 3; ++c) {
          covered += std::abs(r.radiosity[i][c] - 2.0) <= r.radiosityError95[i][c];
          total += 1.0;
        }
    }
    EXPECT_GT(covered / total, 0.93);
    EXPECT_LT(covered / total, 0.97);
  }
}

TEST(TargetError, BatchesTooSmallToConvergeAreSetAside) {
  // Reflectance 0.95 (B = 20): the pilot's batches spend their rays long
  // before the unshot power falls to 1e-4 of the emitted, so each misses the
  // same light, a bias their spread cannot show. The solve must grow them
  // until what they leave unshot is small against the target, then reach
  // the target on the true answer.
  const Scene scene(test::furnace(4, 0.95, 1.0));
  UniformSampler sampler;
  SolverOptions o = options(0.05, 50000000, 11);
  o.points = PointSetKind::PseudoRandom;
  o.estimator = EstimatorKind::Shooting;
  o.directLight = false;
  const SolverResult r = solve(scene, sampler, o);
  ASSERT_TRUE(r.targetReached);
  // Each batch left at most a tenth of the target unshot.
  EXPECT_LE(r.worstUnshotFraction, 0.1 * 0.05);
  EXPECT_GT(r.tracedRayCount, r.transportRayCount);  // batches were set aside
  double e2 = 0.0;
  for (const auto& b : r.radiosity)
    for (int c = 0; c < 3; ++c) e2 += (b[c] - 20.0) * (b[c] - 20.0);
  // Without the growth the pilot stops at an estimated 3.3% with a true
  // error of 7% (measured).
  EXPECT_LT(std::sqrt(e2 / (3.0 * r.radiosity.size())) / 20.0, 1.25 * 0.05);
}

TEST(TargetError, TwoFacingSquaresReachTheirAnalyticRadiosity) {
  // Two parallel unit squares a unit apart, each emitting 1 with
  // reflectance 0.5: B = 1 + 0.5 F B on both, B = 1 / (1 - 0.5 F). An
  // open scene (most light escapes) with every default option on.
  SceneDescription d = test::parallelSquares(1.0);
  d.emission[1] = glm::dvec3(1.0);
  for (auto& r : d.reflectance) r = glm::dvec3(0.5);
  const Scene scene(d);
  const double F = test::parallelRectanglesF(1, 1, 1), B = 1.0 / (1.0 - 0.5 * F);
  for (const double target : {0.0004, 0.0002}) {
    SCOPED_TRACE(target);
    UniformSampler sampler;
    SolverOptions o = options(target, 50000000, 21);
    o.convergenceThreshold = 1e-6;
    o.controlVariate = true;
    const SolverResult r = solve(scene, sampler, o);
    ASSERT_TRUE(r.targetReached);
    EXPECT_GT(r.batchHistory.size(), 8u);  // the pilot alone is not enough
    EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
    double e2 = 0.0;
    for (const auto& b : r.radiosity)
      for (int c = 0; c < 3; ++c) e2 += (b[c] - B) * (b[c] - B);
    EXPECT_LT(std::sqrt(e2 / (3.0 * r.radiosity.size())) / B, 1.25 * target);
  }
}

// Too few rays for the patches: every batch stops with most of the light
// unshot, and the spread of such batches is small. That was reported as
// "target reached" with the radiosity an eighth of the true one.
TEST(TargetError, UnshotLightIsNotAReachedTarget) {
  // Two facing unit squares of 100 x 100 patches, one emitting: the
  // emitters' radiosity is nearly exact, which keeps the estimate low.
  using V = glm::dvec3;
  SceneDescription d;
  test::addQuad(d, V(0, 0, 0), V(1, 0, 0), V(1, 1, 0), V(0, 1, 0), 100, V(0.5), V(1), 0);
  test::addQuad(d, V(0, 0, 1), V(0, 1, 1), V(1, 1, 1), V(1, 0, 1), 100, V(0.5), V(0), 1);
  const Scene scene(d);
  UniformSampler sampler;
  SolverOptions o = options(0.05, 20000, 1);
  const SolverResult r = solve(scene, sampler, o);
  ASSERT_GT(r.worstUnshotFraction, 0.5);  // the case: most light unshot
  EXPECT_FALSE(r.targetReached);
  bool said = false;
  for (const auto& w : r.warnings)
    said = said || (w.find("TargetError 0.05 not reached") != std::string::npos &&
                    w.find("unshot") != std::string::npos);
  EXPECT_TRUE(said) << (r.warnings.empty() ? "" : r.warnings.front());
  // One ray: one batch, no spread, no estimate: not reached either.
  o.rays = 1;
  const SolverResult one = solve(scene, sampler, o);
  EXPECT_FALSE(one.targetReached);
}
