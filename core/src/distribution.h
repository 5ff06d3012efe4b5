// What a distributed solve (SolverOptions::distribution) does over
// processes: the collective checks before it and the per-iteration sums.
// Private to the engine.
#pragma once

#include <cstdint>
#include <vector>

#include "hemirad/estimator.h"
#include "hemirad/solver.h"

namespace hemirad {
class Sampler;
class Scene;
namespace detail {

/// Collective checks before a distributed solve, with the same outcome on
/// every process: the same patch count, each patch with exactly one owner,
/// and the same fingerprint (scene, strategy, options) everywhere. Throws
/// std::invalid_argument on every process alike. Returns whether any process
/// asked to stop (`stop` is this one's request).
bool checkDistribution(const Scene& scene, const Sampler& sampler, const SolverOptions& o,
                       bool stop);

/// The one message of an iteration: the deposits (received power and the
/// weights each shooter sent, escaped and back-face power) and the abort
/// flag, summed over processes. Only a patch's owner sends its weights, so
/// their sum is exact. Returns whether any process stopped.
bool exchangeDeposits(const Distribution& dist, Deposits& deposits, bool stopped);

/// Rays per patch summed over processes (only the owner counted them).
void sumRaysOverProcesses(const Distribution& dist, std::vector<uint64_t>& rays);

}  // namespace detail
}  // namespace hemirad
