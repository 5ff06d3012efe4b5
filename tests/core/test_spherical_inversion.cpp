// TriangleSampler::sampleCosine(u1, u2), the direct inversion: its density
// is exactly cos / Phi, every sample lies inside, and the map is monotone and
// continuous in each coordinate (so stratified (u1, u2) stay stratified).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <glm/geometric.hpp>
#include <limits>
#include <vector>

#include "hemirad/rng.h"
#include "hemirad/sampling.h"
#include "hemirad/spherical_triangle.h"
#include "scenes.h"

using namespace hemirad;

namespace {

SphericalTriangle descend(SphericalTriangle t, int which, int levels) {
  for (int k = 0; k < levels; ++k) t = t.children()[(which + k) % 4];
  return t;
}

double unit(const Philox4x32& gen, uint32_t a, uint32_t b, int word = 0) {
  return toUnit(gen({a, b, 17, 29})[word]);
}

// A pseudo-random triangle of about `size` radians, counter-clockwise; its
// centre at least 2 size above the horizon, or its first edge on it.
SphericalTriangle randomSmall(const Philox4x32& gen, uint32_t k, double size, bool onHorizon) {
  const double azimuth = 2 * kPi * unit(gen, k, 0);
  const double z = onHorizon ? 0.0 : 2 * size + (1 - 2 * size) * unit(gen, k, 1);
  const glm::dvec3 c(std::sqrt(1 - z * z) * std::cos(azimuth),
                     std::sqrt(1 - z * z) * std::sin(azimuth), z);
  const Frame f(c);
  glm::dvec3 v[3];
  for (int i = 0; i < 3; ++i) {
    const double a = 2 * kPi * (i + 0.6 * unit(gen, k, 2 + i)) / 3;
    v[i] = glm::normalize(c + size * (std::cos(a) * f.t + std::sin(a) * f.b));
  }
  if (onHorizon) {  // two vertices on the horizon, the third above
    const glm::dvec3 side = glm::normalize(glm::cross(glm::dvec3(0, 0, 1), c));
    v[0] = glm::normalize(c - size * side), v[1] = glm::normalize(c + size * side);
    v[2] = glm::normalize(c + glm::dvec3(0, 0, size * (0.5 + unit(gen, k, 5))));
  }
  if (glm::dot(v[0], glm::cross(v[1], v[2])) < 0) std::swap(v[1], v[2]);
  return {v[0], v[1], v[2]};
}

// The one of `tris` that reaches least high: a thin triangle on the horizon.
SphericalTriangle lowest(const std::vector<SphericalTriangle>& tris) {
  return *std::min_element(tris.begin(), tris.end(), [](const auto& x, const auto& y) {
    return x.maxCosine() < y.maxCosine();
  });
}

// The four initial triangles; at levels 1..6 one at the pole, one on the
// horizon and three more; three at level 8; small random ones.
std::vector<SphericalTriangle> cases() {
  const auto init = initialHemisphere();
  std::vector<SphericalTriangle> out(init.begin(), init.end());
  for (int l = 1; l <= 6; ++l) {
    const auto tris = test::regularLeaves(l);
    for (size_t k : {size_t{0}, tris.size() / 3 + 1, tris.size() / 2, tris.size() - 1})
      out.push_back(tris[k]);
    out.push_back(lowest(tris));
  }
  for (int which : {0, 1, 2}) out.push_back(descend(init[which], which, 8));
  const Philox4x32 gen(41);
  for (uint32_t k = 0; k < 6; ++k) out.push_back(randomSmall(gen, k, 1e-3 * (1 + 3 * k), k >= 4));
  return out;
}

// Int (w.v)^2 dOmega by the divergence theorem on the sphere: with
// phi = w.v, div(phi grad phi) = |v|^2 - 3 phi^2, so 3 Int phi^2 =
// |v|^2 Omega + sum_e (v.g_e) Int_e phi ds, g_e the inward unit normal.
double squareMoment(const SphericalTriangle& t, const glm::dvec3& v) {
  const glm::dvec3 p[3] = {t.a, t.b, t.c};
  double sum = glm::dot(v, v) * t.solidAngle();
  for (int e = 0; e < 3; ++e) {
    const glm::dvec3 &a = p[e], &b = p[(e + 1) % 3];
    const double len = std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
    const glm::dvec3 g = glm::normalize(glm::cross(a, b)), tangent = glm::cross(g, a);
    sum += glm::dot(v, g) *
           (glm::dot(a, v) * std::sin(len) + glm::dot(tangent, v) * (1 - std::cos(len)));
  }
  return sum / 3;
}

// Int z (w.v) dOmega, by polarisation.
double cosineMoment(const SphericalTriangle& t, const glm::dvec3& v) {
  const glm::dvec3 z(0, 0, 1);
  return (squareMoment(t, z + v) - squareMoment(t, z - v)) / 4;
}

// Int w dOmega = (1/2) sum_e theta_e g_e (the vector form of Lambert's).
glm::dvec3 firstMoment(const SphericalTriangle& t) {
  const glm::dvec3 p[3] = {t.a, t.b, t.c};
  glm::dvec3 sum(0.0);
  for (int e = 0; e < 3; ++e) {
    const glm::dvec3 &a = p[e], &b = p[(e + 1) % 3];
    sum += 0.5 * std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) *
           glm::normalize(glm::cross(a, b));
  }
  return sum;
}

double diameter(const SphericalTriangle& t) {
  return std::max({glm::length(t.a - t.b), glm::length(t.b - t.c), glm::length(t.c - t.a)});
}

bool containsPole(const SphericalTriangle& t) { return t.contains(glm::dvec3(0, 0, 1)); }

// Distance (radians, small) from d to the nearest edge's great circle.
double toBoundary(const SphericalTriangle& t, const glm::dvec3& d) {
  return std::min({std::abs(glm::dot(d, glm::normalize(glm::cross(t.a, t.b)))),
                   std::abs(glm::dot(d, glm::normalize(glm::cross(t.b, t.c)))),
                   std::abs(glm::dot(d, glm::normalize(glm::cross(t.c, t.a))))});
}

void expectValid(const SphericalTriangle& t, const glm::dvec3& d, const char* what, double u1,
                 double u2) {
  ASSERT_TRUE(std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.z)) << what << u1;
  ASSERT_NEAR(glm::length(d), 1.0, 1e-14) << what << " u1 " << u1 << " u2 " << u2;
  ASSERT_GE(d.z, 0.0) << what << " u1 " << u1 << " u2 " << u2;
  ASSERT_TRUE(t.contains(d)) << what << " u1 " << u1 << " u2 " << u2;
}

}  // namespace

TEST(SphericalInversion, MomentReferencesSumOverTheHemisphere) {
  // The references below, checked on the whole hemisphere at two levels:
  // Int z^2 = 2 pi / 3, Int z x = 0, Int w = (0, 0, pi).
  for (int level : {0, 3}) {
    double zz = 0.0, zx = 0.0;
    glm::dvec3 w(0.0);
    for (const auto& t : test::regularLeaves(level)) {
      zz += cosineMoment(t, glm::dvec3(0, 0, 1));
      zx += cosineMoment(t, glm::dvec3(1, 0, 0));
      w += firstMoment(t);
    }
    EXPECT_NEAR(zz, 2 * kPi / 3, 1e-12);
    EXPECT_NEAR(zx, 0.0, 1e-12);
    EXPECT_NEAR(glm::length(w - glm::dvec3(0, 0, kPi)), 0.0, 1e-12);
  }
}

TEST(SphericalInversion, SubTrianglesGetTheirProjectedSolidAngle) {
  // Jittered (u1, u2) on a 128 x 128 grid; the counts in the 16 cells two
  // levels down have at most the multinomial variance n p (1 - p)
  // (stratification does not increase it), so the chi-square sum over the
  // cells has mean <= 15 and sd <= sqrt(30); a correct sampler exceeds
  // 15 + 12 sqrt(30) ~ 81 with probability ~1e-11 (chi-square, 15 dof).
  const Philox4x32 gen(7);
  const int n = 128;
  uint32_t id = 0;
  for (const auto& t : cases()) {
    const TriangleSampler sampler(t);
    std::vector<SphericalTriangle> cells;
    for (const auto& c : t.children())
      for (const auto& g : c.children()) cells.push_back(g);
    std::vector<double> count(cells.size(), 0.0);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const auto w = gen({static_cast<uint32_t>(i), static_cast<uint32_t>(j), id, 3});
        const glm::dvec3 d = sampler.sampleCosine((i + toUnit(w[0])) / n, (j + toUnit(w[1])) / n);
        for (size_t k = 0; k < cells.size(); ++k)
          if (cells[k].contains(d)) {
            ++count[k];
            break;
          }
      }
    double chi2 = 0.0, phi = 0.0;
    for (const auto& c : cells) phi += c.projectedSolidAngle();
    for (size_t k = 0; k < cells.size(); ++k) {
      const double expected = double(n) * n * cells[k].projectedSolidAngle() / phi;
      chi2 += (count[k] - expected) * (count[k] - expected) / expected;
    }
    EXPECT_LT(chi2, 15 + 12 * std::sqrt(30.0)) << "case " << id;
    ++id;
  }
}

TEST(SphericalInversion, GridIntegralsConvergeToTheExactMoments) {
  // Midpoints of a 512 x 512 grid: the mean of f Phi / cos is a quadrature
  // of Int f, exact in the limit only if the density is exactly cos / Phi.
  // f = cos (w.v): the mean of w.v against Int z (w.v) / Phi, to 1e-4 of the
  // triangle's size, so that small triangles, where cos hardly varies, are
  // held to the same standard: 1e-4, or 2.5e-4 on the horizon, where
  // triangles with a near-meridian edge have a boundary layer in u1 that
  // the grid resolves only from N ~ 2000 (the worst here, a level-6 one,
  // is at 1.6e-4). Off the horizon (1 / cos bounded) also f = 1 (Omega)
  // and f = w (the first moment), to 1e-4.
  const int n = 512;
  const glm::dvec3 axes[] = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0.6, -0.48, 0.64}};
  int id = 0;
  for (const auto& t : cases()) {
    const TriangleSampler sampler(t);
    const double phi = t.projectedSolidAngle(), size = std::sqrt(t.solidAngle());
    const bool offHorizon = std::min({t.a.z, t.b.z, t.c.z}) >= 0.05;
    glm::dvec3 mean(0.0), overCos(0.0);
    double omega = 0.0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const glm::dvec3 d = sampler.sampleCosine((i + 0.5) / n, (j + 0.5) / n);
        mean += d;
        if (offHorizon) omega += phi / d.z, overCos += phi / d.z * d;
      }
    const double count = double(n) * n;
    const double tol = (offHorizon ? 1e-4 : 2.5e-4) * size;
    for (const auto& v : axes)
      EXPECT_NEAR(glm::dot(mean, v) / count, cosineMoment(t, v) / phi, tol) << "case " << id;
    if (offHorizon) {
      EXPECT_NEAR(omega / count, t.solidAngle(), 1e-4 * t.solidAngle()) << "case " << id;
      EXPECT_LT(glm::length(overCos / count - firstMoment(t)), 1e-4 * t.solidAngle() * size) << id;
    }
    ++id;
  }
}

TEST(SphericalInversion, SamplesAreUnitAboveTheHorizonAndInside) {
  const Philox4x32 gen(9);
  uint32_t id = 0;
  for (const auto& t : cases()) {
    const TriangleSampler sampler(t);
    for (uint32_t i = 0; i < 4000; ++i) {
      const auto w = gen({i, id, 5, 5});
      double u1 = toUnit(w[0]), u2 = toUnit(w[1]);
      if (i % 4 == 1) u1 = std::pow(u1, 6);  // crowd the corners too
      if (i % 4 == 2) u1 = 1 - std::pow(u1, 6);
      expectValid(t, sampler.sampleCosine(u1, u2), "random", u1, u2);
    }
    ++id;
  }
}

TEST(SphericalInversion, MonotoneInEachCoordinate) {
  // u1 sweeps the meridians in azimuth order, u2 moves away from the pole.
  for (const auto& t : cases()) {
    const TriangleSampler sampler(t);
    for (double u2 : {0.1, 0.5, 0.9}) {
      glm::dvec3 prev = sampler.sampleCosine(0.0, u2);
      for (int k = 1; k <= 1024; ++k) {
        const glm::dvec3 d = sampler.sampleCosine(k / 1024.0 - (k == 1024 ? 1e-16 : 0.0), u2);
        ASSERT_GE(prev.x * d.y - prev.y * d.x, -1e-15) << "azimuth turned back at u1 " << k;
        prev = d;
      }
    }
    for (double u1 : {0.05, 0.3, 0.7, 0.95}) {
      glm::dvec3 prev = sampler.sampleCosine(u1, 0.0);
      for (int k = 1; k < 1024; ++k) {
        const glm::dvec3 d = sampler.sampleCosine(u1, k / 1024.0);
        ASSERT_LE(d.z, prev.z + 1e-15) << "moved towards the pole at u2 " << k;
        prev = d;
      }
    }
  }
}

TEST(SphericalInversion, ContinuousOnAFineGrid) {
  // Over a 256 x 256 grid the steps between neighbours are O(1/256) of the
  // diameter on average. A few are large: at the corners the map has sqrt
  // (cube-root at a horizon corner) onsets, and a near-meridian edge is
  // swept within a sliver of u1. Each such step is bisected 48 times,
  // following the larger half: a jump that survives is a discontinuity.
  const int n = 256;
  for (const auto& t : cases()) {
    const TriangleSampler sampler(t);
    const double diam = diameter(t);
    auto at = [&](const glm::dvec2& u) { return sampler.sampleCosine(u.x, u.y); };
    std::vector<glm::dvec3> grid;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) grid.push_back(at(glm::dvec2(i, j) / double(n)));
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j + 1 < n; ++j)
        for (int dir = 0; dir < 2; ++dir) {  // a step in u2, then one in u1
          const int ka = dir ? j * n + i : i * n + j, kb = dir ? ka + n : ka + 1;
          const double jump = glm::length(grid[ka] - grid[kb]);
          sum += jump;
          if (jump < 0.02 * diam) continue;
          glm::dvec2 a(ka / n, ka % n), b(kb / n, kb % n);
          a /= double(n), b /= double(n);
          glm::dvec3 da = grid[ka], db = grid[kb];
          for (int k = 0; k < 48; ++k) {
            const glm::dvec2 m = 0.5 * (a + b);
            const glm::dvec3 dm = at(m);
            if (glm::length(da - dm) >= glm::length(dm - db)) {
              b = m, db = dm;
            } else {
              a = m, da = dm;
            }
          }
          ASSERT_LT(glm::length(da - db), 1e-4 * diam) << "a jump at " << i << "," << j;
        }
    EXPECT_LT(sum / (2.0 * n * (n - 1)), 2.0 * diam / n);
  }
}

TEST(SphericalInversion, CornerCasesOfU) {
  const double top = std::nextafter(1.0, 0.0), tiny = 1e-300;
  const double us[] = {0.0, tiny, 1.0 / 4294967296.0, 0.5, toUnit(0xFFFFFFFFu), top, 1.0};
  for (const auto& t : cases()) {
    const TriangleSampler sampler(t);
    for (double u1 : us)
      for (double u2 : us) expectValid(t, sampler.sampleCosine(u1, u2), "corner", u1, u2);
    // u1 = 0 and u2 = 0, 1 are on the boundary (u2 = 0 is the pole when it
    // is inside), and the open ends approach them.
    const double diam = diameter(t), tol = 1e-12 * diam;
    for (double u : {0.0, 0.37, top}) {
      if (!containsPole(t)) {
        EXPECT_LT(toBoundary(t, sampler.sampleCosine(0.0, u)), tol);
        EXPECT_LT(toBoundary(t, sampler.sampleCosine(u, 0.0)), tol);
      } else {
        EXPECT_LT(glm::length(sampler.sampleCosine(u, 0.0) - glm::dvec3(0, 0, 1)), 1e-15);
      }
      EXPECT_LT(toBoundary(t, sampler.sampleCosine(u, 1.0)), tol);
      const glm::dvec3 low = sampler.sampleCosine(0.0, u), high = sampler.sampleCosine(1.0, u);
      EXPECT_LT(glm::length(sampler.sampleCosine(1e-16, u) - low), 1e-3 * diam);
      EXPECT_LT(glm::length(sampler.sampleCosine(top, u) - high), 1e-3 * diam);
      EXPECT_LT(glm::length(sampler.sampleCosine(u, 1e-16) - sampler.sampleCosine(u, 0.0)),
                1e-3 * diam);
      EXPECT_LT(glm::length(sampler.sampleCosine(u, top) - sampler.sampleCosine(u, 1.0)),
                1e-3 * diam);
    }
  }
}

TEST(SphericalInversion, DegenerateTrianglesGiveAFiniteDirection) {
  // No projected solid angle: the centroid direction (documented), finite.
  const glm::dvec3 e0(1, 0, 0), e1(0, 1, 0), e2 = glm::normalize(glm::dvec3(-1, 1, 0));
  const SphericalTriangle flat{e0, e1, e2}, point{e0, e0, e0}, sliver{e0, e1, e1};
  for (const auto& t : {flat, point, sliver}) {
    const glm::dvec3 d = TriangleSampler(t).sampleCosine(0.3, 0.6);
    EXPECT_TRUE(std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.z));
    EXPECT_NEAR(glm::length(d), 1.0, 1e-14);
    EXPECT_GE(d.z, 0.0);
  }
}
