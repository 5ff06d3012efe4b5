// Sampling primitives shared by the solver and the strategies: cosine-weighted
// hemisphere directions, uniform points on triangles, orthonormal frames, and
// systematic sampling of integer counts.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

namespace hemirad {

constexpr double kPi = 3.14159265358979323846;

/// Orthonormal frame (tangent, bitangent, normal) around a unit normal
/// (Duff et al., "Building an orthonormal basis, revisited", JCGT 2017).
struct Frame {
  glm::dvec3 t, b, n;
  explicit Frame(const glm::dvec3& unitNormal);
  glm::dvec3 toWorld(const glm::dvec3& local) const {
    return local.x * t + local.y * b + local.z * n;
  }
  glm::dvec3 toLocal(const glm::dvec3& w) const;
};

/// The frame `f` turned by the smallest rotation that takes f.n onto the unit
/// vector `n` (Rodrigues), so nearby normals get nearby tangents; Frame(n)
/// when n is opposite to f.n.
Frame turnedFrame(const Frame& f, const glm::dvec3& n);

/// Malley's method: a uniform point on the unit disk (Shirley-Chiu concentric
/// map, area preserving) lifted to the hemisphere gives density cos(theta)/pi
/// with respect to solid angle. Local frame, z = normal.
glm::dvec3 sampleCosineHemisphere(double u1, double u2);
/// Density of sampleCosineHemisphere w.r.t. solid angle: cos(theta)/pi, 0 below.
double cosineHemispherePdf(const glm::dvec3& localDir);
/// Inverse of sampleCosineHemisphere: the (u1, u2) that produce `localDir`.
glm::dvec2 invertCosineHemisphere(const glm::dvec3& localDir);

/// Uniform point on a triangle (density 1/area) as barycentric weights
/// (b0, b1, b2) for vertices (p0, p1, p2): the square-root parametrisation.
glm::dvec3 sampleTriangleBarycentric(double u1, double u2);

/// Systematic sampling of `total` items over weights w_i >= 0 (sum W > 0):
/// item k sits at (k + offset) * W / total for one offset in [0,1). Returns
/// counts n_i with sum n_i == total exactly and E[n_i] = total * w_i / W, and
/// n_i in {floor, ceil} of that expectation. Weights of zero get no items.
std::vector<uint64_t> systematicCounts(const std::vector<double>& weights, uint64_t total,
                                       double offset);

}  // namespace hemirad
