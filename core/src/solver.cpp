// solve(): checks the options, prepares the sampler (hemisphere
// subdivision), runs the independent batches (batch.h: plan, trace,
// estimate, exchange, bookkeeping) and merges them into the result, its
// standard error and its warnings.
#include "hemirad/solver.h"

#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/common.hpp>
#include <glm/exponential.hpp>
#include <sstream>
#include <stdexcept>

#include "batch.h"
#include "distribution.h"
#include "geometry_checks.h"
#include "hemirad/sampler.h"
#include "hemirad/scene.h"

namespace hemirad {

double EnergyTotals::balanceError() const {
  double worst = 0.0;
  for (int c = 0; c < 3; ++c) {
    if (!(emitted[c] > 0.0)) continue;
    const double rest = absorbed[c] + escaped[c] + unshot[c];
    worst = std::max(worst, std::abs(emitted[c] + gatheringSurplus[c] - rest) / emitted[c]);
  }
  return worst;
}

namespace {

// Batches a TargetError solve may run: a point set's stream holds the batch
// in 8 bits (batch.h's streamOf).
constexpr uint32_t kMaxTargetBatches = 256;
// The rays of each of a TargetError solve's first batches: at least
// kPilotBatchRays and kPilotRaysPerPatch a patch (batches that leave too
// much power unshot grow, see runToTarget).
constexpr uint64_t kPilotBatchRays = 10000;
constexpr uint64_t kPilotRaysPerPatch = 4;
// A TargetError batch may leave unshot at most this share of the target (as
// a fraction of the emitted power): the light it misses is a bias.
constexpr double kUnshotShare = 0.1;

using detail::BatchOutput;
using detail::sum3;

std::string formatNumber(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

void checkOptions(const SolverOptions& o) {
  // The settings table's ranges (settings.h); whole numbers beyond 2^53 are
  // compared exactly.
  std::string error;
  if (o.rays == 0 || o.rays > static_cast<uint64_t>(kMaxRays))
    error = "Rays is " + std::to_string(o.rays) + "; it must be in [1, 2^62]";
  else if (o.threads < 0)
    error = "NumberOfThreads is " + std::to_string(o.threads) + "; it must be >= 0 (0: all cores)";
  if (error.empty()) error = rangeError(Setting::ConvergenceThreshold, o.convergenceThreshold);
  if (error.empty()) error = rangeError(Setting::MaxIterations, o.maxIterations);
  if (error.empty()) error = rangeError(Setting::Batches, o.batches);
  if (error.empty()) error = rangeError(Setting::TargetError, o.targetError);
  if (error.empty()) error = rangeError(Setting::NumberOfThreads, o.threads);
  if (!error.empty()) throw std::invalid_argument(error);
}

// sqrt(area-weighted mean over patches and channels of SE^2) / (area-weighted
// mean over patches and channels of B), SE the standard error of the mean of
// `done` batches from the Welford sums m2 (SolverResult::batchHistory). 0
// (unknown) below 2 batches or without light: outputs hold no NaN.
double relativeError(const std::vector<Patch>& patches, const std::vector<glm::dvec3>& mean,
                     const std::vector<glm::dvec3>& m2, uint32_t done) {
  if (done < 2) return 0.0;
  const double k = done;
  double se2 = 0.0, b = 0.0, area = 0.0;  // sums of A * (sum over channels), and of A
  for (size_t i = 0; i < patches.size(); ++i) {
    se2 += patches[i].area * sum3(m2[i]) / (k * (k - 1.0));
    b += patches[i].area * sum3(mean[i]);
    area += patches[i].area;
  }
  return b > 0.0 ? std::sqrt(se2 / (3.0 * area)) / (b / (3.0 * area)) : 0.0;
}

/// The steps of one solve() call and what they share.
class Solve {
 public:
  Solve(const Scene& scene, Sampler& sampler, const SolverOptions& opt);
  SolverResult run();

 private:
  bool prepare();
  void runBatches();
  void runToTarget(detail::BatchRunner& runner, uint64_t transport);
  /// Some batch stopped with more than a tenth of TargetError unshot: a
  /// bias common to the batches, which their spread does not show.
  bool unshotBias() const {
    return notConverged_ > 0 && worstUnshot_ > kUnshotShare * opt_.targetError;
  }
  /// The target was met in spread, not in the light still unshot.
  void warnUnshotBias();
  std::string noLightWarning() const;
  bool runBatch(detail::BatchRunner& runner, uint32_t b, uint64_t budget, const std::string& phase);
  void restartSeries();
  void merge(uint32_t batch, const BatchOutput& o);
  void warnTargetMissed(uint64_t seriesRays, bool batchLimit);
  void finish();
  void warnNotConverged();
  void warnCoincident();
  bool stopped() {  // for prepare(): the solve was aborted
    res_.aborted = true;
    return false;
  }
  bool report(double fraction, const std::string& phase) const {
    return !opt_.progress || opt_.progress(fraction, phase);
  }
  double since(std::chrono::steady_clock::time_point t) const {
    return std::chrono::duration<double>(t - start_).count();
  }

  const Scene& scene_;
  Sampler& sampler_;
  const SolverOptions& opt_;
  const StrategySpec& strategy_;
  const std::chrono::steady_clock::time_point start_;
  const std::unique_ptr<PointSet> points_;
  std::vector<Frame> frames_;
  SolverResult res_;
  std::vector<glm::dvec3> m2_;    ///< Welford sums over batches
  detail::LightTallies tallies_;  ///< over the merged batches
  uint32_t batches_ = 0;          ///< batches planned
  uint32_t done_ = 0;             ///< batches merged
  bool budgetSpent_ = false, iterationsReached_ = false;
  uint32_t notConverged_ = 0;  ///< merged batches above the threshold
  double worstUnshot_ = 0.0;   ///< the largest unshot fraction of a merged batch
  uint64_t tracedRays_ = 0;    ///< transport rays traced, those of an aborted batch included
  uint64_t spentBefore_ = 0;   ///< rays (all processes) of the batches before this one
  uint64_t raysBefore_ = 0;    ///< transport budgets of the batches before this one
};

Solve::Solve(const Scene& scene, Sampler& sampler, const SolverOptions& opt)
    : scene_(scene),
      sampler_(sampler),
      opt_(opt),
      strategy_(strategySpec(sampler.strategy())),
      start_(std::chrono::steady_clock::now()),
      points_(makePointSet(opt.points, opt.seed)) {
  const size_t n = scene.patchCount();
  res_.radiosity.assign(n, glm::dvec3(0.0));
  res_.irradiance.assign(n, glm::dvec3(0.0));
  res_.radiosityStdError.assign(n, glm::dvec3(0.0));
  res_.radiosityError95.assign(n, glm::dvec3(0.0));
  res_.transportRays.assign(n, 0);
  res_.complexity.assign(n, 0.0);
  m2_.assign(n, glm::dvec3(0.0));
  frames_.reserve(n);
  for (const auto& p : scene.patches())
    frames_.emplace_back(p.triangleCount > 0 ? p.normal : glm::dvec3(0.0, 0.0, 1.0));
  batches_ = static_cast<uint32_t>(std::min<uint64_t>(opt.batches, opt.rays));
}

SolverResult Solve::run() {
  const int threads = opt_.threads > 0 ? opt_.threads : tbb::info::default_concurrency();
  tbb::task_arena arena(threads);
  arena.execute([&] {
    if (prepare()) runBatches();
    finish();  // its geometry checks trace in parallel too
  });
  res_.seconds = since(std::chrono::steady_clock::now());
  return res_;
}

// The sampler's preprocessing (the hemisphere subdivision), with progress
// and the collective checks of a distributed solve. False when no transport
// follows (aborted, or the probes took every ray).
bool Solve::prepare() {
  const bool subdivides = strategy_.criterion != nullptr;
  const std::string preparing =
      subdivides ? "Subdividing hemispheres (" + std::string(strategy_.name) + ")"
                 : "Preparing the solve";
  bool stop = !report(0.0, preparing);
  if (opt_.distribution.active()) stop = detail::checkDistribution(scene_, sampler_, opt_, stop);
  if (stop) return stopped();
  // Preprocessing may use at most half of the budget (Sampler::setProbeBudget).
  sampler_.setProbeBudget(opt_.rays / 2);
  // Progress (and a stop) during the subdivision too, in serial solves: a
  // process of a distributed solve must not leave alone (the others would
  // wait for its sums), so there a stop waits for the first iteration.
  if (subdivides && opt_.progress && !opt_.distribution.active())
    sampler_.setPreparationProgress([&](double fraction) {
      return opt_.progress(0.0, preparing + ": " +
                                    std::to_string(static_cast<int>(100.0 * fraction)) +
                                    "% of the patches");
    });
  try {
    res_.subdivisionRayCount = sampler_.prepare(scene_);
  } catch (const PreparationAborted&) {
    sampler_.setPreparationProgress(nullptr);
    return stopped();
  }
  sampler_.setPreparationProgress(nullptr);
  for (uint32_t i = 0; i < scene_.patchCount(); ++i) res_.complexity[i] = sampler_.complexity(i);
  if (subdivides && !report(std::min(1.0, res_.subdivisionRayCount / double(opt_.rays)),
                            "Subdivided hemispheres (" + std::to_string(res_.subdivisionRayCount) +
                                " probe rays)"))
    return stopped();
  // Subdivision rays come out of the same budget as transport rays.
  if (res_.subdivisionRayCount < opt_.rays) return true;
  res_.warnings.push_back("the hemisphere subdivision used " +
                          std::to_string(res_.subdivisionRayCount) + " rays, all of Rays (" +
                          std::to_string(opt_.rays) +
                          "): no transport was done; raise Rays or lower MaxLevel");
  return false;
}

// The independent batches, each with its share of the transport rays.
void Solve::runBatches() {
  const uint64_t transport = opt_.rays - res_.subdivisionRayCount;
  batches_ = static_cast<uint32_t>(std::min<uint64_t>(batches_, transport));
  const auto estimator = makeEstimator(opt_.estimator);
  detail::BatchRunner runner(scene_, sampler_, *estimator, opt_, *points_, frames_);
  if (opt_.targetError > 0.0) return runToTarget(runner, transport);
  for (uint32_t b = 0; b < batches_; ++b) {
    const uint64_t budget = transport / batches_ + (b < transport % batches_ ? 1 : 0);
    if (!runBatch(runner, b, budget,
                  "Shooting rays: batch " + std::to_string(b + 1) + " of " +
                      std::to_string(batches_) + ", iteration "))
      return;
  }
}

// One batch, merged unless aborted (an aborted batch stopped part-way
// through an iteration, so it is biased low; it is used only when no batch
// finished, marked partial). False when the solve stops.
bool Solve::runBatch(detail::BatchRunner& runner, uint32_t b, uint64_t budget,
                     const std::string& phase) {
  auto progress = [&](uint64_t raysDone, uint32_t iteration) {
    const double traced = static_cast<double>(res_.subdivisionRayCount + raysBefore_ + raysDone);
    return report(std::min(1.0, traced / static_cast<double>(opt_.rays)),
                  phase + std::to_string(iteration + 1));
  };
  const BatchOutput o = runner.run(b, budget, progress);
  raysBefore_ += budget;
  for (const uint64_t r : o.rays) tracedRays_ += r;
  for (const auto& step : o.steps)
    res_.history.push_back(
        {b, step.iteration, spentBefore_ + step.rays, since(step.when), step.unshotFraction});
  spentBefore_ += o.spent;
  res_.aborted = o.aborted;
  if (o.aborted && done_ > 0) return false;
  merge(b, o);
  return !o.aborted;
}

// TargetError. The batches of a series all have one size (independent and
// identically distributed, so the spread of their mean is estimated without
// bias and its Student t interval holds); they are added one at a time and
// the series stops as soon as the relative error of their mean is at most
// the target (at least Batches batches first). The first series is a
// pilot of small batches (kPilotBatchRays, kPilotRaysPerPatch). When
// a series would need more than 4 x Batches
// batches of its size, a new one starts with batches large enough for
// about 2 x Batches of them (the error taken to fall like 1/sqrt(rays),
// which randomised QMC beats), and the batches so far are set aside: their
// rays count as traced, not in the result. So are batches too small to
// shoot all but kUnshotShare x the target of the power (what they leave
// unshot is missing from all of them alike, a bias their spread cannot
// show): the size doubles. The cap (Rays) is never passed.
void Solve::runToTarget(detail::BatchRunner& runner, uint64_t transport) {
  const uint32_t least = batches_;
  uint64_t size = std::max<uint64_t>(
      1, std::min<uint64_t>(
             transport / least,
             std::max<uint64_t>(kPilotBatchRays, kPilotRaysPerPatch * scene_.patchCount())));
  uint64_t left = transport, seriesRays = 0;
  if (opt_.convergenceThreshold > kUnshotShare * opt_.targetError)
    res_.warnings.push_back("ConvergenceThreshold " + formatNumber(opt_.convergenceThreshold) +
                            " leaves up to that fraction of the light unshot, a bias more than a "
                            "tenth of TargetError " +
                            formatNumber(opt_.targetError) +
                            " that no error estimate shows; lower it to " +
                            formatNumber(kUnshotShare * opt_.targetError) + " or less");
  for (uint32_t b = 0; b < kMaxTargetBatches && left >= size; ++b) {
    std::ostringstream phase;
    phase << "Shooting rays: batch " << done_ + 1 << " (estimated error ";
    phase << (done_ >= 2 ? formatNumber(100.0 * res_.estimatedError) + "%" : "not yet known")
          << ", target " << formatNumber(100.0 * opt_.targetError) << "%), iteration ";
    if (!runBatch(runner, b, size, phase.str())) return;
    left -= size;
    seriesRays += size;
    if (unshotBias() && !iterationsReached_ && 2 * size <= left / least) {
      // The batch spent its rays with more power unshot than a tenth of the
      // target: every batch of this size misses about that much light
      // alike, a bias no spread shows. Twice the size, afresh.
      size *= 2;
      seriesRays = 0;
      restartSeries();
      continue;
    }
    // Two batches at least: one has no spread, so no error estimate.
    if (done_ < std::max<uint32_t>(least, 2)) continue;
    const double e = res_.estimatedError =
        relativeError(scene_.patches(), res_.radiosity, m2_, done_);
    if (e <= opt_.targetError) {
      // Below the target in spread, but if the batches still leave more than
      // a tenth of the target unshot (and could not be made larger, above),
      // that bias is not in the estimate: the target is not reached.
      res_.targetReached = !unshotBias();
      if (!res_.targetReached) warnUnshotBias();
      return;
    }
    const double need = done_ * (e / opt_.targetError) * (e / opt_.targetError);
    if (need <= 4.0 * least) continue;
    const auto grown = static_cast<uint64_t>(std::min<double>(
        static_cast<double>(size) * need / (2.0 * least), static_cast<double>(left / least)));
    if (grown <= size) continue;  // what is left allows no larger batches
    size = grown;
    seriesRays = 0;
    restartSeries();
  }
  if (!res_.aborted) warnTargetMissed(seriesRays, left >= size);
}

// No power enters the scene: no emission at all, or only on patches
// without area (they keep Radiosity = Emission and light nothing).
std::string Solve::noLightWarning() const {
  uint32_t emitters = 0, first = kNoPatch;
  for (uint32_t i = 0; i < scene_.patchCount(); ++i)
    if (sum3(scene_.patch(i).emission) > 0.0 &&
        (emitters++ == 0 || scene_.patchLabel(i) < scene_.patchLabel(first)))
      first = i;
  if (emitters == 0) return "no patch emits light: every radiosity is zero";
  return "no light enters the scene: the " + std::to_string(emitters) +
         (emitters == 1 ? " patch that emits has" : " patches that emit have") +
         " zero area (the first: " + scene_.describePatch(first) +
         "); every other radiosity is zero";
}

void Solve::warnUnshotBias() {
  std::ostringstream s;
  s << "TargetError " << formatNumber(opt_.targetError) << " not reached: the estimated error is "
    << formatNumber(res_.estimatedError) << ", but the batches left up to "
    << formatNumber(worstUnshot_)
    << " of the emitted power unshot, a bias the estimate does not show ("
    << (iterationsReached_
            ? "MaxIterations " + std::to_string(opt_.maxIterations) +
                  " stopped them; raise MaxIterations or Rays"
            : "Rays " + std::to_string(opt_.rays) + " is too few for larger batches; raise Rays")
    << ")";
  res_.warnings.push_back(s.str());
}

// A new series of batches: the merged state starts afresh.
void Solve::restartSeries() {
  const size_t n = scene_.patchCount();
  res_.radiosity.assign(n, glm::dvec3(0.0));
  res_.irradiance.assign(n, glm::dvec3(0.0));
  res_.transportRays.assign(n, 0);
  m2_.assign(n, glm::dvec3(0.0));
  res_.energy = EnergyTotals{};
  res_.iterations = 0;
  res_.estimatedError = 0.0;
  done_ = notConverged_ = 0;
  worstUnshot_ = 0.0;
  budgetSpent_ = iterationsReached_ = false;
}

void Solve::warnTargetMissed(uint64_t seriesRays, bool batchLimit) {
  const double e = res_.estimatedError, t = opt_.targetError;
  std::ostringstream s;
  s << "TargetError " << formatNumber(t) << " not reached: the estimated error is "
    << (done_ >= 2 ? formatNumber(e) : std::string("unknown")) << " after " << tracedRays_
    << " transport rays, "
    << (batchLimit ? "the " + std::to_string(kMaxTargetBatches) + " batches a solve may run"
                   : "all that Rays (" + std::to_string(opt_.rays) + ") allows");
  if (done_ >= 2 && e > 0.0)
    s << "; about " << formatNumber(static_cast<double>(seriesRays) * (e / t) * (e / t))
      << " rays would reach it (raise Rays)";
  if (unshotBias())
    s << "; the batches also left up to " << formatNumber(worstUnshot_)
      << " of the emitted power unshot, a bias the estimate does not show";
  res_.warnings.push_back(s.str());
}

// A finished batch (or the partial first one) into the running mean and
// the Welford sums of the radiosity, the energy totals and the history.
void Solve::merge(uint32_t batch, const BatchOutput& o) {
  const auto& patches = scene_.patches();
  const double faces = scene_.options().twoSided ? 2.0 : 1.0;
  budgetSpent_ |= o.budgetSpent;
  iterationsReached_ |= o.iterationsReached;
  notConverged_ += o.converged ? 0 : 1;
  worstUnshot_ = std::max(worstUnshot_, o.unshotFraction);
  res_.iterations = std::max(res_.iterations, o.iterations);
  const double k = ++done_;
  tallies_.rayWeight.resize(patches.size(), 0.0);
  tallies_.frontWeight.resize(patches.size(), 0.0);
  for (size_t i = 0; i < patches.size(); ++i) {
    res_.transportRays[i] += o.rays[i];
    if (i < o.rayWeight.size()) {  // empty when nothing was shot (no emitter)
      tallies_.rayWeight[i] += o.rayWeight[i];
      tallies_.frontWeight[i] += o.frontWeight[i];
    }
    // Irradiance per unit area of emitting, receiving face(s).
    const glm::dvec3 h =
        patches[i].area > 0.0 ? o.received[i] / (faces * patches[i].area) : glm::dvec3(0.0);
    const glm::dvec3 b = patches[i].emission + patches[i].reflectance * h;
    const glm::dvec3 delta = b - res_.radiosity[i];
    res_.radiosity[i] += delta / k;
    m2_[i] += delta * (b - res_.radiosity[i]);
    res_.irradiance[i] += (h - res_.irradiance[i]) / k;
  }
  res_.batchHistory.push_back({batch, spentBefore_, since(std::chrono::steady_clock::now()),
                               relativeError(patches, res_.radiosity, m2_, done_)});
  res_.energy.emitted += o.energy.emitted;
  res_.energy.absorbed += o.energy.absorbed;
  res_.energy.backFace += o.energy.backFace;
  res_.energy.escaped += o.energy.escaped;
  res_.energy.unshot += o.energy.unshot;
  res_.energy.gatheringSurplus += o.energy.gatheringSurplus;
}

// Means over the merged batches, the standard error, counts and warnings.
void Solve::finish() {
  const auto& patches = scene_.patches();
  if (done_ == 0) {
    // Aborted before any transport: only the emission is known.
    const double faces = scene_.options().twoSided ? 2.0 : 1.0;
    for (size_t i = 0; i < patches.size(); ++i) res_.radiosity[i] = patches[i].emission;
    for (const auto& p : patches) res_.energy.emitted += p.emission * (faces * p.area);
    res_.energy.unshot = res_.energy.emitted;
  }
  const double k = std::max<uint32_t>(done_, 1);
  for (glm::dvec3* e : {&res_.energy.emitted, &res_.energy.absorbed, &res_.energy.backFace,
                        &res_.energy.escaped, &res_.energy.unshot, &res_.energy.gatheringSurplus})
    *e /= k;
  for (size_t i = 0; i < patches.size(); ++i) {
    // With one batch there is no spread to measure: report the value itself
    // as the (conservative) error rather than a false zero.
    res_.radiosityStdError[i] = done_ >= 2 ? glm::sqrt(m2_[i] / (k * (k - 1.0)))
                                           : glm::abs(res_.radiosity[i] - patches[i].emission);
    res_.radiosityError95[i] =
        res_.radiosityStdError[i] * (done_ >= 2 ? studentT975(done_ - 1) : 1.0);
    res_.transportRayCount += res_.transportRays[i];
  }
  res_.estimatedError = relativeError(patches, res_.radiosity, m2_, done_);
  res_.converged = done_ > 0 && notConverged_ == 0 && !res_.aborted;
  res_.worstUnshotFraction = worstUnshot_;
  res_.tracedRayCount = res_.subdivisionRayCount + tracedRays_;
  if (!(scene_.totalEmittedPowerSum() > 0.0)) res_.warnings.push_back(noLightWarning());
  if (scene_.coincidentPatchCount() > 0) warnCoincident();
  if (done_ > 0 && !res_.aborted)
    for (auto& w : detail::geometryWarnings(scene_, res_.energy, tallies_, res_.transportRayCount))
      res_.warnings.push_back(std::move(w));
  if (res_.aborted)
    res_.warnings.push_back(
        "the solve was aborted after " + std::to_string(res_.tracedRayCount) + " of " +
        std::to_string(opt_.rays) + " rays: the result is partial (" + std::to_string(done_) +
        (opt_.targetError > 0.0 ? "" : " of " + std::to_string(batches_)) + " batches" +
        (done_ <= 1 ? ", the error estimate is unreliable" : "") + ")");
  // With threshold 0 the budget is meant to end the solve: no warning then.
  if (notConverged_ > 0 && !res_.aborted && opt_.convergenceThreshold > 0.0) warnNotConverged();
}

// Convergence is judged per batch: state the worst batch, the one that
// failed the threshold, and only then the mean (which may be below it).
// Coincident surfaces: named with a count and the first pair (issue 15's
// "suspicious geometry"), and what the estimator does about them.
void Solve::warnCoincident() {
  uint32_t first = 0;
  while (scene_.patch(first).coincidentWith == kNoPatch) ++first;
  std::ostringstream s;
  s << scene_.coincidentPatchCount() << " patches lie on another patch facing the same way (the "
    << "first: " << scene_.describePatch(first) << " on "
    << scene_.describePatch(scene_.patch(first).coincidentWith)
    << "): a surface modelled twice? Rays stop at whichever copy the ray tracer picks, so the "
       "copies share their light arbitrarily (only their sum is meaningful)";
  if (opt_.estimator == EstimatorKind::Bidirectional)
    s << "; bidirectional transfers use plain shooting for them";
  res_.warnings.push_back(s.str());
}

void Solve::warnNotConverged() {
  const std::string iterationBound = "MaxIterations (" + std::to_string(opt_.maxIterations) + ")";
  std::ostringstream s;
  s << "unshot power is above ConvergenceThreshold " << opt_.convergenceThreshold << " in "
    << notConverged_ << " of " << done_ << " batches (the worst stopped with "
    << formatNumber(worstUnshot_) << " of its emitted power unshot; mean over batches "
    << formatNumber(sum3(res_.energy.unshot) / std::max(1e-300, sum3(res_.energy.emitted)))
    << ", that is (" << formatNumber(res_.energy.unshot.x) << ", "
    << formatNumber(res_.energy.unshot.y) << ", " << formatNumber(res_.energy.unshot.z)
    << ") W in R, G, B): stopped because ";
  if (budgetSpent_ && iterationsReached_)
    s << "the ray budget (Rays) was spent in some batches and " << iterationBound
      << " was reached in others; radiosity misses that power (raise Rays and MaxIterations)";
  else if (iterationsReached_)
    s << iterationBound << " was reached; radiosity misses that power (raise MaxIterations)";
  else
    s << "the ray budget (Rays) was spent; radiosity misses that power (raise Rays)";
  res_.warnings.push_back(s.str());
}

}  // namespace

double studentT975(uint32_t dof) {
  // Exact to the printed digits up to 30 degrees of freedom; beyond, the
  // Cornish-Fisher expansion in 1/dof about the normal quantile (error
  // below 1e-6 there).
  static constexpr double kTable[30] = {12.7062047, 4.30265273, 3.18244631, 2.77644511, 2.57058184,
                                        2.44691185, 2.36462425, 2.30600414, 2.26215716, 2.22813885,
                                        2.20098516, 2.17881283, 2.16036866, 2.14478669, 2.13144955,
                                        2.11990530, 2.10981558, 2.10092204, 2.09302405, 2.08596345,
                                        2.07961384, 2.07387307, 2.06865761, 2.06389856, 2.05953855,
                                        2.05552944, 2.05183052, 2.04840714, 2.04522964, 2.04227246};
  if (dof == 0) throw std::invalid_argument("Student t needs at least 1 degree of freedom");
  if (dof <= 30) return kTable[dof - 1];
  const double z = 1.959963984540054, n = dof;
  const double z2 = z * z, z3 = z2 * z, z5 = z3 * z2, z7 = z5 * z2, z9 = z7 * z2;
  return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * n * n * n) +
         (79 * z9 + 776 * z7 + 1482 * z5 - 1920 * z3 - 945 * z) / (92160 * n * n * n * n);
}

SolverResult solve(const Scene& scene, Sampler& sampler, const SolverOptions& opt) {
  checkOptions(opt);
  return Solve(scene, sampler, opt).run();
}

}  // namespace hemirad
