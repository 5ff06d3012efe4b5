// Spherical triangles of the unit hemisphere in a patch frame (z = normal):
// solid angle, projected solid angle, containment, and sampling of
// directions inside one with density exactly cos(theta) / (projected solid
// angle), the density under which a stratified ray's weight is a constant of
// its region (see sampler.h).
#pragma once

#include <array>
#include <glm/vec3.hpp>

namespace hemirad {

struct SphericalTriangle {
  /// Unit vertices, counter-clockwise seen from outside the sphere
  /// (det[a, b, c] > 0).
  glm::dvec3 a, b, c;

  /// Area on the unit sphere (sr), Van Oosterom-Strackee:
  /// tan(Omega / 2) = |a . (b x c)| / (1 + a.b + b.c + c.a).
  double solidAngle() const;
  /// Int cos(theta) dOmega over the triangle, by Lambert's edge formula
  /// (1/2) sum_edges theta_e (z . g_e), g_e the unit normal of the edge's
  /// great circle. The four initial triangles sum to pi.
  double projectedSolidAngle() const;
  /// Whether the unit direction lies inside (edges included).
  bool contains(const glm::dvec3& d) const;
  /// max of cos(theta) = z over the triangle: a vertex, the top of an edge's
  /// great-circle arc, or 1 when the pole is inside.
  double maxCosine() const;
  /// Uniform direction in the triangle (density 1 / solidAngle): Arvo,
  /// "Stratified sampling of spherical triangles", SIGGRAPH 1995.
  glm::dvec3 sampleUniform(double u1, double u2) const;

  /// The four children of the 4-way subdivision at normalised edge
  /// midpoints, in the order (a, ab, ca), (ab, b, bc), (ca, bc, c),
  /// (ab, bc, ca); all keep the orientation.
  std::array<SphericalTriangle, 4> children() const;
  glm::dvec3 centroidDirection() const;
};

/// What sampling one spherical triangle many times needs, computed once:
/// uniform directions (Arvo) and cosine-weighted ones, both by direct maps
/// of two uniforms (no rejection), so that stratified or quasi-random points
/// stay stratified.
class TriangleSampler {
 public:
  explicit TriangleSampler(const SphericalTriangle& t);
  glm::dvec3 sampleUniform(double u1, double u2) const;
  /// Density exactly cos(theta) / Phi (Phi the projected solid angle) by
  /// inversion, two uniforms and no rejection. In Malley's picture (uniform
  /// on the triangle's projection on the unit disk) u1 picks the meridian,
  /// the ray from the disk's centre, by the area before it, u2 the point on
  /// it (r^2 uniform between the ray's crossings of the triangle: closed
  /// form). u1 is closed-form too when the pole is inside (or a vertex),
  /// else one safeguarded Halley solve to ~1e-15. Continuous and monotone
  /// in u1 (increasing azimuth) and in u2 (away from the pole), so
  /// stratified or quasi-random (u1, u2) stay so; u in [0, 1], u1 = 0 and
  /// u2 = 0, 1 are on the boundary (u2 = 0 is the pole when it is inside).
  /// Unit, z >= 0. A triangle with Phi <= 0 (on the horizon, or
  /// degenerate) gives its centroid direction.
  glm::dvec3 sampleCosine(double u1, double u2) const;

 private:
  struct FanEdge {
    glm::dvec3 tangent;  // unit, at the start towards the end
    double length;       // arc length
    double rate;         // |g.z| / 2: Phi of the sector from the pole per radian
  };
  static FanEdge fanEdge(const glm::dvec3& from, const glm::dvec3& to);
  void setUpFan();
  struct Ray {
    glm::dvec3 x, dx, g, dy;  // x, dx/dtheta, the other edge's normal, crossing of x - corner
    double gx, phi;           // g . x; arc length from the corner
  };
  bool afterKink(double theta) const { return theta >= kink_ && kink_ < fan_[0].length; }
  Ray ray(double theta, bool fromQ) const;
  struct Residual {
    double f, d1, d2;  // F - target, F', F''
  };
  Residual sideResidual(double theta, double target, bool fromQ) const;
  double sideAngle(double u1) const;
  glm::dvec3 poleFan(double u1, double u2) const;
  glm::dvec3 sideFan(double u1, double u2) const;

  SphericalTriangle t_;
  glm::dvec3 towardsC_;  // unit tangent at a towards c
  double area_, alpha_, cosAlpha_, sinAlpha_, cosAB_;
  // The meridian fan of sampleCosine(u1, u2). Pole inside: fan_[e] is the
  // edge from vertex e. Else fan_[0] spans the azimuths from p = vertex
  // first_ to q, fan_[1] runs p -> r and fan_[2] q -> r, spanBack_ is the
  // tangent at q towards p; kink_ is the arc length on fan_[0] of r's
  // meridian, kinkPhi_ the Phi before it and kinkSlope_ dPhi/dtheta there.
  FanEdge fan_[3];
  glm::dvec3 spanBack_;
  double fanPhi_ = 0.0, kink_ = 0.0, kinkPhi_ = 0.0, kinkSlope_ = 0.0;
  int first_ = 0;
  bool poleInside_ = false, spanIsFar_ = false;
};

/// The four initial triangles: the pole and consecutive equator points
/// (1,0,0), (0,1,0), (-1,0,0), (0,-1,0) of the patch frame.
std::array<SphericalTriangle, 4> initialHemisphere();

}  // namespace hemirad
