#include "hemirad/spherical_triangle.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "hemirad/rng.h"
#include "hemirad/sampling.h"

namespace hemirad {
namespace {

double angleBetween(const glm::dvec3& u, const glm::dvec3& v) {
  return std::atan2(glm::length(glm::cross(u, v)), glm::dot(u, v));
}

// The component of v orthogonal to the unit vector a, normalised.
glm::dvec3 tangentTowards(const glm::dvec3& a, const glm::dvec3& v) {
  return glm::normalize(v - glm::dot(v, a) * a);
}

// Largest dot(axis, d) over a spherical triangle, for many axes: per edge
// (u, v) the unit normal n of its great circle and the two tangent planes
// that bound the arc, computed once. For a unit axis the circle's highest
// point along it is p = (axis - (axis.n) n) / sqrt(1 - (axis.n)^2), at height
// sqrt(1 - (axis.n)^2); it lies on the arc when it is on the inner side of
// u and of v, i.e. (u x p).n >= 0 and (p x v).n >= 0, which are
// axis.(n x u) >= 0 and axis.(v x n) >= 0 (the n-component drops out).
// Otherwise the edge's highest point is an end.
class Extent {
 public:
  explicit Extent(const SphericalTriangle& t) : t_(t) {
    const glm::dvec3 v[3] = {t.a, t.b, t.c};
    for (int e = 0; e < 3; ++e) {
      const glm::dvec3& p = v[e];
      const glm::dvec3& q = v[(e + 1) % 3];
      const glm::dvec3 m = glm::cross(p, q);
      const double len = glm::length(m);
      arc_[e] = len >= 1e-300;
      if (!arc_[e]) continue;
      n_[e] = m / len;
      fromStart_[e] = glm::cross(n_[e], p);
      toEnd_[e] = glm::cross(q, n_[e]);
    }
  }
  double max(const glm::dvec3& axis) const {
    if (t_.contains(axis)) return 1.0;
    double best = std::max({glm::dot(t_.a, axis), glm::dot(t_.b, axis), glm::dot(t_.c, axis)});
    for (int e = 0; e < 3; ++e) {
      if (!arc_[e] || glm::dot(axis, fromStart_[e]) < 0.0 || glm::dot(axis, toEnd_[e]) < 0.0)
        continue;
      const double s = glm::dot(axis, n_[e]);
      best = std::max(best, std::sqrt(std::max(0.0, 1.0 - s * s)));
    }
    // A bound, so a rounding below the true extent must not cut a sliver.
    return std::min(1.0, best + 1e-12);
  }

 private:
  const SphericalTriangle& t_;
  glm::dvec3 n_[3], fromStart_[3], toEnd_[3];
  bool arc_[3];
};

}  // namespace

double SphericalTriangle::solidAngle() const {
  const double det = std::abs(glm::dot(a, glm::cross(b, c)));
  const double den = 1.0 + glm::dot(a, b) + glm::dot(b, c) + glm::dot(c, a);
  return 2.0 * std::atan2(det, den);
}

double SphericalTriangle::projectedSolidAngle() const {
  // Lambert: Int cos dOmega = (1/2) sum_e theta_e (n . g_e); with the
  // vertices counter-clockwise from outside, g_e = normalize(v_i x v_i+1).
  const glm::dvec3 v[3] = {a, b, c};
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    const glm::dvec3& p = v[i];
    const glm::dvec3& q = v[(i + 1) % 3];
    const glm::dvec3 g = glm::cross(p, q);
    const double len = glm::length(g);
    if (len < 1e-300) continue;
    sum += angleBetween(p, q) * (g.z / len);
  }
  return std::max(0.0, 0.5 * sum);
}

bool SphericalTriangle::contains(const glm::dvec3& d) const {
  // Inside: on the inner side of the three great circles; a tiny negative
  // tolerance keeps directions on a shared edge inside both triangles.
  const double eps = -1e-12;
  return glm::dot(d, glm::cross(a, b)) >= eps && glm::dot(d, glm::cross(b, c)) >= eps &&
         glm::dot(d, glm::cross(c, a)) >= eps;
}

double SphericalTriangle::maxCosine() const { return Extent(*this).max(glm::dvec3(0, 0, 1)); }

glm::dvec3 SphericalTriangle::sampleUniform(double u1, double u2) const {
  return TriangleSampler(*this).sampleUniform(u1, u2);
}

glm::dvec3 SphericalTriangle::sampleCosine(const RayRandom& rnd, uint32_t firstDraw,
                                           uint32_t maxDraws) const {
  return TriangleSampler(*this).sampleCosine(rnd, firstDraw, maxDraws);
}

TriangleSampler::TriangleSampler(const SphericalTriangle& t, Method method)
    : t_(t),
      towardsC_(tangentTowards(t.a, t.c)),
      edge_{glm::cross(t.a, t.b), glm::cross(t.b, t.c), glm::cross(t.c, t.a)},
      area_(t.solidAngle()),
      alpha_(angleBetween(tangentTowards(t.a, t.b), towardsC_)),
      cosAlpha_(std::cos(alpha_)),
      sinAlpha_(std::sin(alpha_)),
      cosAB_(glm::dot(t.a, t.b)),
      maxCos_(0.0) {
  const Extent extent(t);
  maxCos_ = extent.max(glm::dvec3(0, 0, 1));
  x0_ = -extent.max(glm::dvec3(-1, 0, 0));
  y0_ = -extent.max(glm::dvec3(0, -1, 0));
  dx_ = extent.max(glm::dvec3(1, 0, 0)) - x0_;
  dy_ = extent.max(glm::dvec3(0, 1, 0)) - y0_;
  // The projection's area on the disk is the projected solid angle.
  const double fill = dx_ * dy_ > 0.0 ? t.projectedSolidAngle() / (dx_ * dy_) : 0.0;
  disk_ = method == Method::Disk || (method == Method::Automatic && fill >= 0.25);
}

glm::dvec3 TriangleSampler::sampleUniform(double u1, double u2) const {
  // Arvo 1995. alpha is the internal angle at a; the sub-triangle (a, b, c')
  // of area u1 * Omega fixes c' on the arc a-c, then z along b-c' gives
  // uniform area.
  const double areaHat = u1 * area_;
  const double s = std::sin(areaHat - alpha_), t = std::cos(areaHat - alpha_);
  const double u = t - cosAlpha_;
  const double v = s + sinAlpha_ * cosAB_;
  double q = ((v * t - u * s) * cosAlpha_ - v) / ((v * s + u * t) * sinAlpha_);
  q = std::clamp(q, -1.0, 1.0);
  const glm::dvec3 cHat = q * t_.a + std::sqrt(std::max(0.0, 1.0 - q * q)) * towardsC_;
  const double z = 1.0 - u2 * (1.0 - glm::dot(cHat, t_.b));
  const glm::dvec3 dir =
      z * t_.b + std::sqrt(std::max(0.0, 1.0 - z * z)) * tangentTowards(t_.b, cHat);
  return glm::normalize(dir);
}

glm::dvec3 TriangleSampler::sampleCosine(const RayRandom& rnd, uint32_t firstDraw,
                                         uint32_t maxDraws) const {
  glm::dvec3 d(0, 0, 1);
  if (disk_) {
    for (uint32_t k = 0; k < maxDraws; ++k) {
      const auto u = rnd.uniforms(firstDraw + k);
      const double x = x0_ + u[0] * dx_, y = y0_ + u[1] * dy_;
      const double r2 = x * x + y * y;
      if (r2 > 1.0) continue;
      d = glm::dvec3(x, y, std::sqrt(1.0 - r2));
      if (glm::dot(d, edge_[0]) >= 0.0 && glm::dot(d, edge_[1]) >= 0.0 &&
          glm::dot(d, edge_[2]) >= 0.0)
        return d;
    }
    return t_.centroidDirection();
  }
  for (uint32_t k = 0; k < maxDraws; ++k) {
    const auto u = rnd.uniforms(firstDraw + k);
    d = sampleUniform(u[0], u[1]);
    // Accept with probability cos / max cos: the accepted density is
    // proportional to cos, i.e. cos / Phi.
    if (u[2] * maxCos_ < d.z) return d;
  }
  return d;
}

std::array<SphericalTriangle, 4> SphericalTriangle::children() const {
  const glm::dvec3 ab = glm::normalize(a + b), bc = glm::normalize(b + c),
                   ca = glm::normalize(c + a);
  return {SphericalTriangle{a, ab, ca}, SphericalTriangle{ab, b, bc}, SphericalTriangle{ca, bc, c},
          SphericalTriangle{ab, bc, ca}};
}

glm::dvec3 SphericalTriangle::centroidDirection() const { return glm::normalize(a + b + c); }

std::array<SphericalTriangle, 4> initialHemisphere() {
  const glm::dvec3 pole(0, 0, 1);
  const glm::dvec3 e[4] = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  return {SphericalTriangle{pole, e[0], e[1]}, SphericalTriangle{pole, e[1], e[2]},
          SphericalTriangle{pole, e[2], e[3]}, SphericalTriangle{pole, e[3], e[0]}};
}

}  // namespace hemirad
