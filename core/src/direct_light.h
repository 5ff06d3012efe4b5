// Direct light by next-event estimation, combined with the emitters' first
// shot by multiple importance sampling. Private to the engine (batch.cpp).
//
// In the first iteration of a batch the unshot power is the emission. Part
// of that iteration's rays leave the emitters as usual; the rest are
// next-event rays: from a uniform point x on a receiving (non-emitting)
// patch j towards a point y on the emitters, chosen in proportion to their
// power. Both estimate the same transfer, the power E_L cos cos / (pi r^2)
// per unit area of x and y; in that measure the two techniques have the
// densities
//     shooting:    p_L = N_L cos_L cos_j / (pi r^2 a_L)   (N_L rays from L)
//     next event:  p_N = M_j / A_j * pick(y)               (M_j rays from j)
// and with the balance heuristic a shot ray delivers p_L / (p_L + p_N) of its
// power to j while a visible next-event ray brings E_L cos cos / (pi r^2) /
// (p_L + p_N): unbiased whatever the split, and never worse than either
// technique alone by more than the balance heuristic's bound. An emitter
// whose hemisphere is subdivided has p_L times its sampler's relative
// density towards the receiver (Sampler::relativeDensity); one whose density
// is known only where it is traced (a strategy that learns from the rays)
// takes no part: its light is shot as usual. Receivers are the
// non-emitting patches with area, weighted by area. Patches with a
// coincident copy (Patch::coincidentWith) are neither: visibility is not
// symmetric there, which the weights assume.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

namespace hemirad {

class Scene;

namespace detail {

class DirectLight {
 public:
  /// densityKnown: per patch, whether an emitter's ray density is known
  /// here (others take no part: their light is shot as usual).
  DirectLight(const Scene& scene, const std::vector<uint8_t>& densityKnown);
  /// Whether there is an emitter to aim at and a receiver to aim from.
  bool active() const { return power_ > 0.0 && receiverArea_ > 0.0; }
  /// Per patch: its weight as a receiver (its area; 0 for emitters).
  const std::vector<double>& receiverWeights() const { return receivers_; }
  /// Density per unit area with which next-event rays pick a point of
  /// patch p (0 if p is not a next-event emitter).
  double pick(uint32_t patch) const { return pick_[patch]; }

  struct Target {
    glm::dvec3 position;
    uint32_t patch;
    uint32_t triangle;
  };
  /// A point on the next-event emitters from three uniforms.
  Target sample(double u0, double u1, double u2) const;

 private:
  const Scene& scene_;
  std::vector<double> receivers_;
  std::vector<double> pick_;
  std::vector<uint32_t> triangles_;  ///< the next-event emitters' triangles
  std::vector<uint32_t> patchOf_;    ///< the patch of each of triangles_
  std::vector<double> cdf_;          ///< cumulative power of triangles_, ending at 1
  double power_ = 0.0;               ///< W (channels summed, one face)
  double receiverArea_ = 0.0;
};

}  // namespace detail
}  // namespace hemirad
