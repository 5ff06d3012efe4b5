// Spherical triangles, hemisphere subdivision and its sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <glm/geometric.hpp>

#include "hemirad/centroid_tree.h"
#include "hemirad/hemisphere_neighbours.h"
#include "hemirad/rng.h"
#include "hemirad/sampling.h"
#include "hemirad/spherical_triangle.h"
#include "scenes.h"

using namespace hemirad;

TEST(SphericalTriangle, RegularLevelsSumToTwoPiAndPi) {
  for (int level = 0; level <= 6; ++level) {
    double omega = 0.0, phi = 0.0;
    for (const auto& t : test::regularLeaves(level)) {
      omega += t.solidAngle();
      phi += t.projectedSolidAngle();
      ASSERT_GT(glm::dot(t.a, glm::cross(t.b, t.c)), 0.0) << "orientation kept";
    }
    EXPECT_NEAR(omega, 2 * kPi, 1e-9) << level;
    EXPECT_NEAR(phi, kPi, 1e-9) << level;
  }
}

TEST(SphericalTriangle, AdaptiveLeavesSumToTwoPiAndPi) {
  // Split a pseudo-random subset at every level, down to level 7.
  const Philox4x32 gen(21);
  std::vector<SphericalTriangle> leaves;
  uint32_t counter = 0;
  std::function<void(const SphericalTriangle&, int)> go = [&](const SphericalTriangle& t, int l) {
    const double u = toUnit(gen({counter++, 0, 0, 0})[0]);
    if (l < 7 && u < 0.45) {
      for (const auto& c : t.children()) go(c, l + 1);
    } else {
      leaves.push_back(t);
    }
  };
  for (const auto& t : initialHemisphere()) go(t, 0);
  double omega = 0.0, phi = 0.0;
  for (const auto& t : leaves) {
    omega += t.solidAngle();
    phi += t.projectedSolidAngle();
  }
  EXPECT_GT(leaves.size(), 20u);
  EXPECT_NEAR(omega, 2 * kPi, 1e-9);
  EXPECT_NEAR(phi, kPi, 1e-9);
}

TEST(SphericalTriangle, ProjectedSolidAngleOfSmallTriangles) {
  // For a small triangle, Phi ~ cos(centre) * Omega.
  for (const auto& t : test::regularLeaves(6)) {
    const double approx = t.centroidDirection().z * t.solidAngle();
    ASSERT_NEAR(t.projectedSolidAngle(), approx, 2e-3 * t.solidAngle());
  }
}

TEST(SphericalTriangle, MaxCosineBoundsTheTriangle) {
  const Philox4x32 gen(2);
  for (const auto& t : test::regularLeaves(3)) {
    const double top = t.maxCosine();
    EXPECT_GE(top, std::max({t.a.z, t.b.z, t.c.z}) - 1e-15);
    for (uint32_t i = 0; i < 200; ++i) {
      const auto u = RayRandom(gen, {1, 2, i}).uniforms(0);
      ASSERT_LE(t.sampleUniform(u[0], u[1]).z, top + 1e-12);
    }
  }
  EXPECT_EQ(initialHemisphere()[0].maxCosine(), 1.0);
}

TEST(SphericalTriangle, MaxCosineIsTight) {
  // The highest point of a triangle without the pole is on an edge: walk
  // each great-circle arc finely and compare (a loose bound would pass the
  // test above but slow the rejection samplers down).
  for (int level : {1, 3, 5}) {
    for (const auto& t : test::regularLeaves(level)) {
      if (t.contains(glm::dvec3(0, 0, 1))) continue;
      double walked = -1.0;
      const glm::dvec3 v[3] = {t.a, t.b, t.c};
      for (int e = 0; e < 3; ++e)
        for (int k = 0; k <= 4000; ++k) {
          const double f = k / 4000.0;
          walked = std::max(walked, glm::normalize((1 - f) * v[e] + f * v[(e + 1) % 3]).z);
        }
      ASSERT_GE(t.maxCosine(), walked - 1e-15);
      ASSERT_LE(t.maxCosine(), walked + 1e-6);
    }
  }
}

namespace {
// Fraction of samples falling in each child must match the density: Omega
// ratios for uniform sampling, Phi ratios for cosine sampling (6 sigma).
void checkDensity(const SphericalTriangle& t, bool cosine) {
  const TriangleSampler sampler(t);
  const Philox4x32 gen(cosine ? 7 : 8);
  const auto kids = t.children();
  const int n = 40000;
  int in[4] = {0, 0, 0, 0};
  for (int i = 0; i < n; ++i) {
    const auto u = RayRandom(gen, {3, 4, static_cast<uint64_t>(i)}).uniforms(1);
    const glm::dvec3 d =
        cosine ? sampler.sampleCosine(u[0], u[1]) : sampler.sampleUniform(u[0], u[1]);
    ASSERT_NEAR(glm::length(d), 1.0, 1e-12);
    ASSERT_TRUE(t.contains(d));
    for (int k = 0; k < 4; ++k)
      if (kids[k].contains(d)) {
        ++in[k];
        break;
      }
  }
  const double total = cosine ? t.projectedSolidAngle() : t.solidAngle();
  for (int k = 0; k < 4; ++k) {
    const double p = (cosine ? kids[k].projectedSolidAngle() : kids[k].solidAngle()) / total;
    EXPECT_NEAR(double(in[k]) / n, p, 6 * std::sqrt(p * (1 - p) / n))
        << k << (cosine ? " cos" : " uni");
  }
}
}  // namespace

TEST(SphericalTriangle, SamplingMatchesItsDensity) {
  const auto level3 = test::regularLeaves(3);
  // An initial triangle, one at the pole, one at the horizon.
  const SphericalTriangle cases[] = {initialHemisphere()[1], level3[0], level3[level3.size() / 2],
                                     level3.back()};
  for (const auto& t : cases) {
    checkDensity(t, false);
    checkDensity(t, true);
  }
}

TEST(CentroidTree, CountsEqualBruteForce) {
  const Philox4x32 gen(33);
  std::vector<glm::dvec3> pts;
  std::vector<uint32_t> ids;
  for (uint32_t i = 0; i < 3000; ++i) {
    const auto u = RayRandom(gen, {9, 0, i}).uniforms(0);
    pts.emplace_back(4 * u[0] - 2, 4 * u[1] - 2, 4 * u[2] - 2);
    ids.push_back(i);
  }
  const CentroidTree tree(pts, ids);
  const glm::dvec3 apex(0.1, -0.2, 0.05);
  for (const auto& t : test::regularLeaves(3)) {
    // Rotate the hemisphere so that the pyramids point every way.
    const Frame f(glm::normalize(glm::dvec3(0.3, -0.5, 0.8)));
    const glm::dvec3 a = f.toWorld(t.a), b = f.toWorld(t.b), c = f.toWorld(t.c);
    uint32_t brute = 0;
    for (const auto& p : pts) {
      const glm::dvec3 d = p - apex;
      brute += glm::dot(d, glm::cross(a, b)) >= 0 && glm::dot(d, glm::cross(b, c)) >= 0 &&
               glm::dot(d, glm::cross(c, a)) >= 0;
    }
    ASSERT_EQ(tree.countInPyramid(apex, a, b, c, UINT32_MAX), brute);
  }
}

namespace {
// Total length of a triangle's edges that are not on the horizon.
double innerEdgeLength(const SphericalTriangle& t) {
  const glm::dvec3 v[3] = {t.a, t.b, t.c};
  double sum = 0.0;
  for (int e = 0; e < 3; ++e) {
    const glm::dvec3 &u = v[e], &w = v[(e + 1) % 3];
    if (std::abs(u.z) < 1e-12 && std::abs(w.z) < 1e-12) continue;
    sum += std::atan2(glm::length(glm::cross(u, w)), glm::dot(u, w));
  }
  return sum;
}

void checkNeighbours(const std::vector<SphericalTriangle>& tris) {
  const auto nb = findEdgeNeighbours(tris);
  for (uint32_t i = 0; i < tris.size(); ++i) {
    double covered = 0.0;
    for (const auto& n : nb[i]) {
      covered += n.overlap;
      // Symmetric: i is among n's neighbours with the same overlap.
      const auto& back = nb[n.leaf];
      const bool found = std::any_of(back.begin(), back.end(), [&](const Neighbour& m) {
        return m.leaf == i && std::abs(m.overlap - n.overlap) < 1e-12;
      });
      ASSERT_TRUE(found) << i << " -> " << n.leaf;
    }
    // Complete: every non-horizon edge is shared along its whole length
    // (a vertex-only contact would add a spurious sliver to the sum).
    ASSERT_NEAR(covered, innerEdgeLength(tris[i]), 1e-12) << i;
  }
}
}  // namespace

TEST(Neighbours, RegularSubdivisionsAreSymmetricAndComplete) {
  for (int level = 0; level <= 4; ++level) checkNeighbours(test::regularLeaves(level));
  // Level 0: each initial triangle has its two neighbours across the pole edges.
  const auto nb = findEdgeNeighbours(test::regularLeaves(0));
  for (const auto& n : nb) EXPECT_EQ(n.size(), 2u);
}

TEST(Neighbours, AcrossLevelsAndInitialTriangles) {
  for (uint32_t trial = 0; trial < 10; ++trial) {
    // Adaptive: a pseudo-random subset split, down to level 8 (deep levels
    // near the pole have nearly parallel great circles meeting at vertices).
    const Philox4x32 gen(44 + trial);
    std::vector<SphericalTriangle> leaves;
    uint32_t counter = 0;
    std::function<void(const SphericalTriangle&, int)> go = [&](const SphericalTriangle& t, int l) {
      if (l < 8 && toUnit(gen({counter++, 1, 0, 0})[0]) < 0.45) {
        for (const auto& c : t.children()) go(c, l + 1);
      } else {
        leaves.push_back(t);
      }
    };
    for (const auto& t : initialHemisphere()) go(t, 0);
    ASSERT_GT(leaves.size(), 30u);
    checkNeighbours(leaves);
  }
}
