// The sampler interface: how a patch's rays are spread over its hemisphere.
//
// A strategy implements Sampler and nothing else; the solver decides how many
// rays a patch shoots and carries power, the sampler only chooses directions
// and their weights.
//
// The weighting contract (the one place unbiasedness is defined). Shooting
// transports the patch's unshot power Phi with the cosine-weighted measure:
// the power reaching patch j is Phi * F_ij = Phi * Int_{dirs to j} cos/pi.
// A ray drawn with density p(w) (solid angle) that carries
//     Phi / n * weight,   weight = (cos(theta) / pi) / p(w)
// is an unbiased estimate of that, whatever p is, provided p > 0 wherever
// cos > 0. For stratified sampling (n_r rays in a region of projected-solid-
// angle fraction f_r, cosine-distributed inside it) weight = f_r * n / n_r.
// Samplers must also make the weights of one patch's n rays sum to n (true of
// the stratified form above), so that a patch shoots exactly its unshot power
// and energy balance holds exactly, not only in expectation.
#pragma once

#include <cstdint>
#include <functional>
#include <glm/vec3.hpp>
#include <memory>
#include <string>
#include <vector>

#include "hemirad/points.h"
#include "hemirad/strategy.h"

namespace hemirad {

class Scene;

/// Thrown by Sampler::prepare when its progress callback asks to stop.
struct PreparationAborted {};

/// One direction in the patch frame (z = patch normal), its weight (see the
/// contract above) and the region of the hemisphere it was drawn in (0 for
/// samplers without regions).
struct DirectionSample {
  glm::dvec3 local{0.0, 0.0, 1.0};
  double weight = 1.0;
  uint32_t region = 0;
};

/// What happened to the rays of one iteration, for strategies that adapt
/// (section 2.4 of the paper). Arrays are indexed by the iteration's ray
/// index; rays of a patch are contiguous, from rayOffset[p] to rayOffset[p+1].
struct IterationRays {
  const uint64_t* rayOffset = nullptr;  ///< patchCount + 1 entries
  const uint32_t* region = nullptr;
  const uint32_t* hitPatch = nullptr;  ///< kNoPatch for a miss
  size_t patchCount = 0;
};

class Sampler {
 public:
  explicit Sampler(Strategy strategy) : strategy_(strategy) {}
  virtual ~Sampler() = default;
  /// The strategy it was made for (its row of the strategy table).
  Strategy strategy() const { return strategy_; }

  /// Preprocessing once per solve (e.g. hemisphere subdivision); returns the
  /// number of rays it traced. Must be deterministic (no random numbers:
  /// the probes of the criteria are fixed directions).
  virtual uint64_t prepare(const Scene& scene) {
    (void)scene;
    return 0;
  }
  /// Polled by prepare() from the calling thread between groups of patches,
  /// with the fraction of patches done; returning false abandons the
  /// preprocessing: prepare() then throws PreparationAborted.
  void setPreparationProgress(std::function<bool(double fraction)> progress) {
    preparationProgress_ = std::move(progress);
  }
  /// Only the patches marked here (non-zero, in the Scene's order) need
  /// prepare()'s preprocessing: the caller never samples the others (a
  /// view-factor row selection, another process's rows). Empty: every
  /// patch. A patch's preprocessing must not depend on which others are
  /// prepared, so its rays stay what they would be.
  void setPreparedPatches(std::vector<char> patches) { preparedPatches_ = std::move(patches); }
  /// The most rays prepare() may trace (the solver passes half of Rays, so
  /// that preprocessing never eats the transport budget). Called before
  /// prepare(); samplers that trace nothing ignore it.
  virtual void setProbeBudget(uint64_t rays) { (void)rays; }
  /// Called before each independent batch of iterations: adaptive state restarts.
  virtual void beginBatch() {}
  /// Called (serially) before the rays of an iteration are traced, with the
  /// number of rays each patch shoots, the iteration's stream and the point
  /// set (whose offset() places strata systematically).
  virtual void beginIteration(const std::vector<uint64_t>& counts, uint32_t stream,
                              const PointSet& points) {
    (void)counts;
    (void)stream;
    (void)points;
  }

  /// Directions for rays [begin, end) of the `count` rays patch `patch`
  /// shoots in this iteration; out has end - begin entries. Must be a pure
  /// function of its arguments (called concurrently, from any thread). Ray r
  /// takes its numbers from `points` at {stream, patch, r}, dimensions
  /// kDirectionU and kDirectionV only (points.h), through a direct map (no
  /// rejection), so that stratified or quasi-random points stay so.
  virtual void sample(uint32_t patch, uint64_t count, uint64_t begin, uint64_t end,
                      const PointSet& points, uint32_t stream, DirectionSample* out) const = 0;

  /// The density of this patch's ray directions at `local` (patch frame,
  /// z >= 0; a two-sided patch's other face mirrored onto it) in the
  /// current iteration, relative to plain cosine sampling of as many rays:
  /// 1 for cosine sampling, and 1 / weight where a ray drawn there has that
  /// weight. What an estimator needs to weigh a line by the densities at
  /// both its ends (bidirectional transfers, direct light). Pure and
  /// thread-safe between one beginIteration() and the next.
  virtual double relativeDensity(uint32_t patch, const glm::dvec3& local) const = 0;
  /// Whether relativeDensity is 1 everywhere for this patch (every ray plain
  /// cosine-distributed with weight 1), so callers may skip the lookup.
  virtual bool cosineDistributed(uint32_t patch) const {
    (void)patch;
    return false;
  }

  /// Whether observe() wants the rays of each iteration (costs 8 bytes a ray).
  virtual bool observes() const { return false; }
  /// After each complete iteration (serially): what the rays hit.
  virtual void observe(const IterationRays& rays) { (void)rays; }

  /// The visual complexity the strategy estimated for a patch (0 if none).
  virtual double complexity(uint32_t patch) const {
    (void)patch;
    return 0.0;
  }

 protected:
  /// For prepare(): reports progress; throws PreparationAborted on a stop.
  void reportPreparation(double fraction) const {
    if (preparationProgress_ && !preparationProgress_(fraction)) throw PreparationAborted{};
  }
  /// For prepare(): whether patch p is to be prepared (setPreparedPatches).
  bool preparing(uint32_t p) const { return preparedPatches_.empty() || preparedPatches_[p]; }

 private:
  std::function<bool(double)> preparationProgress_;
  std::vector<char> preparedPatches_;
  Strategy strategy_;
};

/// Plain cosine directions (weight 1, region 0) for rays [begin, end) of a
/// patch, from its points' kDirectionU and kDirectionV.
void sampleCosineRun(uint32_t patch, uint64_t begin, uint64_t end, const PointSet& points,
                     uint32_t stream, DirectionSample* out);

/// Plain cosine-weighted sampling: p = cos/pi, every weight 1.
class UniformSampler final : public Sampler {
 public:
  UniformSampler() : Sampler(Strategy::Uniform) {}
  void sample(uint32_t patch, uint64_t count, uint64_t begin, uint64_t end, const PointSet& points,
              uint32_t stream, DirectionSample* out) const override;
  double relativeDensity(uint32_t, const glm::dvec3&) const override { return 1.0; }
  bool cosineDistributed(uint32_t) const override { return true; }
};

}  // namespace hemirad
