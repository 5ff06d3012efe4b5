// One independent batch of the stochastic Jacobi solve, as named steps:
//   plan        the iteration's rays per patch, from the unshot power
//   trace       a block of rays to RayRecords (parallel)
//   estimate    records to Deposits (the Estimator; serial, in ray order)
//   exchange    Deposits summed over processes (distribution.h)
//   bookkeeping power moved: received, absorbed, next unshot; history
// Private to the engine (solver.cpp runs the batches and merges them).
#pragma once

#include <chrono>
#include <functional>
#include <glm/vec3.hpp>
#include <memory>
#include <vector>

#include "direct_light.h"
#include "hemirad/estimator.h"
#include "hemirad/points.h"
#include "hemirad/sampling.h"
#include "hemirad/solver.h"

namespace hemirad {

class Sampler;
class Scene;

namespace detail {

struct CastRay;  // ray_caster.h

/// Rays traced between two progress polls; also the unit of the serial,
/// ray-ordered accumulation that makes results independent of thread count.
constexpr uint64_t kBlockRays = uint64_t{1} << 16;
/// Next-event rays take the point indices from 2^40 on (a point set treats
/// the high word as a separate stream of points: points.h).
constexpr uint64_t kNextEventIndex = uint64_t{1} << 40;
/// Iterations of one batch recorded in SolverResult::history (memory bound).
constexpr size_t kMaxHistory = 100000;

/// The random stream of an iteration of a batch.
inline uint32_t streamOf(uint32_t batch, uint32_t iteration) { return (batch << 24) | iteration; }

inline double sum3(const glm::dvec3& v) { return v.x + v.y + v.z; }

struct BatchOutput {
  std::vector<glm::dvec3> received;  ///< W, per patch
  std::vector<uint64_t> rays;        ///< shot from each patch (all processes)
  EnergyTotals energy;
  uint32_t iterations = 0;
  bool converged = false;
  bool budgetSpent = false;        ///< stopped because no ray was left
  bool iterationsReached = false;  ///< stopped because MaxIterations was reached
  bool aborted = false;
  double unshotFraction = 0.0;  ///< unshot / emitted power when the batch stopped
  uint64_t spent = 0;           ///< rays all processes traced in the batch
  /// Per patch over the batch: the weights of its rays, and of those that
  /// met a front face (all processes).
  std::vector<double> rayWeight, frontWeight;
  struct Step {
    uint32_t iteration;  ///< 1-based
    uint64_t rays;       ///< rays traced in the batch so far (all processes)
    std::chrono::steady_clock::time_point when;
    double unshotFraction;  ///< after the iteration
  };
  std::vector<Step> steps;  ///< at most kMaxHistory
};

/// One iteration's plan: a function of the (replicated) unshot power, so the
/// same on every process; each process traces the rays of its own patches.
struct IterationPlan {
  uint32_t iteration = 0;  ///< 0-based
  uint32_t stream = 0;
  uint64_t rays = 0;              ///< all processes
  std::vector<uint64_t> counts;   ///< rays per patch, all processes
  std::vector<uint64_t> traced;   ///< rays per patch this process traces
  std::vector<uint64_t> offsets;  ///< prefix sums of traced (patches + 1)
  std::vector<glm::dvec3> share;  ///< W per unit weight of each shooter's rays
  // The control variate (batch.cpp): the cap of the field's radiosity (0:
  // no field this iteration); per patch the field's radiosity (its unshot
  // radiosity, at most the cap), the W of its field per unit weight of its
  // rays, and its shooting area over its rays (what a ray's gathering scales).
  glm::dvec3 cap{0.0};
  std::vector<glm::dvec3> fieldRadiosity;  ///< empty without the control variate
  std::vector<glm::dvec3> field;
  std::vector<double> gatherArea;
  double unshotSum = 0.0;  ///< W (all channels) before the iteration
  // Direct light (the first iteration with SolverOptions::directLight): the
  // next-event rays per receiver, all processes and this process's.
  std::vector<uint64_t> nextEvent;
  std::vector<uint64_t> nextEventOffsets;  ///< prefix sums of this process's (patches + 1)
};

class BatchRunner {
 public:
  /// `progress(raysDoneInBatch, iteration)` returns false to abort; it is
  /// called after every block of kBlockRays rays (and at least once per iteration).
  using Progress = std::function<bool(uint64_t, uint32_t)>;
  BatchRunner(const Scene& scene, Sampler& sampler, const Estimator& estimator,
              const SolverOptions& options, const PointSet& points,
              const std::vector<Frame>& frames);
  BatchOutput run(uint32_t batch, uint64_t budget, const Progress& progress);

 private:
  struct State;
  void start(State& s, BatchOutput& out) const;
  bool plan(State& s, uint32_t batch, uint32_t iteration, BatchOutput& out);
  bool shoot(State& s, const Progress& progress, BatchOutput& out);
  void trace(const IterationPlan& plan, uint64_t begin, uint64_t end,
             std::vector<RayRecord>& records) const;
  void record(const IterationPlan& plan, uint32_t p, const CastRay& ray, RayRecord& rec) const;
  void estimate(State& s, uint64_t begin, uint64_t end, BatchOutput& out) const;
  void gatherField(State& s, uint32_t p, const RayRecord* records, size_t count) const;
  void planCounts(State& s, bool nextEvent);
  glm::dvec3 fieldCap(const State& s) const;
  void planField(State& s);
  uint64_t planDirect(State& s, double offset);
  double deliveredShare(const IterationPlan& plan, uint32_t shooter, const RayRecord& rec,
                        double cosShooter, double cosHit, double distance) const;
  double reverseDensity(const IterationPlan& plan, uint32_t patch, uint32_t triangle,
                        const glm::dvec3& dir) const;
  bool shootDirect(State& s, const Progress& progress, BatchOutput& out);
  /// Receiver j's next-event ray from its point u (kRayDimensions numbers).
  glm::dvec3 nextEventRay(const IterationPlan& plan, uint32_t receiver, const double* u) const;
  void bookkeeping(State& s, BatchOutput& out);
  double moveShotPower(State& s, BatchOutput& out) const;
  void finish(State& s, BatchOutput& out) const;

  const Scene& scene_;
  Sampler& sampler_;
  const Estimator& estimator_;
  const SolverOptions& opt_;
  const PointSet& points_;
  const std::vector<Frame>& frames_;
  std::vector<double> shootingArea_;  ///< m^2 per patch: area times the faces that shoot
  std::vector<uint8_t> twoWay_;       ///< per patch: IterationView::twoWay
  bool fieldGathers_ = false;         ///< the control variate may be used (no coincident patches)
  bool mixesLines_ = false;       ///< the estimator reads RayRecord::reverseDensity (Bidirectional)
  std::vector<uint8_t> hasArea_;  ///< per patch: it has triangles of positive area
  uint64_t areaPatches_ = 0;      ///< how many have
  std::unique_ptr<DirectLight> direct_;  ///< null without SolverOptions::directLight
};

}  // namespace detail
}  // namespace hemirad
