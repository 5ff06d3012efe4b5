// Spherical triangles of the unit hemisphere in a patch frame (z = normal):
// solid angle, projected solid angle, containment, and sampling of
// directions inside one with density exactly cos(theta) / (projected solid
// angle), the density under which a stratified ray's weight is a constant of
// its region (see sampler.h).
#pragma once

#include <array>
#include <glm/vec3.hpp>

namespace hemirad {

class RayRandom;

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
  /// Direction with density cos(theta) / projectedSolidAngle(): uniform
  /// samples accepted with probability cos / maxCosine(), one try per block
  /// `firstDraw`, `firstDraw + 1`, ... of `rnd`, at most `maxDraws` tries.
  /// The acceptance rate is mean(cos) / max(cos): at least 1/3 for the
  /// triangles of a subdivided hemisphere (1/3 for the thin ones along the
  /// horizon), so running out (then the last try is returned) has
  /// probability below (2/3)^maxDraws.
  glm::dvec3 sampleCosine(const RayRandom& rnd, uint32_t firstDraw, uint32_t maxDraws) const;

  /// The four children of the 4-way subdivision at normalised edge
  /// midpoints, in the order (a, ab, ca), (ab, b, bc), (ca, bc, c),
  /// (ab, bc, ca); all keep the orientation.
  std::array<SphericalTriangle, 4> children() const;
  glm::dvec3 centroidDirection() const;
};

/// What sampling one spherical triangle many times needs, computed once.
/// Cosine-weighted directions come from one of two exact methods:
///  - Disk: Malley's projection maps cos(theta)/pi on the hemisphere to the
///    uniform density on the unit disk, so a uniform point of the triangle's
///    projection (rejection from its bounding box: inside the disk and the
///    three edge planes), lifted, has density cos / Phi. No trigonometry.
///  - Arvo: uniform samples (Arvo 1995) accepted with probability
///    cos / max cos. Used when the projection fills less than a quarter of
///    its box (thin triangles along the horizon), where its acceptance of at
///    least 1/3 is the better one.
class TriangleSampler {
 public:
  enum class Method { Automatic, Disk, Arvo };
  explicit TriangleSampler(const SphericalTriangle& t, Method method = Method::Automatic);
  glm::dvec3 sampleUniform(double u1, double u2) const;
  /// Density exactly cos(theta) / Phi (Phi the projected solid angle) by
  /// inversion, two uniforms and no rejection: the fan of great-circle arcs
  /// from b to c(t) = slerp(a, c, t). u1 picks the arc, t solving
  /// Phi(a, b, c(t)) = u1 Phi (Lambert's formula); u2 the point on it, the
  /// arc distance psi from b solving Int_0^psi z sin = u2 Int_0^L z sin.
  /// Both by safeguarded Newton, to ~1e-12; continuous and monotone in u1
  /// and in u2, so stratified or quasi-random (u1, u2) stay so. u1 = 0 is
  /// the edge ab, u2 = 0 the vertex b. A triangle with Phi <= 0 (on the
  /// horizon, or degenerate) gives its centroid direction. Unit, z >= 0.
  glm::dvec3 sampleCosine(double u1, double u2) const;
  /// Density cos(theta) / Phi, one try per block of `rnd` from firstDraw.
  /// Superseded by sampleCosine(u1, u2); kept until the callers switch.
  glm::dvec3 sampleCosine(const RayRandom& rnd, uint32_t firstDraw, uint32_t maxDraws) const;
  bool usesDisk() const { return disk_; }

 private:
  struct FanArc;
  FanArc fanArc(double t) const;
  double solveFan(double u1) const;

  SphericalTriangle t_;
  glm::dvec3 towardsC_;  // unit tangent at a towards c
  glm::dvec3 edge_[3];   // a x b, b x c, c x a: inside where all dots are >= 0
  double area_, alpha_, cosAlpha_, sinAlpha_, cosAB_, maxCos_;
  double x0_, y0_, dx_, dy_;  // bounding box of the projection on the disk
  bool disk_;
  // The fan (sampleCosine(u1, u2)): Phi(t) = phiAB_ + t phiCA_ + (1/2)
  // theta_bc(t) g_bc(t).z by Lambert; fanPhi_ = Phi(1); fanSlope0_/1_ the
  // normalised dPhi/dt at t = 0 and 1 (the starting guess's linear density).
  double lengthAC_, phiAB_, phiCA_, fanPhi_, fanSlope0_, fanSlope1_;
};

/// The four initial triangles: the pole and consecutive equator points
/// (1,0,0), (0,1,0), (-1,0,0), (0,-1,0) of the patch frame.
std::array<SphericalTriangle, 4> initialHemisphere();

}  // namespace hemirad
