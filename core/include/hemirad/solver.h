// Stochastic Jacobi shooting (progressive Monte Carlo radiosity).
//
// Each iteration spreads its rays over the patches in proportion to their
// unshot power (systematic sampling: the total is exact, every patch's expected
// count is right, and a patch whose expectation is below one still gets a ray
// with that probability). A patch that gets n > 0 rays shoots all its unshot
// power Phi, each ray carrying Phi/n times the sampler's weight; power that
// lands on a front face is received there, a fraction rho of it becomes the
// next iteration's unshot power and the rest is absorbed. A patch that gets no
// ray keeps its power for later. Every step moves power exactly, so
//     emitted = absorbed + escaped + unshot
// holds to rounding, and every deposit is an unbiased estimate of the
// deterministic Jacobi step.
//
// The ray budget is split into `batches` independent solves with their own
// random streams; the result is their mean and the standard error comes from
// their spread, which accounts for every source of noise (including noise
// carried from one iteration to the next).
//
// Distributed runs (SolverOptions::distribution): every process holds the
// whole Scene, in the same patch order, and shoots only from the patches it
// owns. The per-iteration state every process needs to take the same
// decisions (received power, the weights each shooter sent, escaped and
// back-face power, an abort flag) is summed over the processes by a callback,
// so each process keeps the whole, identical, unshot power; the counts of an
// iteration are then the same everywhere and a ray keeps the random stream
// (batch, iteration, patch, ray) it has in a serial run. A distributed solve
// therefore equals the serial one up to the order of floating-point sums
// (about 1e-15 relative), provided the patch order does not depend on the
// partition (the caller's job: global ids or a canonical key).
#pragma once

#include <cstdint>
#include <functional>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "hemirad/estimator.h"
#include "hemirad/points.h"
#include "hemirad/settings.h"

namespace hemirad {

class Scene;
class Sampler;

/// How a solve is split over processes. The engine knows nothing of MPI: the
/// caller passes which patches this process shoots and a sum over processes.
struct Distribution {
  /// Per patch, in the Scene's order: non-zero if this process shoots from
  /// it. Every patch must be owned by exactly one process (checked).
  std::vector<char> owned;
  /// Replaces values[0..count) by their element-wise sum over all processes.
  /// Must give every process bitwise the same result (sum in a fixed order,
  /// e.g. rank 0, 1, ...). The solver calls it the same number of times with
  /// the same count on every process; it may throw to abort the solve.
  std::function<void(double* values, size_t count)> sumOverProcesses;
  /// Empty `sumOverProcesses`: a serial solve (every patch is this process's).
  bool active() const { return static_cast<bool>(sumOverProcesses); }
};

struct SolverOptions {
  // Defaults and ranges: the settings table (settings.h), checked by solve().
  /// Rays of the whole solve: the sampler's probes (at most half) and transport.
  uint64_t rays = settingDefault<uint64_t>(Setting::Rays);
  /// Stop a batch when its unshot / emitted power falls below this.
  double convergenceThreshold = settingDefault<double>(Setting::ConvergenceThreshold);
  uint32_t maxIterations = settingDefault<uint32_t>(Setting::MaxIterations);  ///< per batch
  uint64_t seed = settingDefault<uint64_t>(Setting::Seed);
  /// Independent solves for the standard error; with targetError, the
  /// fewest batches the error is estimated from.
  uint32_t batches = settingDefault<uint32_t>(Setting::Batches);
  /// > 0: add batches until EstimatedError is at most this (Rays a cap).
  double targetError = settingDefault<double>(Setting::TargetError);
  int threads = settingDefault<int>(Setting::NumberOfThreads);  ///< 0: all cores
  /// How traced rays become received power (estimator.h's table).
  EstimatorKind estimator = settingDefault<EstimatorKind>(Setting::Estimator);
  /// Next-event rays for the direct light (direct_light.h in core/src).
  bool directLight = settingDefault<bool>(Setting::DirectLight);
  /// Gather a capped field of the unshot radiosity instead of shooting it
  /// (batch.cpp, "The control variate").
  bool controlVariate = settingDefault<bool>(Setting::ControlVariate);
  /// Where the rays' numbers come from (points.h's table).
  PointSetKind points = settingDefault<PointSetKind>(Setting::PointSet);
  /// Called from the calling thread with the fraction of Rays traced so far
  /// (subdivision rays, then transport rays) and the phase ("Subdividing
  /// hemispheres (...)", "Shooting rays: batch b of B, iteration i"): before
  /// and after the subdivision and after every 65536 transport rays (at
  /// least once per iteration). Return false to abort: the solve stops at
  /// that call, so the rays traced after an abort request are those of one
  /// poll interval at most; the result is then partial and marked so. The
  /// subdivision itself (Sampler::prepare) is not interrupted.
  std::function<bool(double fraction, const std::string& phase)> progress;
  /// Empty: serial. Otherwise see Distribution; the sampler then samples and
  /// observes only the rays of owned patches (beginIteration still gets
  /// every patch's count) and the result, complete and identical on every
  /// process, is the global one.
  Distribution distribution;
};

struct EnergyTotals {
  glm::dvec3 emitted{0.0};   ///< W, per channel
  glm::dvec3 absorbed{0.0};  ///< includes backFace
  glm::dvec3 backFace{0.0};  ///< absorbed on back faces of one-sided patches
  glm::dvec3 escaped{0.0};   ///< left the scene
  glm::dvec3 unshot{0.0};    ///< still to be shot when the solve stopped
  /// Bidirectional transfers: the power gathering brought in minus what
  /// shooting held back for it (zero in expectation, 0 for Shooting). The
  /// power accounted for is emitted + gatheringSurplus.
  glm::dvec3 gatheringSurplus{0.0};
  /// max over channels of |emitted + gatheringSurplus - absorbed - escaped -
  /// unshot| / emitted: rounding only, for every estimator
  double balanceError() const;
};

struct SolverResult {
  // Per patch (the Scene's order); RGB.
  std::vector<glm::dvec3> radiosity;   ///< B = E + rho H, W/m^2
  std::vector<glm::dvec3> irradiance;  ///< H, W/m^2
  std::vector<glm::dvec3> radiosityStdError;
  /// Half-width of a 95% interval of the radiosity: the standard error times
  /// the Student t quantile for the batches' degrees of freedom.
  std::vector<glm::dvec3> radiosityError95;
  std::vector<uint64_t> transportRays;  ///< rays shot from the patch
  std::vector<double> complexity;       ///< the sampler's estimate

  EnergyTotals energy;             ///< mean over batches
  uint32_t iterations = 0;         ///< most iterations of any batch
  uint64_t transportRayCount = 0;  ///< rays that went into the result
  /// Rays traced, subdivision rays and the discarded rays of an aborted batch included.
  uint64_t tracedRayCount = 0;
  /// Unshot / emitted power of the worst finished batch when it stopped
  /// (convergence is judged per batch against convergenceThreshold).
  double worstUnshotFraction = 0.0;
  uint64_t subdivisionRayCount = 0;
  double seconds = 0.0;
  bool converged = false;  ///< every batch (at least one) reached the threshold
  bool aborted = false;    ///< stopped by the progress callback: partial result
  /// The area-weighted relative RMS standard error of the radiosity
  /// (SolverResult::Batch::relativeError of the result; 0 below 2 batches).
  double estimatedError = 0.0;
  /// With targetError: whether the estimated error reached it.
  bool targetReached = false;
  std::vector<std::string> warnings;

  /// One record per shooting iteration of every batch, in order (at most
  /// 100000 per batch): the convergence history.
  struct Iteration {
    uint32_t batch;         ///< 0-based
    uint32_t iteration;     ///< 1-based, within the batch
    uint64_t rays;          ///< transport rays of the solve so far (all processes)
    double seconds;         ///< since the solve started
    double unshotFraction;  ///< the batch's unshot / emitted power after it
  };
  std::vector<Iteration> history;
  /// One record per finished batch: rays and seconds so far and the relative
  /// error of the mean over the batches so far, sqrt(area-weighted mean of
  /// SE^2) / (area-weighted mean of B), over patches and channels (0, not
  /// yet known, for the first batch).
  struct Batch {
    uint32_t batch;
    uint64_t rays;
    double seconds;
    double relativeError;
  };
  std::vector<Batch> batchHistory;
};

/// The 97.5% quantile of Student's t with `degreesOfFreedom` (>= 1): the
/// factor from a standard error of the mean of dof + 1 batches to the
/// half-width of a 95% interval (1.96 in the limit).
double studentT975(uint32_t degreesOfFreedom);

/// Runs the solve. Throws std::invalid_argument for bad options (on every
/// process of a distributed solve alike, including when processes disagree
/// on the scene, the options or the ownership).
SolverResult solve(const Scene& scene, Sampler& sampler, const SolverOptions& options);

}  // namespace hemirad
