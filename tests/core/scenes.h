// Scenes with known answers for the core tests (shared/docs/verification.md).
#pragma once

#include <cmath>
#include <functional>
#include <glm/geometric.hpp>
#include <vector>

#include "hemirad/sampling.h"
#include "hemirad/scene.h"
#include "hemirad/solver.h"
#include "hemirad/spherical_triangle.h"

namespace hemirad::test {

/// Adds the quad p0 p1 p2 p3 (counter-clockwise seen from its normal side)
/// subdivided m x m, one patch per sub-quad (two triangles).
inline void addQuad(SceneDescription& d, glm::dvec3 p0, glm::dvec3 p1, glm::dvec3 p2, glm::dvec3 p3,
                    int m, glm::dvec3 rho, glm::dvec3 emission, int64_t surface = 0) {
  auto at = [&](double s, double t) {
    return (1 - s) * (1 - t) * p0 + s * (1 - t) * p1 + s * t * p2 + (1 - s) * t * p3;
  };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      const uint32_t base = static_cast<uint32_t>(d.points.size());
      const double s0 = double(i) / m, s1 = double(i + 1) / m, t0 = double(j) / m,
                   t1 = double(j + 1) / m;
      d.points.push_back(at(s0, t0));
      d.points.push_back(at(s1, t0));
      d.points.push_back(at(s1, t1));
      d.points.push_back(at(s0, t1));
      const uint32_t patch = static_cast<uint32_t>(d.reflectance.size());
      d.triangles.push_back({base, base + 1, base + 2});
      d.triangles.push_back({base, base + 2, base + 3});
      d.trianglePatch.push_back(patch);
      d.trianglePatch.push_back(patch);
      d.reflectance.push_back(rho);
      d.emission.push_back(emission);
      d.surfaceId.push_back(surface);
    }
}

/// Flips every triangle whose normal points away from `inside`.
inline void orientTowards(SceneDescription& d, glm::dvec3 inside) {
  for (auto& t : d.triangles) {
    const glm::dvec3 a = d.points[t[0]], b = d.points[t[1]], c = d.points[t[2]];
    if (glm::dot(glm::cross(b - a, c - a), inside - a) < 0) std::swap(t[1], t[2]);
  }
}

/// Closed unit cube, normals inward, every face m x m patches.
inline SceneDescription furnace(int m, double rho, double emission) {
  SceneDescription d;
  const glm::dvec3 r(rho), e(emission);
  using V = glm::dvec3;
  addQuad(d, V(0, 0, 0), V(1, 0, 0), V(1, 1, 0), V(0, 1, 0), m, r, e, 0);  // z=0
  addQuad(d, V(0, 0, 1), V(1, 0, 1), V(1, 1, 1), V(0, 1, 1), m, r, e, 1);  // z=1
  addQuad(d, V(0, 0, 0), V(1, 0, 0), V(1, 0, 1), V(0, 0, 1), m, r, e, 2);  // y=0
  addQuad(d, V(0, 1, 0), V(0, 1, 1), V(1, 1, 1), V(1, 1, 0), m, r, e, 3);  // y=1
  addQuad(d, V(0, 0, 0), V(0, 0, 1), V(0, 1, 1), V(0, 1, 0), m, r, e, 4);  // x=0
  addQuad(d, V(1, 0, 0), V(1, 1, 0), V(1, 1, 1), V(1, 0, 1), m, r, e, 5);  // x=1
  orientTowards(d, V(0.5));
  return d;
}

/// Unit square emitter at z=0 facing +z and a unit square receiver at z=c
/// facing -z, reflectance 0: the receiver's irradiance is F_12.
inline SceneDescription parallelSquares(double c) {
  SceneDescription d;
  using V = glm::dvec3;
  addQuad(d, V(0, 0, 0), V(1, 0, 0), V(1, 1, 0), V(0, 1, 0), 1, V(0), V(1), 0);
  addQuad(d, V(0, 0, c), V(0, 1, c), V(1, 1, c), V(1, 0, c), 1, V(0), V(0), 1);
  return d;
}

/// Unit square emitter in z=0 facing +z, unit square receiver in y=0 facing
/// +y, sharing the edge y=z=0.
inline SceneDescription perpendicularSquares() {
  SceneDescription d;
  using V = glm::dvec3;
  addQuad(d, V(0, 0, 0), V(1, 0, 0), V(1, 1, 0), V(0, 1, 0), 1, V(0), V(1), 0);
  addQuad(d, V(0, 0, 0), V(0, 0, 1), V(1, 0, 1), V(1, 0, 0), 1, V(0), V(0), 1);
  return d;
}

/// Parallel rectangles a x b at distance c (verification.md).
inline double parallelRectanglesF(double a, double b, double c) {
  const double X = a / c, Y = b / c;
  const double x2 = X * X, y2 = Y * Y;
  return 2.0 / (kPi * X * Y) *
         (std::log(std::sqrt((1 + x2) * (1 + y2) / (1 + x2 + y2))) +
          X * std::sqrt(1 + y2) * std::atan(X / std::sqrt(1 + y2)) +
          Y * std::sqrt(1 + x2) * std::atan(Y / std::sqrt(1 + x2)) - X * std::atan(X) -
          Y * std::atan(Y));
}

/// Sphere of radius 1 as a UV mesh with `rings` x `segments` quads (triangles
/// at the poles), normals inward. Patches with z > capZ emit `emission`.
inline SceneDescription sphereInterior(int rings, int segments, double rho, double capZ,
                                       double emission) {
  SceneDescription d;
  auto vertex = [&](int ring, int seg) {
    const double theta = kPi * ring / rings, phi = 2 * kPi * seg / segments;
    return glm::dvec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                      std::cos(theta));
  };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const glm::dvec3 a = vertex(r, s), b = vertex(r + 1, s), c = vertex(r + 1, s + 1),
                       e = vertex(r, s + 1);
      const uint32_t patch = static_cast<uint32_t>(d.reflectance.size());
      const uint32_t base = static_cast<uint32_t>(d.points.size());
      d.points.insert(d.points.end(), {a, b, c, e});
      // Inward: order so that the normal points to the centre.
      auto add = [&](uint32_t i, uint32_t j, uint32_t k) {
        const glm::dvec3 n = glm::cross(d.points[j] - d.points[i], d.points[k] - d.points[i]);
        if (glm::length(n) < 1e-12) return;
        if (glm::dot(n, d.points[i]) > 0) std::swap(j, k);
        d.triangles.push_back({i, j, k});
        d.trianglePatch.push_back(patch);
      };
      add(base, base + 1, base + 2);
      add(base, base + 2, base + 3);
      const glm::dvec3 centre = 0.25 * (a + b + c + e);
      d.reflectance.push_back(glm::dvec3(rho));
      d.emission.push_back(glm::dvec3(centre.z > capZ ? emission : 0.0));
    }
  return d;
}

/// How a solve of sphereInterior compares with B_i = E_i + rho Ebar/(1 - rho):
/// area-weighted relative RMSE and RMS standard error (red channel), and the
/// area-weighted mean radiosity against its exact value Ebar / (1 - rho).
struct SphereComparison {
  double rmse, se, meanB, exactMean;
};
inline SphereComparison compareWithSphere(const Scene& scene, const SolverResult& r, double rho) {
  double area = 0.0, emitted = 0.0;
  for (const auto& p : scene.patches()) {
    area += p.area;
    emitted += p.area * p.emission.x;
  }
  const double ebar = emitted / area;
  double err2 = 0.0, se2 = 0.0, meanB = 0.0;
  for (uint32_t i = 0; i < scene.patchCount(); ++i) {
    const double exact = scene.patch(i).emission.x + rho * ebar / (1 - rho);
    err2 += scene.patch(i).area * std::pow((r.radiosity[i].x - exact) / exact, 2);
    se2 += scene.patch(i).area * std::pow(r.radiosityStdError[i].x / exact, 2);
    meanB += scene.patch(i).area * r.radiosity[i].x / area;
  }
  return {std::sqrt(err2 / area), std::sqrt(se2 / area), meanB, ebar / (1 - rho)};
}

/// An open box (no top) with varied materials, two emitters on one wall and a
/// small plate facing the floor's far side: rays escape, hit back faces and
/// bleed colour, and the hemisphere strategies find structure to subdivide.
inline SceneDescription openBox() {
  using V = glm::dvec3;
  SceneDescription d;
  const int m = 3;
  addQuad(d, V(0, 0, 0), V(1, 0, 0), V(1, 1, 0), V(0, 1, 0), m, V(0.6), V(0), 0);  // floor
  addQuad(d, V(0, 0, 0), V(1, 0, 0), V(1, 0, 1), V(0, 0, 1), m, V(0.7, 0.2, 0.2), V(0), 1);
  addQuad(d, V(0, 1, 0), V(0, 1, 1), V(1, 1, 1), V(1, 1, 0), m, V(0.2, 0.7, 0.2), V(0), 2);
  addQuad(d, V(0, 0, 0), V(0, 0, 1), V(0, 1, 1), V(0, 1, 0), m, V(0.5), V(0), 3);
  addQuad(d, V(1, 0, 0), V(1, 1, 0), V(1, 1, 1), V(1, 0, 1), m, V(0.4), V(0), 4);
  orientTowards(d, V(0.5, 0.5, 0.5));
  addQuad(d, V(0.3, 0.3, 0.5), V(0.7, 0.3, 0.5), V(0.7, 0.7, 0.5), V(0.3, 0.7, 0.5), 1, V(0.5),
          V(0), 5);  // faces +z: its back faces the floor
  d.emission[3 * m * m + 4] = V(20.0, 15.0, 10.0);
  d.emission[3 * m * m + 1] = V(5.0);
  return d;
}

/// Every spherical triangle of the regular subdivision at `level` (4^(level+1)).
inline std::vector<SphericalTriangle> regularLeaves(int level) {
  std::vector<SphericalTriangle> out;
  std::function<void(const SphericalTriangle&, int)> go = [&](const SphericalTriangle& t, int l) {
    if (l == level) return out.push_back(t);
    for (const auto& c : t.children()) go(c, l + 1);
  };
  for (const auto& t : initialHemisphere()) go(t, 0);
  return out;
}

/// Solver options of the baseline the analytic tests were derived for:
/// pseudo-random points and pure shooting (whatever the defaults are).
inline SolverOptions baselineOptions() {
  SolverOptions o;
  o.points = PointSetKind::PseudoRandom;
  o.estimator = EstimatorKind::Shooting;
  o.directLight = false;
  o.controlVariate = false;
  return o;
}

}  // namespace hemirad::test
