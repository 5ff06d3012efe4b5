#include "hemirad/estimator.h"

namespace hemirad {

void BidirectionalEstimator::deposit(const IterationView& view, uint32_t i,
                                     const RayRecord* records, size_t count, Deposits& out) const {
  const glm::dvec3 share = view.share[i];
  double& weights = out.weightSum[i];
  // Line densities from each end: the patch's rays per shooting area, times
  // its sampler's density along the line relative to cosine sampling (1 /
  // the weight of the ray drawn there; RayRecord::reverseDensity at the far
  // end).
  const double perAreaI = static_cast<double>(view.counts[i]) / view.shootingArea[i];
  const bool mixI = view.twoWay[i] != 0;
  for (size_t r = 0; r < count; ++r) {
    const RayRecord& rec = records[r];
    const glm::dvec3 power = share * rec.weight;
    weights += rec.weight;
    // Mixed: a front hit (a one-sided back face never shoots back) on a
    // patch that shoots this iteration, two-way, and not i itself (a curved
    // patch seeing itself). Everything else is pure shooting.
    const uint32_t j = rec.hit;
    const bool mix = mixI && rec.outcome == RayOutcome::Front && j != i && view.counts[j] > 0 &&
                     view.twoWay[j] != 0;
    if (!mix) {
      out.land(rec, power);
      continue;
    }
    const double fromI = perAreaI / rec.weight;
    const double fromJ =
        static_cast<double>(view.counts[j]) / view.shootingArea[j] * rec.reverseDensity;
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
