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
#pragma once

#include <cstdint>
#include <functional>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace hemirad {

class Scene;
class Sampler;

struct SolverOptions {
  uint64_t rays = 1000000;             ///< transport rays of the whole solve
  double convergenceThreshold = 1e-3;  ///< stop when unshot / emitted power falls below
  uint32_t maxIterations = 1000;       ///< per batch
  uint64_t seed = 0;
  uint32_t batches = 8;  ///< independent solves for the standard error, 2..64
  int threads = 0;       ///< 0: all cores
  /// Called from the calling thread a few times per iteration with the
  /// fraction of the ray budget done and the phase; return false to abort
  /// (the result is then partial and marked so).
  std::function<bool(double fraction, const std::string& phase)> progress;
};

struct EnergyTotals {
  glm::dvec3 emitted{0.0};   ///< W, per channel
  glm::dvec3 absorbed{0.0};  ///< includes backFace
  glm::dvec3 backFace{0.0};  ///< absorbed on back faces of one-sided patches
  glm::dvec3 escaped{0.0};   ///< left the scene
  glm::dvec3 unshot{0.0};    ///< still to be shot when the solve stopped
  /// max over channels of |emitted - absorbed - escaped - unshot| / emitted
  double balanceError() const;
};

struct SolverResult {
  // Per patch (the Scene's order); RGB.
  std::vector<glm::dvec3> radiosity;   ///< B = E + rho H, W/m^2
  std::vector<glm::dvec3> irradiance;  ///< H, W/m^2
  std::vector<glm::dvec3> radiosityStdError;
  std::vector<uint64_t> transportRays;  ///< rays shot from the patch
  std::vector<double> complexity;       ///< the sampler's estimate

  EnergyTotals energy;      ///< mean over batches
  uint32_t iterations = 0;  ///< most iterations of any batch
  uint64_t transportRayCount = 0;
  uint64_t subdivisionRayCount = 0;
  double seconds = 0.0;
  bool converged = false;  ///< every batch reached the threshold
  bool aborted = false;    ///< stopped by the progress callback: partial result
  std::vector<std::string> warnings;
};

/// Runs the solve. Throws std::invalid_argument for bad options.
SolverResult solve(const Scene& scene, Sampler& sampler, const SolverOptions& options);

}  // namespace hemirad
