// Estimators: how traced rays become received power (the solve's "estimate"
// step). The trace step turns a patch's rays into RayRecords; an Estimator
// turns those records into Deposits; the exchange step sums Deposits over
// processes; the bookkeeping step moves the power (solver.h). Adding an
// estimator: a class in new files, then one row of kEstimators.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <iterator>
#include <memory>
#include <vector>

namespace hemirad {

enum class RayOutcome : uint8_t {
  Miss,   ///< left the scene
  Front,  ///< reached the front face of `hit`
  Back    ///< reached the back face of a one-sided patch (absorbed there)
};

/// One traced ray: its sampler weight (sampler.h's contract), what it
/// reached, and the hemisphere region it was drawn in.
struct RayRecord {
  double weight;
  uint32_t hit;  ///< kNoPatch for a miss
  uint32_t region;
  RayOutcome outcome;
};

/// What one iteration's estimate leaves for the exchange and the
/// bookkeeping: per patch the power its front face received and the sum of
/// the weights its rays carried, and the power that escaped or met a back
/// face. All in W (RGB); sums are taken in ray order, so they do not depend
/// on the number of threads.
struct Deposits {
  std::vector<glm::dvec3> received;
  std::vector<double> weightSum;
  glm::dvec3 escaped{0.0};
  glm::dvec3 backFace{0.0};
  void reset(size_t patches) {
    received.assign(patches, glm::dvec3(0.0));
    weightSum.assign(patches, 0.0);
    escaped = backFace = glm::dvec3(0.0);
  }
};

class Estimator {
 public:
  virtual ~Estimator() = default;
  /// Records of `count` consecutive rays of patch `shooter` (serially, in ray
  /// order), each carrying `share` (W per unit weight: the shooter's unshot
  /// power over its ray count) times its weight. Must keep the balance
  /// exact: everything a shooter sends lands in exactly one of received,
  /// escaped and backFace, and weightSum[shooter] grows by the weights.
  virtual void deposit(uint32_t shooter, const glm::dvec3& share, const RayRecord* records,
                       size_t count, Deposits& out) const = 0;
};

/// Stochastic Jacobi shooting: a ray's power goes where it lands. Unbiased
/// for any sampler honouring sampler.h's weighting contract.
class ShootingEstimator final : public Estimator {
 public:
  void deposit(uint32_t shooter, const glm::dvec3& share, const RayRecord* records, size_t count,
               Deposits& out) const override;
};

/// Values are stable (SolverOptions::estimator).
enum class EstimatorKind : uint8_t { Shooting = 0 };

struct EstimatorSpec {
  EstimatorKind id;
  const char* name;
  std::unique_ptr<Estimator> (*make)();
  const char* doc;
};

std::unique_ptr<Estimator> makeShootingEstimator();

/// The estimator table, in the order of the EstimatorKind values.
inline constexpr EstimatorSpec kEstimators[] = {
    {EstimatorKind::Shooting, "Shooting", &makeShootingEstimator,
     "a ray's power is received where it lands (stochastic Jacobi shooting)"},
};

/// The estimator of a kind (throws std::invalid_argument for an unknown one).
std::unique_ptr<Estimator> makeEstimator(EstimatorKind kind);

}  // namespace hemirad
