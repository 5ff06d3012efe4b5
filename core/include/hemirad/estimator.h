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

#include "hemirad/table.h"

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
  /// Fraction of the ray's power delivered to `hit` (Front); the rest is
  /// held back for another technique that estimates the same transfer
  /// (direct light's next-event rays): it goes to -gatheringSurplus.
  double delivered = 1.0;
  /// For a Front hit on a patch that shoots this iteration: the density of
  /// the hit patch's own rays along this line reversed, relative to cosine
  /// sampling (Sampler::relativeDensity; 1 for plain cosine sampling).
  double reverseDensity = 1.0;
};

/// What one iteration's estimate leaves for the exchange and the
/// bookkeeping: per patch the power its front face received and the sum of
/// the weights its rays carried, and the power that escaped or met a back
/// face. All in W (RGB); sums are taken in ray order, so they do not depend
/// on the number of threads.
struct Deposits {
  std::vector<glm::dvec3> received;
  std::vector<double> weightSum;
  /// Per shooter, the weights of its rays that met a front face (the
  /// fraction of its view that is surfaces: the control variate's plan).
  std::vector<double> frontWeight;
  glm::dvec3 escaped{0.0};
  glm::dvec3 backFace{0.0};
  /// Estimators that gather (a line also brings the power of the patch it
  /// reached back to its shooter): what they gathered minus what their
  /// shooting held back for it. Zero in expectation; 0 for Shooting.
  glm::dvec3 gatheringSurplus{0.0};
  /// A shot ray carrying `power` lands as its record says: received at its
  /// hit (the delivered share; the rest held back), escaped, or absorbed on
  /// a back face. The one place a ray's outcome becomes deposits.
  void land(const RayRecord& rec, const glm::dvec3& power) {
    switch (rec.outcome) {
      case RayOutcome::Miss:
        escaped += power;
        break;
      case RayOutcome::Back:
        backFace += power;
        break;
      case RayOutcome::Front:
        received[rec.hit] += power * rec.delivered;
        gatheringSurplus -= power * (1.0 - rec.delivered);
        break;
    }
  }
  /// The control variate's field (batch.cpp): a ray of `shooter` holding
  /// back `heldBack` of the shooter's field brings `gathered` (the field of
  /// the patch it met) to its shooter when it meets a front face, the
  /// difference going to gatheringSurplus; otherwise what it held back
  /// escapes or is absorbed like a shot ray.
  void gather(const RayRecord& rec, uint32_t shooter, const glm::dvec3& heldBack,
              const glm::dvec3& gathered) {
    if (rec.outcome != RayOutcome::Front) {
      land(rec, heldBack);
      return;
    }
    received[shooter] += gathered;
    gatheringSurplus += gathered - heldBack;
  }
  void reset(size_t patches) {
    received.assign(patches, glm::dvec3(0.0));
    weightSum.assign(patches, 0.0);
    frontWeight.assign(patches, 0.0);
    escaped = backFace = gatheringSurplus = glm::dvec3(0.0);
  }
};

/// What an estimator knows of the iteration, per patch; the same on every
/// process (the plan's).
struct IterationView {
  const glm::dvec3* share = nullptr;     ///< W per unit weight of a shooter's rays (0: no rays)
  const glm::dvec3* unshot = nullptr;    ///< W, before the iteration
  const uint64_t* counts = nullptr;      ///< rays each patch shoots, all processes
  const double* shootingArea = nullptr;  ///< m^2: area times the faces that shoot
  /// 1: lines at this patch may be used both ways: no other patch lies on
  /// it (Patch::coincidentWith), so visibility is symmetric there
  const uint8_t* twoWay = nullptr;
};

class Estimator {
 public:
  virtual ~Estimator() = default;
  /// Records of `count` consecutive rays of patch `shooter` (serially, in ray
  /// order), each carrying view.share[shooter] (W per unit weight: the
  /// shooter's unshot power over its ray count) times its weight. Must keep
  /// the balance exact: everything a shooter sends lands in exactly one of
  /// received, escaped, backFace and (held back for gathering)
  /// gatheringSurplus, whatever is gathered is added to both received and
  /// gatheringSurplus, and weightSum[shooter] grows by the weights.
  virtual void deposit(const IterationView& view, uint32_t shooter, const RayRecord* records,
                       size_t count, Deposits& out) const = 0;
};

/// Stochastic Jacobi shooting: a ray's power goes where it lands. Unbiased
/// for any sampler honouring sampler.h's weighting contract.
class ShootingEstimator final : public Estimator {
 public:
  void deposit(const IterationView& view, uint32_t shooter, const RayRecord* records, size_t count,
               Deposits& out) const override;
};

/// Bidirectional transfers (multiple importance sampling of lines, after
/// Bekaert's stochastic Jacobi): a line from patch i to patch j could have
/// been drawn from either end. With N rays from a patch of shooting area a,
/// drawn with density rho relative to cosine sampling (1 for cosine
/// sampling; 1 / the ray's weight for a subdivided hemisphere), the density
/// of such lines is D_i = N_i rho_i / a_i from i's side and D_j = N_j rho_j
/// / a_j from j's (rho_j along the line reversed, RayRecord::
/// reverseDensity); with the balance heuristic each line moves
///     to j:  (unshot_i / a_i) / (D_i + D_j)   (shooting)
///     to i:  (unshot_j / a_j) / (D_i + D_j)   (gathering)
/// which is unbiased for both transfers, and never noisier than shooting
/// alone per pair, provided a line meets the same surfaces whichever end it
/// is drawn from. Used for pairs of patches that both shoot in the
/// iteration (a patch without rays keeps its power for the next, as in
/// shooting) and are both IterationView::twoWay (no coincident copy);
/// every other line is pure shooting. Energy is
/// conserved in expectation, not ray by ray: the difference is
/// Deposits::gatheringSurplus.
class BidirectionalEstimator final : public Estimator {
 public:
  void deposit(const IterationView& view, uint32_t shooter, const RayRecord* records, size_t count,
               Deposits& out) const override;
};

/// Values are stable (SolverOptions::estimator).
enum class EstimatorKind : uint8_t { Shooting = 0, Bidirectional = 1 };

struct EstimatorSpec {
  EstimatorKind id;
  const char* name;
  std::unique_ptr<Estimator> (*make)();
  const char* doc;
};

std::unique_ptr<Estimator> makeShootingEstimator();
std::unique_ptr<Estimator> makeBidirectionalEstimator();

/// The estimator table, in the order of the EstimatorKind values.
inline constexpr EstimatorSpec kEstimators[] = {
    {EstimatorKind::Shooting, "Shooting", &makeShootingEstimator,
     "a ray's power is received where it lands (stochastic Jacobi shooting)"},
    {EstimatorKind::Bidirectional, "Bidirectional", &makeBidirectionalEstimator,
     "a ray also brings the unshot power of the patch it reaches back to its shooter, weighted "
     "against shooting (multiple importance sampling)"},
};

static_assert(detail::rowsInOrder(kEstimators), "kEstimators rows follow the EstimatorKind values");
/// The names, by EstimatorKind value.
inline constexpr auto kEstimatorNames = detail::tableNames(kEstimators);

/// The estimator of a kind (throws std::invalid_argument for an unknown one).
std::unique_ptr<Estimator> makeEstimator(EstimatorKind kind);

}  // namespace hemirad
