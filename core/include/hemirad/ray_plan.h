// How many rays an iteration of the shooting solver gets (see ray_plan.cpp).
#pragma once

#include <cstdint>

namespace hemirad {

/// Rays for the next iteration, from what is left of the budget
/// (`remaining` >= 1), the observed decay `ratio` of the unshot power per
/// iteration, the unshot fraction of the emitted power now, the
/// ConvergenceThreshold (0: spend the budget), the iterations still allowed
/// and the number of patches holding power. Always in [1, remaining].
uint64_t raysThisIteration(uint64_t remaining, double ratio, double unshotFraction,
                           double threshold, uint32_t iterationsLeft, uint64_t holders);

}  // namespace hemirad
