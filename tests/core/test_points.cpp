// The point sets (points.h): the Sobol' nets, the Owen scramble's nesting
// and uniformity, and what randomised QMC buys on an integral with a known value.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hemirad/points.h"

using namespace hemirad;

namespace {

// Whether the first 2^m points of Sobol' dimensions (a, b), each passed
// through `f`, put exactly one point in every elementary box of area 2^-m
// (a (0, m, 2)-net in base 2).
template <class F>
bool isNet(uint32_t a, uint32_t b, uint32_t m, F f) {
  for (uint32_t k = 0; k <= m; ++k) {  // boxes 2^-k wide, 2^-(m-k) high
    std::vector<int> count(size_t{1} << m, 0);
    for (uint32_t i = 0; i < (1u << m); ++i) {
      const uint32_t x = f(a, i), y = f(b, i);
      const uint32_t cell = (k ? x >> (32 - k) : 0) << (m - k) | (m - k ? y >> (32 - (m - k)) : 0);
      if (++count[cell] > 1) return false;
    }
  }
  return true;
}

uint32_t plain(uint32_t dim, uint32_t i) { return SobolPoints::sobol(dim, i); }

}  // namespace

TEST(Sobol, EveryDimensionStratifiesEveryPowerOfTwo) {
  for (uint32_t d = 0; d < kRayDimensions; ++d)
    for (uint32_t m = 0; m <= 12; ++m) {
      std::vector<int> count(size_t{1} << m, 0);
      for (uint32_t i = 0; i < (1u << m); ++i)
        ASSERT_EQ(++count[m ? SobolPoints::sobol(d, i) >> (32 - m) : 0], 1) << d << " " << m;
    }
}

TEST(Sobol, FirstTwoDimensionsAreANetForEveryPowerOfTwo) {
  for (uint32_t m = 0; m <= 12; ++m) EXPECT_TRUE(isNet(0, 1, m, plain)) << m;
  // A pair that is not: dimensions 1 and 2 (the test can fail).
  bool all = true;
  for (uint32_t m = 0; m <= 8; ++m) all = all && isNet(1, 2, m, plain);
  EXPECT_FALSE(all);
}

TEST(Sobol, KnownPoints) {
  // Van der Corput and Sobol's second dimension in natural (not Gray-code)
  // order: (0, 0), (1/2, 1/2), (1/4, 3/4), (3/4, 1/4), (1/8, 5/8), (5/8, 1/8).
  const double x[] = {0, 0.5, 0.25, 0.75, 0.125, 0.625};
  const double y[] = {0, 0.5, 0.75, 0.25, 0.625, 0.125};
  for (uint32_t i = 0; i < 6; ++i) {
    EXPECT_EQ(toUnit(SobolPoints::sobol(0, i)), x[i]) << i;
    EXPECT_EQ(toUnit(SobolPoints::sobol(1, i)), y[i]) << i;
  }
}

TEST(OwenScramble, KeepsTheNetsAndTheNesting) {
  for (const uint32_t seed : {0u, 1u, 0x9E3779B9u, 0xFFFFFFFFu}) {
    auto scrambled = [seed](uint32_t dim, uint32_t i) {
      return SobolPoints::owenScramble(SobolPoints::sobol(dim, i), seed * 2654435761u + dim);
    };
    for (uint32_t m = 0; m <= 10; ++m) EXPECT_TRUE(isNet(0, 1, m, scrambled)) << seed << " " << m;
  }
  // Two values that share their first k digits still do after scrambling.
  uint64_t state = 12345;
  auto next = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<uint32_t>(state >> 32);
  };
  for (int t = 0; t < 10000; ++t) {
    const uint32_t x = next(), s = next(), k = next() % 32;
    const uint32_t y = (x & ~(~0u >> k)) | (next() & (~0u >> k));  // same first k bits
    const uint32_t a = SobolPoints::owenScramble(x, s), b = SobolPoints::owenScramble(y, s);
    ASSERT_EQ(k ? a >> (32 - k) : 0, k ? b >> (32 - k) : 0) << x << " " << y << " " << k;
    if (x != y) ASSERT_NE(a, b);  // bijective
  }
}

TEST(SobolPoints, EveryPointIsUniformOverScrambles) {
  // One point index, 2^16 scrambles (patches): chi-square over 64 bins of
  // each coordinate. 63 degrees of freedom: P(chi2 > 150) < 1e-9.
  const SobolPoints points(7);
  for (const uint64_t index : {0ull, 1ull, 5ull, 1000ull}) {
    std::vector<std::vector<double>> bins(kRayDimensions, std::vector<double>(64, 0.0));
    const uint32_t n = 1u << 16;
    for (uint32_t p = 0; p < n; ++p) {
      double u[kRayDimensions];
      points.get({3, p, index}, 0, kRayDimensions, u);
      for (uint32_t d = 0; d < kRayDimensions; ++d) {
        ASSERT_GE(u[d], 0.0);
        ASSERT_LT(u[d], 1.0);
        bins[d][static_cast<size_t>(u[d] * 64)] += 1.0;
      }
    }
    for (uint32_t d = 0; d < kRayDimensions; ++d) {
      double chi2 = 0.0;
      for (const double c : bins[d]) chi2 += (c - n / 64.0) * (c - n / 64.0) / (n / 64.0);
      EXPECT_LT(chi2, 150.0) << "index " << index << " dimension " << d;
    }
  }
}

TEST(SobolPoints, APartOfThePointIsThePoint) {
  const SobolPoints points(11);
  for (uint64_t i : {0ull, 3ull, 77ull, (1ull << 32) + 5}) {
    double all[kRayDimensions], part[2];
    points.get({9, 4, i}, 0, kRayDimensions, all);
    points.get({9, 4, i}, kDirectionU, 2, part);
    EXPECT_EQ(part[0], all[kDirectionU]);
    EXPECT_EQ(part[1], all[kDirectionV]);
  }
  // Indices 2^32 apart are different points (an independent copy).
  double a[kRayDimensions], b[kRayDimensions];
  points.get({9, 4, 5}, 0, kRayDimensions, a);
  points.get({9, 4, (1ull << 32) + 5}, 0, kRayDimensions, b);
  EXPECT_NE(a[kDirectionU], b[kDirectionU]);
}

// getRun walks a run incrementally; it must give get()'s points bit for bit,
// across nibble carries and across the 2^32 boundary into the next copy.
TEST(PointSets, ARunIsItsPointsOneByOne) {
  const SobolPoints sobol(11);
  const PhiloxPoints philox(11);
  const PointSet* sets[] = {&sobol, &philox};
  struct Run {
    uint64_t start, n;
  };
  const Run runs[] = {{0, 1}, {0, 300}, {13, 70}, {255, 40}, {65530, 20}, {(1ull << 32) - 7, 15}};
  for (const PointSet* set : sets)
    for (const Run& run : runs)
      for (uint32_t first : {0u, 2u, 4u}) {
        const uint32_t count = kRayDimensions - first;
        std::vector<double> walked(run.n * count), one(count);
        set->getRun({3, 8, run.start}, run.n, first, count, walked.data());
        for (uint64_t i = 0; i < run.n; ++i) {
          set->get({3, 8, run.start + i}, first, count, one.data());
          for (uint32_t d = 0; d < count; ++d)
            ASSERT_EQ(walked[i * count + d], one[d])
                << "run at " << run.start << ", point " << i << ", dimension " << first + d;
        }
      }
}

TEST(SobolPoints, UnbiasedAndFarLessVariantThanIndependentPoints) {
  // The integral over [0,1)^2 of f(x, y) = x y e^(x + y) is 1 (by parts).
  // 4096 replicates (patches) of a 64-point estimate from each point set.
  auto f = [](double x, double y) { return x * y * std::exp(x + y); };
  const SobolPoints sobol(5);
  const PhiloxPoints philox(5);
  for (const PointSet* set :
       {static_cast<const PointSet*>(&sobol), static_cast<const PointSet*>(&philox)}) {
    double sum = 0.0, sum2 = 0.0;
    const int reps = 4096, n = 64;
    for (int r = 0; r < reps; ++r) {
      double est = 0.0;
      for (int i = 0; i < n; ++i) {
        double u[2];
        set->get({1, static_cast<uint32_t>(r), static_cast<uint64_t>(i)}, kDirectionU, 2, u);
        est += f(u[0], u[1]) / n;
      }
      sum += est;
      sum2 += est * est;
    }
    const double mean = sum / reps, var = sum2 / reps - mean * mean;
    // Unbiased: within 6 standard errors of the mean (P < 2e-9 to fail).
    EXPECT_NEAR(mean, 1.0, 6.0 * std::sqrt(var / reps));
    if (set == &sobol) {
      // Independent points: var = Var(f) / n = 0.1766 / 64 (exact: Var(f) =
      // ((e^2 + 1) / 4)^2 - 1). Scrambled nets of a smooth function: O(n^-3).
      EXPECT_LT(var, 0.01 * (std::pow((std::exp(2.0) + 1.0) / 4.0, 2) - 1.0) / n);
    }
  }
}

TEST(SobolPoints, APatchsDirectionsAreANet) {
  // What the samplers read: (kDirectionU, kDirectionV) of a patch's first
  // 2^m rays, whatever the stream, patch and seed.
  for (const uint64_t seed : {0ull, 99ull})
    for (const uint32_t patch : {0u, 17u}) {
      const SobolPoints points(seed);
      auto coordinate = [&](uint32_t d, uint32_t i) {
        double u[2];
        points.get({0x01000002u, patch, i}, kDirectionU, 2, u);
        return static_cast<uint32_t>(u[d] * 4294967296.0);
      };
      for (uint32_t m = 0; m <= 12; ++m) EXPECT_TRUE(isNet(0, 1, m, coordinate)) << m;
    }
}
