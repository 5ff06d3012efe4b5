// Analytic cases of shared/docs/verification.md through the whole engine.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "hemirad/sampler.h"
#include "hemirad/solver.h"
#include "scenes.h"

using namespace hemirad;
using hemirad::test::furnace;

namespace {

SolverResult run(const SceneDescription& d, uint64_t rays, uint64_t seed, double threshold = 1e-6,
                 int threads = 0, SceneOptions so = {}) {
  Scene scene(d, so);
  UniformSampler sampler;
  SolverOptions o = test::baselineOptions();
  o.rays = rays;
  o.seed = seed;
  o.convergenceThreshold = threshold;
  o.threads = threads;
  return solve(scene, sampler, o);
}

// Area-weighted relative RMSE of the luminance-like mean of channels.
double relativeRmse(const Scene& s, const SolverResult& r, double exact) {
  double e2 = 0.0, a = 0.0;
  for (uint32_t i = 0; i < s.patchCount(); ++i) {
    const double b = (r.radiosity[i].x + r.radiosity[i].y + r.radiosity[i].z) / 3.0;
    e2 += s.patch(i).area * (b - exact) * (b - exact);
    a += s.patch(i).area;
  }
  return std::sqrt(e2 / a) / exact;
}

}  // namespace

TEST(Furnace, RadiosityIsEOverOneMinusRho) {
  // B = E / (1 - rho) = 2 everywhere. verification.md: RMSE ~ rho sqrt(P/N);
  // with P = 384 patches the measured RMSE is itself accurate to ~4%, so 1.5x
  // the prediction fails with negligible probability for a correct solver.
  const SceneDescription d = furnace(8, 0.5, 1.0);
  Scene scene(d);
  const uint64_t rays = 400000;
  const SolverResult r = run(d, rays, 1);
  const double predicted = 0.5 * std::sqrt(384.0 / rays);
  const double rmse = relativeRmse(scene, r, 2.0);
  EXPECT_LT(rmse, 1.5 * predicted);
  EXPECT_GT(rmse, 0.5 * predicted);  // far less noise than theory would mean a broken test
  // Mean bias: in a closed furnace nothing escapes, so the area-weighted mean
  // is fixed by energy conservation up to the unshot power (threshold 1e-6).
  double mean = 0.0;
  for (uint32_t i = 0; i < scene.patchCount(); ++i) mean += r.radiosity[i].x / scene.patchCount();
  EXPECT_NEAR(mean, 2.0, 2.0 * 1e-5);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.energy.balanceError(), 1e-9);
  EXPECT_EQ(r.energy.escaped.x, 0.0);
}

TEST(Furnace, ErrorShrinksLikeOneOverSqrtRays) {
  const SceneDescription d = furnace(4, 0.5, 1.0);
  Scene scene(d);
  // Threshold 1e-3: the truncation (1e-3 relative) stays far below both errors.
  const double small = relativeRmse(scene, run(d, 40000, 2, 1e-3), 2.0);
  const double large = relativeRmse(scene, run(d, 640000, 3, 1e-3), 2.0);
  // 16x the rays: 4x less error. 96 patches: each RMSE is accurate to ~7%, so
  // the ratio to ~10%; 1.8x either way is about 6 standard deviations.
  EXPECT_GT(small / large, 4.0 / 1.8);
  EXPECT_LT(small / large, 4.0 * 1.8);
}

TEST(Furnace, StandardErrorIsCalibrated) {
  // The reported per-patch standard error must match the actual error: the
  // ratio of their RMS over 384 patches (8 batches) is within 20%.
  const SceneDescription d = furnace(8, 0.5, 1.0);
  Scene scene(d);
  const SolverResult r = run(d, 200000, 4);
  double err2 = 0.0, se2 = 0.0;
  for (uint32_t i = 0; i < scene.patchCount(); ++i) {
    err2 += std::pow(r.radiosity[i].y - 2.0, 2);
    se2 += std::pow(r.radiosityStdError[i].y, 2);
  }
  EXPECT_GT(std::sqrt(err2 / se2), 0.8);
  EXPECT_LT(std::sqrt(err2 / se2), 1.25);
}

namespace {
// Irradiance of patch 1 (the receiver) over `seeds` runs of `rays` rays each:
// it is a binomial proportion of F, so its variance is F(1-F)/rays.
void checkFormFactor(const SceneDescription& d, double F) {
  for (uint64_t rays : {2000ull, 200000ull}) {
    const double sigma = std::sqrt(F * (1 - F) / rays);
    const int seeds = 100;
    double sum = 0.0, sum2 = 0.0;
    for (int s = 0; s < seeds; ++s) {
      const SolverResult r = run(d, rays, 100 + s);
      const double err = r.irradiance[1].x - F;
      ASSERT_LT(std::abs(err), 6.5 * sigma) << "rays " << rays << " seed " << s;
      sum += err;
      sum2 += err * err;
      ASSERT_LT(r.energy.balanceError(), 1e-9);
    }
    // Unbiased: the mean error is within 5 standard errors of zero; and the
    // spread is the binomial one (RMS within 40%: 5.7 sigma for 100 seeds),
    // so error falls as 1/sqrt(rays).
    EXPECT_LT(std::abs(sum / seeds), 5 * sigma / std::sqrt(seeds)) << rays;
    const double rms = std::sqrt(sum2 / seeds);
    EXPECT_GT(rms / sigma, 0.6) << rays;
    EXPECT_LT(rms / sigma, 1.4) << rays;
  }
}
}  // namespace

TEST(FormFactor, ParallelUnitSquares) {
  const double F = hemirad::test::parallelRectanglesF(1, 1, 1);
  EXPECT_NEAR(F, 0.199825, 1e-6);
  checkFormFactor(hemirad::test::parallelSquares(1.0), F);
}

TEST(FormFactor, PerpendicularSquaresSharingAnEdge) {
  checkFormFactor(hemirad::test::perpendicularSquares(), 0.200044);
}

TEST(SphereInterior, MatchesAnalyticUpToFacets) {
  // B_i = E_i + rho Ebar / (1 - rho). The area-weighted mean is exact in any
  // closed enclosure. Per patch the error is the noise (the reported standard
  // error, whose calibration Furnace.StandardErrorIsCalibrated checks) plus
  // the facets' form-factor error, measured below 0.002 with 2e7 rays on this
  // 24 x 48 mesh; 0.005 is allowed for it.
  const double rho = 0.6, E = 5.0;
  const SceneDescription d = hemirad::test::sphereInterior(24, 48, rho, 0.7, E);
  Scene scene(d);
  const SolverResult r = run(d, 2000000, 5);
  const auto cmp = hemirad::test::compareWithSphere(scene, r, rho);
  const double rmse = cmp.rmse, se = cmp.se;
  EXPECT_LT(se, 0.03);  // ~ rho sqrt(P / N) = 0.014, times the cap's share
  EXPECT_LT(rmse, 1.5 * se + 0.005);
  // The mean misses only the unshot power (threshold 1e-6) and the noise of
  // the total, which a closed enclosure does not have: 1e-5 relative.
  EXPECT_NEAR(cmp.meanB, cmp.exactMean, 1e-5 * cmp.exactMean);
  EXPECT_LT(r.energy.balanceError(), 1e-9);
}

TEST(Energy, BalanceWithEscapeAndBackFaces) {
  // An open box seen from outside too: rays escape and hit back faces.
  SceneDescription d = hemirad::test::parallelSquares(0.5);
  for (auto& rho : d.reflectance) rho = glm::dvec3(0.7, 0.5, 0.3);
  // A third patch facing away (+z at z=0.25, between the squares, small).
  using V = glm::dvec3;
  hemirad::test::addQuad(d, V(0.4, 0.4, 0.25), V(0.6, 0.4, 0.25), V(0.6, 0.6, 0.25),
                         V(0.4, 0.6, 0.25), 1, V(0.5), V(0), 2);
  const SolverResult r = run(d, 300000, 6);
  EXPECT_GT(r.energy.escaped.x, 0.0);
  EXPECT_GT(r.energy.backFace.x, 0.0);
  EXPECT_LT(r.energy.balanceError(), 1e-9);
  const SolverResult loose = run(d, 300000, 6, 0.05);
  EXPECT_LT(loose.energy.balanceError(), 1e-9);
  EXPECT_GT(loose.energy.unshot.x, 0.0);
}

TEST(Determinism, ThreadCountDoesNotChangeABit) {
  // 2 batches of 500k rays: the first iterations span several 65536-ray blocks.
  const SceneDescription d = furnace(6, 0.7, 1.0);
  auto runWith = [&](int threads, uint64_t seed) {
    Scene scene(d);
    UniformSampler sampler;
    SolverOptions o = test::baselineOptions();
    o.rays = 1000000;
    o.batches = 2;
    o.seed = seed;
    o.convergenceThreshold = 1e-4;
    o.threads = threads;
    return solve(scene, sampler, o);
  };
  const SolverResult one = runWith(1, 42);
  const SolverResult two = runWith(2, 42);
  ASSERT_EQ(one.radiosity.size(), two.radiosity.size());
  EXPECT_EQ(0, std::memcmp(one.radiosity.data(), two.radiosity.data(),
                           one.radiosity.size() * sizeof(glm::dvec3)));
  EXPECT_EQ(0, std::memcmp(one.radiosityStdError.data(), two.radiosityStdError.data(),
                           one.radiosity.size() * sizeof(glm::dvec3)));
  EXPECT_EQ(one.transportRays, two.transportRays);
  EXPECT_EQ(one.iterations, two.iterations);
  const SolverResult other = runWith(2, 43);
  EXPECT_NE(0, std::memcmp(one.radiosity.data(), other.radiosity.data(),
                           one.radiosity.size() * sizeof(glm::dvec3)));
}

TEST(Budget, ThresholdZeroSpendsEveryRayWell) {
  // Threshold 0: the budget ends the solve, every ray is spent, and the plan
  // still gives the first iterations their share: RMSE within 1.5x theory.
  const SceneDescription d = furnace(4, 0.5, 1.0);
  Scene scene(d);
  const SolverResult r = run(d, 123457, 7, 0.0);
  EXPECT_EQ(r.transportRayCount, 123457u);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_LT(relativeRmse(scene, r, 2.0), 1.5 * 0.5 * std::sqrt(96.0 / 123457));
}

TEST(Budget, TooFewRaysForTheThresholdSaysSo) {
  const SceneDescription d = furnace(8, 0.5, 1.0);
  const SolverResult r = run(d, 20000, 7, 1e-6);
  EXPECT_FALSE(r.converged);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.back().find("Rays"), std::string::npos);
  EXPECT_LT(r.energy.balanceError(), 1e-9);
}

TEST(TwoSided, TwoReflectingSheets) {
  // Sheet 1 emits E from both faces, sheet 2 does not; both reflect rho to
  // both faces; unit squares one apart. Of sheet 1's 2 B1 leaving power,
  // F/2 reaches sheet 2 (only one face faces it): H2 = B1 F / 2, B2 = rho H2,
  // and symmetrically B1 = E + rho B2 F / 2, so B1 = E / (1 - rho^2 F^2 / 4).
  using V = glm::dvec3;
  SceneDescription d;
  hemirad::test::addQuad(d, V(0, 0, 0), V(1, 0, 0), V(1, 1, 0), V(0, 1, 0), 1, V(0.5), V(1), 0);
  hemirad::test::addQuad(d, V(0, 0, 1), V(0, 1, 1), V(1, 1, 1), V(1, 0, 1), 1, V(0.5), V(0), 1);
  SceneOptions so;
  so.twoSided = true;
  const uint64_t rays = 400000;
  const SolverResult r = run(d, rays, 9, 1e-9, 0, so);
  const double F = hemirad::test::parallelRectanglesF(1, 1, 1), rho = 0.5;
  const double b1 = 1.0 / (1 - rho * rho * F * F / 4), b2 = rho * b1 * F / 2;
  // H2 is a proportion p = F/2 of the first iteration's rays (most of the
  // budget) times 2 B1 / 2: sigma(B2) = rho sqrt(p (1-p) / (rays / 2)).
  const double sigma = rho * std::sqrt(F / 2 * (1 - F / 2) / (rays / 2.0));
  EXPECT_NEAR(r.radiosity[1].x, b2, 6 * sigma);
  EXPECT_NEAR(r.radiosity[0].x, b1, 6 * sigma * F);
  EXPECT_LT(r.energy.balanceError(), 1e-9);
}

TEST(TwoSided, ThinSheetSharesPowerBothWays) {
  // A two-sided emitter square: it emits E from both faces. Two receivers, one
  // above and one below at distance 1 facing it: each gets F of one face's
  // power, spread over its own two faces: H = F / 2.
  using V = glm::dvec3;
  SceneDescription d;
  hemirad::test::addQuad(d, V(0, 0, 0), V(1, 0, 0), V(1, 1, 0), V(0, 1, 0), 1, V(0), V(1), 0);
  hemirad::test::addQuad(d, V(0, 0, 1), V(0, 1, 1), V(1, 1, 1), V(1, 0, 1), 1, V(0), V(0), 1);
  hemirad::test::addQuad(d, V(0, 0, -1), V(1, 0, -1), V(1, 1, -1), V(0, 1, -1), 1, V(0), V(0), 2);
  SceneOptions so;
  so.twoSided = true;
  const uint64_t rays = 400000;
  const SolverResult r = run(d, rays, 8, 1e-6, 0, so);
  const double F = hemirad::test::parallelRectanglesF(1, 1, 1);
  // Emitted power 2 (two faces); each receiver gets 1 * F. Per ray: hit with
  // probability F/2, carrying 2/rays: sigma = 2 sqrt(p(1-p)/rays).
  const double sigma = 2 * std::sqrt(F / 2 * (1 - F / 2) / rays);
  EXPECT_NEAR(r.energy.emitted.x, 2.0, 1e-12);
  EXPECT_NEAR(r.irradiance[1].x, F / 2, 6 * sigma / 2);
  EXPECT_NEAR(r.irradiance[2].x, F / 2, 6 * sigma / 2);
}

TEST(Geometry, NonPlanarPatchLightsItself) {
  // An L-shaped emitter as ONE patch: two perpendicular unit squares sharing
  // an edge, E = 1, rho = 0. Each half sends F = 0.200044 of its power to the
  // other half, i.e. to the patch itself: H = F and escaped = (1 - F) emitted.
  using V = glm::dvec3;
  SceneDescription d;
  d.points = {V(0, 0, 0), V(1, 0, 0), V(1, 1, 0), V(0, 1, 0), V(0, 0, 1), V(1, 0, 1)};
  d.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 4, 5}, {0, 5, 1}};
  d.trianglePatch = {0, 0, 0, 0};
  d.reflectance = {V(0)};
  d.emission = {V(1)};
  Scene scene(d);
  ASSERT_FALSE(scene.patch(0).planar);
  const double F = 0.200044;
  const uint64_t rays = 400000;
  const SolverResult r = run(d, rays, 10);
  const double sigma = std::sqrt(F * (1 - F) / rays);
  EXPECT_NEAR(r.irradiance[0].x, F, 6 * sigma);
  EXPECT_NEAR(r.energy.escaped.x / r.energy.emitted.x, 1 - F, 6 * sigma);
  EXPECT_LT(r.energy.balanceError(), 1e-9);
}

TEST(Geometry, ThinGapsDoNotLeakInLargeScenes) {
  // A 1 m emitter and a blocker 1 mm above it, facing each other (rho 0):
  // the blocker gets F(1 x 1 at 1 mm) = 0.998. A tiny triangle 1 km away makes
  // the scene 1 km wide; the ray offset must not grow with it.
  SceneDescription d = hemirad::test::parallelSquares(0.001);
  const uint32_t b = static_cast<uint32_t>(d.points.size());
  d.points.insert(d.points.end(), {{1000, 0, 0}, {1000.01, 0, 0}, {1000, 0.01, 0}});
  d.triangles.push_back({b, b + 1, b + 2});
  d.trianglePatch.push_back(2);
  d.reflectance.push_back(glm::dvec3(0));
  d.emission.push_back(glm::dvec3(0));
  d.surfaceId.push_back(2);
  const double F = hemirad::test::parallelRectanglesF(1, 1, 0.001);
  const uint64_t rays = 200000;
  const SolverResult r = run(d, rays, 11);
  EXPECT_NEAR(r.irradiance[1].x, F, 6 * std::sqrt(F * (1 - F) / rays) + 1e-4);
}

namespace {
SolverResult abortAt(double fraction) {
  const SceneDescription d = furnace(8, 0.5, 1.0);
  Scene scene(d);
  UniformSampler sampler;
  SolverOptions o = test::baselineOptions();
  o.rays = 4000000;
  o.seed = 12;
  o.convergenceThreshold = 1e-6;
  o.progress = [fraction](double f, const std::string&) { return f < fraction; };
  return solve(scene, sampler, o);
}
}  // namespace

TEST(Abort, PartialResultUsesFinishedBatchesOnly) {
  // Aborting in batch 3 of 8: the result is the mean of the 2 finished
  // batches (unbiased, B = 2 within their noise), marked partial, balanced.
  const SolverResult r = abortAt(0.3);
  EXPECT_TRUE(r.aborted);
  EXPECT_FALSE(r.converged);
  double mean = 0.0;
  for (const auto& b : r.radiosity) mean += b.x / r.radiosity.size();
  EXPECT_NEAR(mean, 2.0, 2e-5);  // closed furnace: the mean is exact per batch
  EXPECT_LT(r.energy.balanceError(), 1e-9);
  EXPECT_LE(r.transportRayCount, 2u * 500000u);
  EXPECT_NE(r.warnings.back().find("2 of 8 batches"), std::string::npos) << r.warnings.back();
}

TEST(Abort, BeforeAnyTransportGivesEmission) {
  const SolverResult r = abortAt(0.0);
  EXPECT_TRUE(r.aborted);
  for (const auto& b : r.radiosity) EXPECT_EQ(b, glm::dvec3(1.0));
  EXPECT_EQ(r.transportRayCount, 0u);
  EXPECT_LT(r.energy.balanceError(), 1e-12);
}

TEST(Geometry, BackToBackFacesActAsOneWall) {
  // The receiver of the parallel squares doubled by a coincident twin facing
  // the other way (a wall modelled with two faces). Rays from the emitter
  // meet both at the same distance; the front face must win: H = F.
  SceneDescription d = hemirad::test::parallelSquares(1.0);
  using V = glm::dvec3;
  hemirad::test::addQuad(d, V(0, 0, 1), V(1, 0, 1), V(1, 1, 1), V(0, 1, 1), 1, V(0), V(0), 2);
  const double F = hemirad::test::parallelRectanglesF(1, 1, 1);
  const uint64_t rays = 200000;
  const SolverResult r = run(d, rays, 13);
  EXPECT_NEAR(r.irradiance[1].x, F, 6 * std::sqrt(F * (1 - F) / rays));
  EXPECT_EQ(r.energy.backFace.x, 0.0);
  EXPECT_LT(r.energy.balanceError(), 1e-9);
}

namespace {
// Emitter (rho 0) under a receiver of reflectance 0.9, one iteration per
// batch: what each batch leaves unshot is 0.9 x what its few rays brought to
// the receiver, so it varies from batch to batch.
SolverResult oneBounce(double threshold) {
  SceneDescription d = hemirad::test::parallelSquares(1.0);
  d.reflectance[1] = glm::dvec3(0.9);
  Scene scene(d);
  UniformSampler sampler;
  SolverOptions o = test::baselineOptions();
  o.rays = 8 * 200;
  o.seed = 4;
  o.maxIterations = 1;  // the plan then gives iteration 1 every ray, whatever the threshold
  o.convergenceThreshold = threshold;
  return solve(scene, sampler, o);
}
}  // namespace

TEST(Convergence, WarningStatesTheWorstBatch) {
  // Convergence is judged per batch. With the threshold between the mean
  // unshot fraction and the worst batch's, the solve has not converged and
  // the warning must give a value above the threshold (the worst batch's),
  // not the mean, which is below it.
  const SolverResult first = oneBounce(1e-9);
  const double mean = first.energy.unshot.x / first.energy.emitted.x;
  const double worst = first.worstUnshotFraction;
  ASSERT_GT(worst, 1.02 * mean);
  const double threshold = 0.5 * (mean + worst);
  const SolverResult r = oneBounce(threshold);
  EXPECT_FALSE(r.converged);
  ASSERT_FALSE(r.warnings.empty());
  const std::string& w = r.warnings.back();
  const std::string key = "the worst stopped with ";
  const size_t at = w.find(key);
  ASSERT_NE(at, std::string::npos) << w;
  EXPECT_GT(std::stod(w.substr(at + key.size())), threshold) << w;
  EXPECT_EQ(w.find(" of 8 batches"), w.find("in ") + 4) << w;  // "in k of 8 batches", k < 8
  EXPECT_EQ(w.find("in 8 of 8"), std::string::npos) << w;
}

TEST(Convergence, MaxIterationsIsNamedWhenItStopsTheSolve) {
  // Reflectance 0.999: 30 iterations leave 97% unshot with rays to spare in
  // the plan; the plan gives the last allowed iteration all remaining rays, so
  // the budget is also empty then, but MaxIterations is what stopped it.
  const SceneDescription d = furnace(2, 0.999, 1.0);
  Scene scene(d);
  UniformSampler sampler;
  SolverOptions o = test::baselineOptions();
  o.rays = 200000;
  o.seed = 2;
  o.convergenceThreshold = 1e-3;
  o.maxIterations = 30;
  const SolverResult r = solve(scene, sampler, o);
  EXPECT_EQ(r.iterations, 30u);
  ASSERT_FALSE(r.warnings.empty());
  const std::string& w = r.warnings.back();
  EXPECT_NE(w.find("stopped because MaxIterations (30) was reached"), std::string::npos) << w;
  EXPECT_EQ(w.find("(Rays) was spent"), std::string::npos) << w;
}

TEST(Abort, PolledEveryBlockOfRaysAndStopsAtTheRequest) {
  // Progress comes at most 65536 rays apart while shooting, and an abort
  // request stops the solve at that call: no ray is traced after it.
  // (Threshold 0: every batch spends its whole budget, so the fraction
  // reported is exactly the rays traced; a batch that converges early makes
  // the fraction jump to the next batch's start.)
  const SceneDescription d = furnace(8, 0.5, 1.0);
  Scene scene(d);
  UniformSampler sampler;
  SolverOptions o = test::baselineOptions();
  o.rays = 4000000;
  o.seed = 12;
  o.convergenceThreshold = 0.0;
  double last = 0.0, widest = 0.0, requestedAt = -1.0;
  bool shootingText = true;
  o.progress = [&](double f, const std::string& phase) {
    widest = std::max(widest, f - last);
    last = f;
    if (f > 0.0) shootingText &= phase.rfind("Shooting rays: batch ", 0) == 0;
    if (f >= 0.45) {
      requestedAt = f;
      return false;
    }
    return true;
  };
  const SolverResult r = solve(scene, sampler, o);
  EXPECT_TRUE(r.aborted);
  EXPECT_TRUE(shootingText);
  EXPECT_LE(widest * o.rays, 65536.0 + 1.0);
  EXPECT_NEAR(static_cast<double>(r.tracedRayCount), requestedAt * o.rays, 1.0);
  EXPECT_NE(r.warnings.back().find("aborted after " + std::to_string(r.tracedRayCount) + " of "),
            std::string::npos)
      << r.warnings.back();
  EXPECT_LT(r.energy.balanceError(), 1e-9);
}

TEST(History, OneRecordPerIterationAndPerBatch) {
  // A closed furnace (rho 0.5): in iteration 1 every patch shoots, all of it
  // lands, so the unshot fraction is exactly 0.5; it never rises (a patch
  // that gets no ray keeps its power, the rest shrinks by rho).
  const SceneDescription d = furnace(4, 0.5, 1.0);
  Scene scene(d);
  const SolverResult r = run(d, 200000, 3, 1e-4);
  ASSERT_TRUE(r.converged);
  ASSERT_FALSE(r.history.empty());
  uint32_t batch = 0, iteration = 0;
  uint64_t rays = 0;
  double seconds = 0.0, unshot = 1.0;
  for (const auto& h : r.history) {
    if (h.batch != batch) {
      EXPECT_EQ(h.batch, batch + 1);
      EXPECT_LE(unshot, 1e-4);  // the batch ended converged
      batch = h.batch;
      iteration = 0;
      unshot = 1.0;
    }
    EXPECT_EQ(h.iteration, iteration + 1);
    if (h.iteration == 1) EXPECT_NEAR(h.unshotFraction, 0.5, 1e-12);
    EXPECT_LE(h.unshotFraction, unshot * (1 + 1e-12));
    EXPECT_GT(h.rays, rays);
    EXPECT_GE(h.seconds, seconds);
    iteration = h.iteration;
    rays = h.rays;
    seconds = h.seconds;
    unshot = h.unshotFraction;
  }
  EXPECT_EQ(batch, 7u);
  EXPECT_EQ(rays, r.transportRayCount);
  EXPECT_LE(seconds, r.seconds);
  ASSERT_EQ(r.batchHistory.size(), 8u);
  EXPECT_EQ(r.batchHistory[0].relativeError, 0.0);  // one batch: no spread yet
  EXPECT_EQ(r.batchHistory.back().rays, r.transportRayCount);
  // The last record is the error of the result itself, from its SE.
  double se2 = 0.0, b = 0.0, area = 0.0;
  for (uint32_t i = 0; i < scene.patchCount(); ++i) {
    const auto& se = r.radiosityStdError[i];
    se2 += scene.patch(i).area * (se.x * se.x + se.y * se.y + se.z * se.z);
    b += scene.patch(i).area * (r.radiosity[i].x + r.radiosity[i].y + r.radiosity[i].z);
    area += scene.patch(i).area;
  }
  const double expected = std::sqrt(se2 / (3 * area)) / (b / (3 * area));
  EXPECT_NEAR(r.batchHistory.back().relativeError, expected, 1e-9 * expected);
  EXPECT_GT(r.batchHistory[1].relativeError, r.batchHistory.back().relativeError);
}

// Geometry that loses its light is named (issue 15, item 3).
namespace {
std::vector<std::string> geometryWarningsOf(const SceneDescription& d, uint64_t rays = 200000) {
  const Scene scene(d);
  UniformSampler sampler;
  SolverOptions o;
  o.rays = rays;
  const SolverResult r = solve(scene, sampler, o);
  std::vector<std::string> out;
  for (const auto& w : r.warnings)
    if (w.find("normals") != std::string::npos) out.push_back(w);
  return out;
}
bool anyHas(const std::vector<std::string>& ws, const std::string& text) {
  for (const auto& w : ws)
    if (w.find(text) != std::string::npos) return true;
  return false;
}
}  // namespace

TEST(GeometryWarnings, AClosedMeshWithNormalsOutwardIsNamed) {
  SceneDescription d = test::furnace(3, 0.5, 1.0);
  for (auto& t : d.triangles) std::swap(t[1], t[2]);  // every normal outward
  const auto ws = geometryWarningsOf(d);
  EXPECT_TRUE(
      anyHas(ws, "54 emitters sent every ray to the sky or to back faces (the first: patch 0)"))
      << ::testing::PrintToString(ws);
  EXPECT_TRUE(anyHas(ws, "looks closed")) << ::testing::PrintToString(ws);
  EXPECT_TRUE(anyHas(ws, "100% of the emitted power left it")) << ::testing::PrintToString(ws);
  // A small solve affords fewer probes (1% of its rays, 16 patches at least):
  // 5000 rays still tell the mesh is closed.
  const auto small = geometryWarningsOf(d, 5000);
  EXPECT_TRUE(anyHas(small, "looks closed")) << ::testing::PrintToString(small);
}

TEST(GeometryWarnings, SoundScenesGetNone) {
  EXPECT_TRUE(geometryWarningsOf(test::furnace(3, 0.5, 1.0)).empty());
  EXPECT_TRUE(geometryWarningsOf(test::openBox()).empty());
  // Open to the sky (most light escapes) but not closed: no warning.
  SceneDescription ground;
  using V = glm::dvec3;
  test::addQuad(ground, V(0, 0, 0), V(4, 0, 0), V(4, 4, 0), V(0, 4, 0), 4, V(0.5), V(0), 0);
  test::addQuad(ground, V(1.5, 1.5, 1), V(1.5, 2.5, 1), V(2.5, 2.5, 1), V(2.5, 1.5, 1), 1, V(0),
                V(10), 1);
  EXPECT_TRUE(geometryWarningsOf(ground).empty());
}

TEST(GeometryWarnings, FlippedWallsThatAbsorbTheLightAreNamed) {
  SceneDescription d = test::furnace(2, 0.5, 0.0);
  d.emission[0] = glm::dvec3(10.0);  // one emitter on the floor
  // The ceiling and two walls face outward: the floor's light meets their backs.
  for (size_t t = 8; t < 24; ++t) std::swap(d.triangles[t][1], d.triangles[t][2]);
  const auto ws = geometryWarningsOf(d);
  EXPECT_TRUE(anyHas(ws, "absorbed on back faces of one-sided patches"))
      << ::testing::PrintToString(ws);
  EXPECT_TRUE(anyHas(ws, "TwoSided")) << ::testing::PrintToString(ws);
}
