#include "hemirad/estimator.h"

namespace hemirad {

void BidirectionalEstimator::deposit(const IterationView& view, uint32_t i,
                                     const RayRecord* records, size_t count, Deposits& out) const {
  const glm::dvec3 share = view.share[i];
  double& weights = out.weightSum[i];
  // Line density from i's side (rays of weight 1: cosine-distributed).
  const double fromI = static_cast<double>(view.counts[i]) / view.shootingArea[i];
  const bool mixI = view.twoWay[i] != 0;
  for (size_t r = 0; r < count; ++r) {
    const RayRecord& rec = records[r];
    const glm::dvec3 power = share * rec.weight;
    weights += rec.weight;
    if (rec.outcome == RayOutcome::Miss) {
      out.escaped += power;
      continue;
    }
    if (rec.outcome == RayOutcome::Back) {  // a one-sided back face never shoots back
      out.backFace += power;
      continue;
    }
    const uint32_t j = rec.hit;
    // j's side: only a patch that shoots this iteration, two-way, and not i
    // itself (a curved patch seeing itself: pure shooting).
    const bool mix = mixI && j != i && view.counts[j] > 0 && view.twoWay[j] != 0;
    if (!mix) {
      out.received[j] += power * rec.delivered;
      out.gatheringSurplus -= power * (1.0 - rec.delivered);
      continue;
    }
    const double fromJ = static_cast<double>(view.counts[j]) / view.shootingArea[j];
    const double both = fromI + fromJ;
    const glm::dvec3 shot = power * (fromI / both);
    const glm::dvec3 gathered = (view.unshot[j] / view.shootingArea[j]) / both;
    out.received[j] += shot;
    out.received[i] += gathered;
    out.gatheringSurplus += gathered - (power - shot);
  }
}

std::unique_ptr<Estimator> makeBidirectionalEstimator() {
  return std::make_unique<BidirectionalEstimator>();
}

}  // namespace hemirad
