// The variance-reduction options (issue 13) on the analytic cases: every
// point set and estimator, alone and combined, must stay unbiased (furnace,
// form factors between two shooting patches, sphere interior), keep the
// energy balance to rounding, and report a calibrated standard error.
// PseudoRandom/Shooting, the baseline, is covered by test_solver.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hemirad/sampler.h"
#include "hemirad/solver.h"
#include "scenes.h"

using namespace hemirad;

namespace {

struct Variant {
  PointSetKind points;
  EstimatorKind estimator;
  bool direct = false;
  bool control = false;
  std::string name() const {
    return std::string(kPointSetNames[static_cast<size_t>(points)]) + "/" +
           kEstimatorNames[static_cast<size_t>(estimator)] + (direct ? "/DirectLight" : "") +
           (control ? "/ControlVariate" : "");
  }
};

const Variant kVariants[] = {
    {PointSetKind::Sobol, EstimatorKind::Shooting},
    {PointSetKind::PseudoRandom, EstimatorKind::Bidirectional},
    {PointSetKind::Sobol, EstimatorKind::Bidirectional},
    {PointSetKind::PseudoRandom, EstimatorKind::Shooting, true},
    {PointSetKind::Sobol, EstimatorKind::Bidirectional, true},
    {PointSetKind::PseudoRandom, EstimatorKind::Shooting, false, true},
    {PointSetKind::Sobol, EstimatorKind::Bidirectional, true, true},
};

SolverResult run(const Variant& v, const SceneDescription& d, uint64_t rays, uint64_t seed,
                 double threshold = 1e-6) {
  Scene scene(d);
  UniformSampler sampler;
  SolverOptions o;
  o.rays = rays;
  o.seed = seed;
  o.convergenceThreshold = threshold;
  o.points = v.points;
  o.estimator = v.estimator;
  o.directLight = v.direct;
  o.controlVariate = v.control;
  return solve(scene, sampler, o);
}

// Mean and standard error of the mean of a sample.
struct Sample {
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  void add(double x) {
    sum += x;
    sum2 += x * x;
    ++n;
  }
  double mean() const { return sum / n; }
  double sd() const { return std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1))); }
  double se() const { return sd() / std::sqrt(n); }
};

}  // namespace

TEST(VarianceReduction, FurnaceIsUnbiasedAndItsErrorBarCalibrated) {
  // B = 2 everywhere. Over 24 seeds: the mean (over patches) of B is within
  // 5 standard errors of 2 (P < 1e-6 to fail if unbiased); the error is at
  // most the baseline's prediction rho sqrt(P / N) (verification.md, with
  // 20% for the accuracy of the measured RMS), and
  // the reported standard error matches the actual error within 20% (the
  // ratio of two RMS over 24 x 96 patch values: accurate to about 3%).
  const SceneDescription d = test::furnace(4, 0.5, 1.0);
  const Scene scene(d);
  const uint64_t rays = 60000;
  for (const Variant& v : kVariants) {
    SCOPED_TRACE(v.name());
    Sample mean;
    double err2 = 0.0, se2 = 0.0;
    for (uint64_t seed = 0; seed < 24; ++seed) {
      const SolverResult r = run(v, d, rays, 1000 + seed);
      EXPECT_LT(r.energy.balanceError(), 1e-9);
      double m = 0.0;
      for (uint32_t i = 0; i < scene.patchCount(); ++i) {
        m += r.radiosity[i].y / scene.patchCount();
        err2 += std::pow(r.radiosity[i].y - 2.0, 2);
        se2 += std::pow(r.radiosityStdError[i].y, 2);
      }
      mean.add(m);
    }
    const double rmse = std::sqrt(err2 / (24.0 * scene.patchCount())) / 2.0;
    if (v.control) {
      // Every patch's unshot radiosity is the same in every iteration, so the
      // control variate's field is all of it, and a closed enclosure gathers
      // a uniform field exactly: no noise, only the truncation at the
      // threshold (1e-6 of the power).
      EXPECT_LT(rmse, 1e-5);
      continue;
    }
    EXPECT_NEAR(mean.mean(), 2.0, 5.0 * mean.se() + 1e-5);
    // The baseline's own error is the prediction (test_solver: within 1.5x);
    // no variant may be noisier than that by more than the RMS's accuracy.
    EXPECT_LT(rmse, 1.2 * 0.5 * std::sqrt(96.0 / rays));
    EXPECT_GT(std::sqrt(err2 / se2), 0.8);
    EXPECT_LT(std::sqrt(err2 / se2), 1.2);
  }
}

TEST(VarianceReduction, FormFactorBetweenTwoShootingPatchesIsUnbiased) {
  // Both unit squares emit 1 and are black: each one's irradiance is F, and
  // bidirectional transfers mix both ends of every line between them.
  for (const bool perpendicular : {false, true}) {
    SceneDescription d = perpendicular ? test::perpendicularSquares() : test::parallelSquares(1.0);
    d.emission[1] = glm::dvec3(1.0);
    const double F = perpendicular ? 0.200044 : test::parallelRectanglesF(1, 1, 1);
    for (const Variant& v : kVariants) {
      SCOPED_TRACE(v.name() + (perpendicular ? " perpendicular" : " parallel"));
      for (const uint64_t rays : {2000ull, 50000ull}) {
        // Shooting alone: a binomial proportion, variance F (1 - F) / (rays / 2).
        const double binomial = std::sqrt(F * (1 - F) / (rays / 2.0));
        Sample s0, s1;
        for (int seed = 0; seed < 100; ++seed) {
          const SolverResult r = run(v, d, rays, 300 + seed);
          ASSERT_LT(r.energy.balanceError(), 1e-9);
          s0.add(r.irradiance[0].x - F);
          s1.add(r.irradiance[1].x - F);
        }
        // Unbiased within 5 standard errors; never noisier than shooting
        // alone (the sample sd of 100 values is accurate to 7%).
        for (const Sample* s : {&s0, &s1}) {
          EXPECT_LT(std::abs(s->mean()), 5.0 * s->se() + 1e-12) << rays;
          EXPECT_LT(s->sd(), 1.25 * binomial) << rays;
        }
      }
    }
  }
}

TEST(VarianceReduction, SphereInteriorMatchesAnalytic) {
  // As SphereInterior.MatchesAnalyticUpToFacets: noise (the reported
  // standard error) plus at most 0.005 of facet error; the mean, exact for
  // shooting in a closed enclosure, is within the noise of the total for
  // bidirectional transfers (energy conserved in expectation).
  const double rho = 0.6, E = 5.0;
  const SceneDescription d = test::sphereInterior(24, 48, rho, 0.7, E);
  const Scene scene(d);
  for (const Variant& v : kVariants) {
    SCOPED_TRACE(v.name());
    const SolverResult r = run(v, d, 2000000, 5);
    const auto cmp = test::compareWithSphere(scene, r, rho);
    EXPECT_LT(cmp.se, 0.03);
    EXPECT_LT(cmp.rmse, 1.5 * cmp.se + 0.005);
    EXPECT_NEAR(cmp.meanB, cmp.exactMean,
                3.0 * cmp.se * cmp.exactMean / std::sqrt(1152.0) + 1e-5 * cmp.exactMean);
    EXPECT_LT(r.energy.balanceError(), 1e-9);
    if (v.estimator == EstimatorKind::Shooting && !v.direct && !v.control)
      EXPECT_EQ(r.energy.gatheringSurplus, glm::dvec3(0.0));
    else
      EXPECT_NE(r.energy.gatheringSurplus.x, 0.0);
  }
}

TEST(VarianceReduction, DirectLightIsUnbiasedAndHelpsASmallEmitter) {
  // Emitter (E = 1) and black receiver: the receiver's irradiance is F.
  // Direct light spends half the rays on next-event rays from the receiver;
  // combined with the emitter's rays it must stay unbiased, and for an
  // unoccluded pair it is far less noisy than shooting alone.
  for (const double gap : {1.0, 4.0}) {
    const SceneDescription d = test::parallelSquares(gap);
    const double F = test::parallelRectanglesF(1, 1, gap);
    for (const PointSetKind points : {PointSetKind::PseudoRandom, PointSetKind::Sobol}) {
      SCOPED_TRACE(std::string(kPointSetNames[static_cast<size_t>(points)]) + " gap " +
                   std::to_string(gap));
      const uint64_t rays = 4000;
      Sample with, without;
      for (int seed = 0; seed < 200; ++seed) {
        for (const bool direct : {true, false}) {
          Scene scene(d);
          UniformSampler sampler;
          SolverOptions o = test::baselineOptions();
          o.rays = rays;
          o.seed = 500 + seed;
          o.points = points;
          o.directLight = direct;
          const SolverResult r = solve(scene, sampler, o);
          ASSERT_LT(r.energy.balanceError(), 1e-9);
          (direct ? with : without).add(r.irradiance[1].x - F);
        }
      }
      EXPECT_LT(std::abs(with.mean()), 5.0 * with.se()) << with.mean() << " sd " << with.sd();
      EXPECT_LT(with.sd(), 0.5 * without.sd()) << with.sd() << " vs " << without.sd();
    }
  }
}

TEST(VarianceReduction, ControlVariateIsUnbiasedWhereTheSceneIsOpen) {
  // Two squares that see each other and the sky, emitting 1 and 3, rho 0.5:
  // B1 = E1 + rho F B2 and B2 = E2 + rho F B1. The first iteration's cap is
  // 3 (the 75th percentile), so both squares gather all of it; later ones
  // mix shooting and gathering. Most of what either square sees is sky,
  // where nothing is closed. Unbiased within 5 standard errors over 200
  // seeds, the energy balance exact, never below 0, the error bar
  // calibrated, and hardly noisier than without the control variate (the
  // sample sd of 200 values is accurate to 5%).
  const double rho = 0.5, E1 = 1.0, E2 = 3.0;
  for (const bool perpendicular : {false, true}) {
    SceneDescription d = perpendicular ? test::perpendicularSquares() : test::parallelSquares(1.0);
    d.emission = {glm::dvec3(E1), glm::dvec3(E2)};
    d.reflectance.assign(2, glm::dvec3(rho));
    const double F = perpendicular ? 0.200044 : test::parallelRectanglesF(1, 1, 1);
    const double k = 1.0 / (1.0 - rho * rho * F * F);
    const double exact[2] = {(E1 + rho * F * E2) * k, (E2 + rho * F * E1) * k};
    for (const bool baseline : {true, false}) {
      SCOPED_TRACE(std::string(baseline ? "baseline" : "defaults") +
                   (perpendicular ? " perpendicular" : " parallel"));
      Sample with[2], without[2];
      double se2[2] = {0.0, 0.0};  // reported standard errors squared, summed
      for (int seed = 0; seed < 200; ++seed)
        for (const bool control : {true, false}) {
          const Variant v =
              baseline
                  ? Variant{PointSetKind::PseudoRandom, EstimatorKind::Shooting, false, control}
                  : Variant{PointSetKind::Sobol, EstimatorKind::Bidirectional, true, control};
          const SolverResult r = run(v, d, 4000, 700 + seed, 1e-9);
          ASSERT_LT(r.energy.balanceError(), 1e-9);
          for (int i = 0; i < 2; ++i) {
            ASSERT_GE(r.radiosity[i].x, 0.0);
            (control ? with : without)[i].add(r.radiosity[i].x - exact[i]);
            if (control) se2[i] += r.radiosityStdError[i].x * r.radiosityStdError[i].x;
          }
        }
      // Between two patches under the sky the control variate has nothing to
      // win: gathering (a Bernoulli trial of F = 0.2 per ray) is as noisy as
      // shooting, and bidirectional transfers estimate the pair's exchange
      // from the lines of both ends where the field's gathering uses the
      // receiver's alone (sqrt 2 for this symmetric pair). Measured: up to
      // 1.21x the sd of shooting, 1.35x that of bidirectional transfers.
      // Beyond that it must not lose (a patch whose gathering starved of
      // rays had 2-4x the noise).
      for (int i = 0; i < 2; ++i) {
        EXPECT_LT(std::abs(with[i].mean()), 5.0 * with[i].se()) << "patch " << i;
        EXPECT_LT(with[i].sd(), 1.5 * without[i].sd()) << "patch " << i;
        // The error bar is calibrated: its RMS over the seeds matches the
        // spread of the estimates within 20% (each accurate to about 5%).
        EXPECT_NEAR(std::sqrt(se2[i] / 200.0) / with[i].sd(), 1.0, 0.2) << "patch " << i;
      }
    }
  }
}

// A closed box (every wall rho = 0.5) lit by an emitter 1e-6 wide: the walls
// receive Phi / (1 - rho) in all. The next-event rays asked to meet the
// emitter's triangle, which float directions aimed near its edges missed:
// 38% of the direct light was lost, with a tiny error bar and no warning.
TEST(VarianceReduction, DirectLightReachesATinyEmitter) {
  using V = glm::dvec3;
  const double rho = 0.5, side = 1e-6, power = 1.0;
  SceneDescription d = test::furnace(2, rho, 0.0);
  const V c(0.5, 0.5, 0.999);
  test::addQuad(d, c + V(-side / 2, -side / 2, 0), c + V(-side / 2, side / 2, 0),
                c + V(side / 2, side / 2, 0), c + V(side / 2, -side / 2, 0), 1, V(rho),
                V(power / (side * side)), 6);  // faces -z, into the box
  Scene scene(d);
  for (const bool direct : {true, false}) {
    UniformSampler sampler;
    SolverOptions o;
    o.rays = 200000;
    o.directLight = direct;
    const SolverResult r = solve(scene, sampler, o);
    double received = 0.0, bound = 0.0;  // sum of A H and of A SE(H)
    for (uint32_t i = 0; i < scene.patchCount(); ++i) {
      received += scene.patch(i).area * r.irradiance[i].x;
      bound += scene.patch(i).area * r.radiosityStdError[i].x / rho;
    }
    EXPECT_NEAR(received, power / (1.0 - rho), 5.0 * bound) << "direct light " << direct;
    EXPECT_LT(bound, 0.02);  // the test can tell 38% of the direct light
  }
}
