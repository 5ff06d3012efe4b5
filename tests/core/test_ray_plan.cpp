#include <gtest/gtest.h>

#include <cmath>

#include "hemirad/ray_plan.h"

using hemirad::raysThisIteration;

TEST(RayPlan, AlwaysBetweenOneAndTheRemainingBudget) {
  for (uint64_t remaining : {1ull, 7ull, 1000ull, 123456789ull})
    for (double ratio : {0.0, 1e-12, 0.3, 0.9999})
      for (double unshot : {1.0, 0.5, 1e-3, 1e-9})
        for (double threshold : {0.0, 1e-6, 1e-3})
          for (uint64_t holders : {0ull, 1ull, 384ull, 10000000ull}) {
            const uint64_t n =
                raysThisIteration(remaining, ratio, unshot, threshold, 1000, holders);
            ASSERT_GE(n, 1u);
            ASSERT_LE(n, remaining);
          }
}

TEST(RayPlan, LastIterationOrNoReflectionTakesEverything) {
  EXPECT_EQ(raysThisIteration(5000, 0.5, 1.0, 1e-3, 1, 10), 5000u);    // one iteration left
  EXPECT_EQ(raysThisIteration(5000, 0.0, 1.0, 1e-3, 100, 10), 5000u);  // nothing comes back
}

TEST(RayPlan, GeometricShareWhenFloorsAreAffordable) {
  // r = 0.5 and a tiny floor: the first term of the geometric series over the
  // ~11 iterations needed for 5e-4, i.e. about half of the budget.
  const uint64_t n = raysThisIteration(1000000, 0.5, 1.0, 1e-3, 1000, 1);
  EXPECT_NEAR(static_cast<double>(n), 500000.0, 1000.0);
}

TEST(RayPlan, ThresholdZeroDoesNotStarveTheFirstIteration) {
  // Threshold 0 plans to 1e-12 (about 40 iterations at r = 0.5), not to
  // MaxIterations: the first iteration still gets about half of the budget.
  const uint64_t n = raysThisIteration(1000000, 0.5, 1.0, 0.0, 16777215, 100);
  EXPECT_GT(n, 400000u);
}

TEST(RayPlan, UnaffordableFloorsKeepIterationsAboveOneRayPerHolder) {
  // Budget 5000 for 1000 holders at 1e-6: floors do not fit. Early on the
  // geometric profile (a large share); in the tail at least one floor.
  EXPECT_GT(raysThisIteration(5000, 0.5, 1.0, 1e-6, 1000, 1000), 2000u);
  EXPECT_GE(raysThisIteration(5000, 0.5, 0.01, 1e-6, 1000, 1000), 1000u);
}
