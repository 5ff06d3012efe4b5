// View factors from the engine's rays (what thermal engineers take from a
// radiation tool).
//
// The view factor F_ij is the fraction of the cosine-weighted hemisphere of
// patch i (over its shooting faces: both, halved, for a two-sided scene)
// whose lines first meet the front of patch j. A ray of i drawn by the
// sampler with weight w (sampler.h's contract) gives the unbiased estimate
// w [the ray meets the front of j]; a patch's N rays average them. The rest
// of its hemisphere is the sky factor (lines that leave the scene) and the
// back-face factor (lines that first meet the back of a one-sided patch),
// so that row sum + sky + back = 1 (exactly, for cosine sampling; in
// expectation for a subdivided hemisphere).
//
// Reciprocity (Estimator Bidirectional). With a_i F_ij = a_j F_ji (a the
// shooting area), the lines of both patches estimate the same quantity
// G_ij = a_i F_ij. The two one-sided estimates are combined with the
// balance heuristic's weights for cosine-distributed lines, of densities
// D_i = N_i / a_i and D_j = N_j / a_j:
//     G_ij = (D_i a_i F^_ij + D_j a_j F^_ji) / (D_i + D_j)
// Fixed weights summing to 1 keep it unbiased for any sampler; the result
// is reciprocal to rounding, and a small patch's factors come from its own
// rays rather than from the few lines a large patch sends it. Pairs where
// a patch has a coincident copy (Patch::coincidentWith: visibility is not
// symmetric there), and rows computed alone (a row selection), keep their
// one-sided estimates.
//
// Closure (on request). Row sums are made 1 - sky - back (1 in a closed
// enclosure) by scaling: a reciprocal estimate by symmetric scaling
// G_ij <- s_i s_j G_ij (the iteration s_i <- s_i sqrt(t_i / r_i), t_i the
// target and r_i the current row sum of G: reciprocity is kept, every
// factor stays >= 0), a one-sided one by scaling each row. The largest
// |s_i s_j - 1| is reported. Closure is a correction, not an estimate: it
// biases the factors by up to that amount.
//
// The standard errors come from the spread of independent batches (each
// with its own random streams), as for the solve: they hold for
// quasi-random points too.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hemirad/estimator.h"
#include "hemirad/points.h"
#include "hemirad/settings.h"

namespace hemirad {

class Scene;
class Sampler;

/// How the rows are split over processes (the engine knows nothing of MPI):
/// each process traces the rows it owns, and after every batch the traced
/// rows are exchanged, so that every process combines, accumulates and
/// closes the whole matrix as a serial run does (bitwise the same result,
/// a row's rays depending on its patch, batch and seed alone).
struct ViewFactorDistribution {
  /// Per patch, in the Scene's order: non-zero if this process traces its
  /// row. Every patch must be owned by exactly one process.
  std::vector<char> owned;
  /// Every process's `values`, concatenated in rank order (the same on
  /// every process). Called the same number of times on every process; may
  /// throw to abort.
  std::function<std::vector<double>(const std::vector<double>& values)> concatenate;
  /// Empty `concatenate`: every row is this process's.
  bool active() const { return static_cast<bool>(concatenate); }
};

struct ViewFactorOptions {
  /// Rays each computed row traces (all batches together).
  uint64_t raysPerPatch = settingDefault<uint64_t>(Setting::ViewFactorRaysPerPatch);
  uint32_t batches = settingDefault<uint32_t>(Setting::Batches);
  uint64_t seed = settingDefault<uint64_t>(Setting::Seed);
  int threads = settingDefault<int>(Setting::NumberOfThreads);  ///< 0: all cores
  /// Shooting: one-sided rows; Bidirectional: reciprocal (see above).
  EstimatorKind estimator = settingDefault<EstimatorKind>(Setting::Estimator);
  PointSetKind points = settingDefault<PointSetKind>(Setting::PointSet);
  bool closure = settingDefault<bool>(Setting::ViewFactorClosure);
  /// Rows to compute (patch indices); empty: every patch.
  std::vector<uint32_t> rows;
  /// MiB the factors may take (0: no limit); checked before each batch
  /// from the entries so far.
  double memoryLimitMiB = 0.0;
  ViewFactorDistribution distribution;
  /// Called from the calling thread with the fraction of rays traced and the
  /// phase; return false to abort (the result is then empty, marked so).
  std::function<bool(double fraction, const std::string& phase)> progress;
};

struct ViewFactorResult {
  /// The factors, compressed sparse rows over all patches: row i's entries
  /// are columns[rowOffsets[i] .. rowOffsets[i + 1]), in increasing order,
  /// each with its factor and standard error. Rows not computed are empty.
  std::vector<uint64_t> rowOffsets;
  std::vector<uint32_t> columns;
  std::vector<double> factor;
  std::vector<double> stdError;
  /// Per patch (0 for rows not computed): the row sum, the sky factor and
  /// the back-face factor, each with its standard error.
  std::vector<double> rowSum, rowSumStdError;
  std::vector<double> sky, skyStdError;
  std::vector<double> backFace, backFaceStdError;
  std::vector<uint8_t> computed;   ///< 1 for the rows computed
  bool reciprocal = false;         ///< the bidirectional combination was applied
  bool closed = false;             ///< closure was applied
  double largestCorrection = 0.0;  ///< max |s_i s_j - 1| of the closure
  uint32_t closureIterations = 0;
  uint64_t transportRays = 0;
  uint64_t subdivisionRays = 0;
  uint32_t batches = 0;
  double seconds = 0.0;
  bool aborted = false;
  std::vector<std::string> warnings;
  size_t entries() const { return columns.size(); }
};

/// Computes the view factors of the scene's patches with the sampler's rays
/// (the sampler is prepared here). Throws std::invalid_argument for bad
/// options (a row out of range, no ray) and std::length_error when the
/// factors would pass memoryLimitMiB.
ViewFactorResult computeViewFactors(const Scene& scene, Sampler& sampler,
                                    const ViewFactorOptions& options);

}  // namespace hemirad
