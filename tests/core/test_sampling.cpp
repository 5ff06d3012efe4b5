#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <numeric>

#include "hemirad/rng.h"
#include "hemirad/sampling.h"

using namespace hemirad;

TEST(Philox, KnownAnswers) {
  // Random123's known-answer vectors for philox4x32-10.
  const auto zero = Philox4x32(0)({0, 0, 0, 0});
  EXPECT_EQ(zero[0], 0x6627e8d5u);
  EXPECT_EQ(zero[1], 0xe169c58du);
  EXPECT_EQ(zero[2], 0xbc57ac4cu);
  EXPECT_EQ(zero[3], 0x9b00dbd8u);
  const auto ones =
      Philox4x32(0xffffffffffffffffull)({0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu});
  EXPECT_EQ(ones[0], 0x408f276du);
  EXPECT_EQ(ones[1], 0x41c83b0eu);
  EXPECT_EQ(ones[2], 0xa20bc7c6u);
  EXPECT_EQ(ones[3], 0x6d5451fdu);
}

TEST(CosineHemisphere, RoundTrip) {
  const Philox4x32 gen(7);
  for (uint32_t i = 0; i < 20000; ++i) {
    const auto u = RayRandom(gen, {1, 2, i}).uniforms(0);
    const glm::dvec3 d = sampleCosineHemisphere(u[0], u[1]);
    ASSERT_NEAR(glm::length(d), 1.0, 1e-12);
    ASSERT_GE(d.z, 0.0);
    const glm::dvec2 back = invertCosineHemisphere(d);
    ASSERT_NEAR(back.x, u[0], 1e-9) << i;
    ASSERT_NEAR(back.y, u[1], 1e-9) << i;
  }
}

TEST(CosineHemisphere, PdfIntegratesToOne) {
  // Midpoint rule over (theta, phi): Int pdf dOmega = Int cos/pi sin dtheta dphi.
  const int n = 2000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double theta = (i + 0.5) * (kPi / 2) / n;
    const glm::dvec3 d(std::sin(theta), 0.0, std::cos(theta));
    sum += cosineHemispherePdf(d) * std::sin(theta) * (kPi / 2 / n) * 2 * kPi;
  }
  EXPECT_NEAR(sum, 1.0, 1e-6);
  EXPECT_EQ(cosineHemispherePdf(glm::dvec3(0, 0, -1)), 0.0);
}

TEST(CosineHemisphere, DistributionOfTheta) {
  // Under cos/pi, P(theta < t) = sin^2 t, and E[cos theta] = 2/3. Binomial and
  // mean bounds at 6 standard deviations.
  const Philox4x32 gen(11);
  const int n = 200000;
  const double cuts[] = {0.3, 0.7, 1.1};
  int below[3] = {0, 0, 0};
  double meanCos = 0.0;
  for (int i = 0; i < n; ++i) {
    const auto u = RayRandom(gen, {3, 0, static_cast<uint64_t>(i)}).uniforms(0);
    const glm::dvec3 d = sampleCosineHemisphere(u[0], u[1]);
    const double theta = std::acos(std::min(1.0, d.z));
    for (int k = 0; k < 3; ++k) below[k] += theta < cuts[k];
    meanCos += d.z / n;
  }
  for (int k = 0; k < 3; ++k) {
    const double p = std::pow(std::sin(cuts[k]), 2);
    EXPECT_NEAR(double(below[k]) / n, p, 6 * std::sqrt(p * (1 - p) / n));
  }
  // Var(cos) = E[cos^2] - 4/9 = 1/2 - 4/9 = 1/18.
  EXPECT_NEAR(meanCos, 2.0 / 3.0, 6 * std::sqrt(1.0 / 18 / n));
}

TEST(Frame, Orthonormal) {
  const glm::dvec3 normals[] = {{0, 0, 1},
                                {0, 0, -1},
                                {1, 0, 0},
                                glm::normalize(glm::dvec3(1, -2, 3)),
                                glm::normalize(glm::dvec3(1e-9, 0, -1))};
  for (const auto& n : normals) {
    const Frame f(n);
    EXPECT_NEAR(glm::dot(f.t, f.b), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(f.t, f.n), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(f.b, f.n), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(f.t), 1.0, 1e-12);
    EXPECT_NEAR(glm::length(f.b), 1.0, 1e-12);
    const glm::dvec3 w = glm::normalize(glm::dvec3(0.3, -0.4, 0.5));
    const glm::dvec3 back = f.toWorld(f.toLocal(w));
    EXPECT_NEAR(glm::length(back - w), 0.0, 1e-12);
  }
}

TEST(Triangle, UniformBarycentrics) {
  // The mean of a uniform point is the centroid; barycentrics sum to 1.
  const Philox4x32 gen(5);
  const int n = 100000;
  glm::dvec3 mean(0.0);
  for (int i = 0; i < n; ++i) {
    const auto u = RayRandom(gen, {0, 0, static_cast<uint64_t>(i)}).uniforms(0);
    const glm::dvec3 b = sampleTriangleBarycentric(u[0], u[1]);
    ASSERT_NEAR(b.x + b.y + b.z, 1.0, 1e-12);
    ASSERT_GE(std::min({b.x, b.y, b.z}), 0.0);
    mean += b / double(n);
  }
  // Var of one barycentric of a uniform point is 1/18.
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(mean[k], 1.0 / 3.0, 6 * std::sqrt(1.0 / 18 / n));
}

TEST(Systematic, TotalsExactAndCountsFloorOrCeil) {
  const Philox4x32 gen(3);
  for (uint32_t trial = 0; trial < 500; ++trial) {
    std::vector<double> w(1 + trial % 37);
    for (size_t i = 0; i < w.size(); ++i) {
      const auto u = RayRandom(gen, {trial, static_cast<uint32_t>(i), 0}).uniforms(0);
      w[i] = u[0] < 0.2 ? 0.0 : std::pow(10.0, 6 * u[1] - 3);
    }
    if (std::accumulate(w.begin(), w.end(), 0.0) == 0.0) w[0] = 1.0;
    const uint64_t total = 1 + trial * 13 % 1000;
    const double offset = toUnit(Philox4x32(9)({trial, 0, 0, 0})[0]);
    const auto c = systematicCounts(w, total, offset);
    ASSERT_EQ(std::accumulate(c.begin(), c.end(), uint64_t{0}), total);
    const double W = std::accumulate(w.begin(), w.end(), 0.0);
    for (size_t i = 0; i < w.size(); ++i) {
      const double expect = total * w[i] / W;
      if (w[i] == 0.0) {
        ASSERT_EQ(c[i], 0u);
        continue;
      }
      ASSERT_GE(double(c[i]), std::floor(expect) - 1e-9);
      ASSERT_LE(double(c[i]), std::ceil(expect) + 1e-9);
    }
  }
}

TEST(Systematic, CountsDoNotDependOnTheWeightsRange) {
  // Subnormal weights (total / sum overflowed: a fuzzed scene with powers of
  // 1e-310) and weights whose sum overflows give the counts of the same
  // weights in the normal range, offset by offset.
  const std::vector<double> w = {3.0, 1.0, 0.0, 2.0, 5.0};
  for (const int e : {-1072, 1021}) {
    std::vector<double> scaled(w.size());
    for (size_t i = 0; i < w.size(); ++i) scaled[i] = std::ldexp(w[i], e);
    for (int k = 0; k < 1000; ++k)
      ASSERT_EQ(systematicCounts(scaled, 1000003, (k + 0.5) / 1000),
                systematicCounts(w, 1000003, (k + 0.5) / 1000))
          << "2^" << e << ", offset " << k;
  }
  EXPECT_THROW(systematicCounts({1.0, HUGE_VAL}, 10, 0.5), std::invalid_argument);
  EXPECT_THROW(systematicCounts({std::nan(""), 1.0}, 10, 0.5), std::invalid_argument);
}

TEST(Systematic, ExpectedCountsAreExact) {
  // Averaged over a uniform grid of offsets, the counts equal the expectation
  // (the offset is the only randomness; a grid of K offsets integrates the
  // piecewise-constant count to within 1/K).
  const std::vector<double> w = {0.01, 3.0, 0.0, 0.5, 2.49, 0.001};
  const uint64_t total = 7;
  const int K = 100000;
  std::vector<double> mean(w.size(), 0.0);
  for (int k = 0; k < K; ++k) {
    const auto c = systematicCounts(w, total, (k + 0.5) / K);
    for (size_t i = 0; i < w.size(); ++i) mean[i] += double(c[i]) / K;
  }
  const double W = std::accumulate(w.begin(), w.end(), 0.0);
  for (size_t i = 0; i < w.size(); ++i) EXPECT_NEAR(mean[i], total * w[i] / W, 2.0 / K) << i;
}
