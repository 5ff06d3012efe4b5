#include <stdexcept>
#include <string>

#include "hemirad/estimator.h"

namespace hemirad {

void ShootingEstimator::deposit(const IterationView& view, uint32_t shooter,
                                const RayRecord* records, size_t count, Deposits& out) const {
  const glm::dvec3 share = view.share[shooter];
  double& weights = out.weightSum[shooter];
  for (size_t r = 0; r < count; ++r) {
    const RayRecord& rec = records[r];
    const glm::dvec3 power = share * rec.weight;
    weights += rec.weight;
    out.land(rec, power);
  }
}

std::unique_ptr<Estimator> makeShootingEstimator() { return std::make_unique<ShootingEstimator>(); }

std::unique_ptr<Estimator> makeEstimator(EstimatorKind kind) {
  const auto i = static_cast<size_t>(kind);
  if (i >= std::size(kEstimators))
    throw std::invalid_argument("estimator " + std::to_string(i) + " does not exist");
  return kEstimators[i].make();
}

}  // namespace hemirad
