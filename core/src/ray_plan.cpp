#include "hemirad/ray_plan.h"

#include <algorithm>
#include <cmath>

namespace hemirad {

// Rays for this iteration. The unshot power is expected to shrink by `ratio`
// per iteration (as observed, power kept by patches without rays included),
// so about K more iterations reach half the threshold (with threshold 0,
// 1e-12: the budget, not the threshold, then ends the solve).
// The remaining budget is planned over them as max(c * ratio^j, holders) rays
// for iteration j: constant rays per unit of power (the allocation that
// minimises variance) with a floor of one ray per patch that holds power.
// Without the floor the tail would shrink to a handful of rays, and since a
// patch that gets no ray keeps its power, the unshot power would hardly fall.
// When the budget cannot pay a floor for each of the K iterations: while most
// of the power is still unshot (above 10% of the emission) the rays follow the
// geometric profile over the iterations the budget can pay, so the first
// iterations, which carry most of the power, do not starve; in the tail the
// budget is spread evenly (at least a floor each), which buys the most
// iterations, hence the least truncation. No iteration dwindles to single
// rays. Power is conserved whatever the plan; only variance and truncation
// depend on it.
uint64_t raysThisIteration(uint64_t remaining, double ratio, double unshotFraction,
                           double threshold, uint32_t iterationsLeft, uint64_t holders) {
  const double budget = static_cast<double>(remaining);
  double needed = 1.0;
  if (ratio > 1e-9) {
    const double target = threshold > 0.0 ? 0.5 * threshold : 1e-12;
    needed = std::ceil(std::log(target / unshotFraction) / std::log(ratio));
    needed = std::clamp(needed, 1.0, static_cast<double>(iterationsLeft));
  }
  const double floor = static_cast<double>(std::max<uint64_t>(holders, 1));
  double n = budget;
  if (needed * floor > budget) {
    const double affordable = std::floor(budget / floor);
    if (unshotFraction > 0.1 && affordable > 1.0)
      n = budget * (1.0 - ratio) / (1.0 - std::pow(ratio, affordable));
    else
      n = std::max(floor, budget / needed);
  } else if (needed > 1.0) {
    // Planned total for scale c (increasing in c): the first J terms exceed the floor.
    auto planned = [&](double c) {
      double J = 0.0;
      if (c >= floor) J = std::min(needed, std::floor(std::log(floor / c) / std::log(ratio)) + 1.0);
      return c * (1.0 - std::pow(ratio, J)) / (1.0 - ratio) + (needed - J) * floor;
    };
    double lo = 0.0, hi = budget;
    for (int k = 0; k < 200 && hi - lo > 0.5; ++k) {
      const double mid = 0.5 * (lo + hi);
      (planned(mid) > budget ? hi : lo) = mid;
    }
    n = std::max(lo, floor);
  }
  n = std::clamp(std::round(n), 1.0, budget);
  return std::min<uint64_t>(remaining, static_cast<uint64_t>(n));
}

}  // namespace hemirad
