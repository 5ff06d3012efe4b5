#include "direct_light.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "hemirad/sampling.h"
#include "hemirad/scene.h"

namespace hemirad::detail {

DirectLight::DirectLight(const Scene& scene, const std::vector<uint8_t>& densityKnown)
    : scene_(scene) {
  const size_t n = scene.patchCount();
  receivers_.assign(n, 0.0);
  pick_.assign(n, 0.0);
  for (uint32_t p = 0; p < n; ++p) {
    const Patch& P = scene.patch(p);
    // A patch with a coincident copy takes no part (direct_light.h).
    if (P.triangleCount == 0 || !(P.area > 0.0) || P.coincidentWith != kNoPatch) continue;
    const double e = P.emission.x + P.emission.y + P.emission.z;
    if (e <= 0.0) {
      receivers_[p] = P.area;
      receiverArea_ += P.area;
      continue;
    }
    if (!densityKnown[p]) continue;  // its light is shot as usual
    for (uint32_t t = P.firstTriangle; t < P.firstTriangle + P.triangleCount; ++t) {
      const auto& v = scene.triangleVertices(t);
      power_ += e * 0.5 * glm::length(glm::cross(v[1] - v[0], v[2] - v[0]));
      triangles_.push_back(t);
      patchOf_.push_back(p);
      cdf_.push_back(power_);
    }
    pick_[p] = e;  // divided by the total below
  }
  if (!(power_ > 0.0)) return;
  for (double& c : cdf_) c /= power_;
  cdf_.back() = 1.0;
  for (double& x : pick_) x /= power_;
}

DirectLight::Target DirectLight::sample(double u0, double u1, double u2) const {
  const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), u0);
  const size_t k = std::min<size_t>(static_cast<size_t>(it - cdf_.begin()), cdf_.size() - 1);
  const uint32_t t = triangles_[k];
  const auto& v = scene_.triangleVertices(t);
  const glm::dvec3 b = sampleTriangleBarycentric(u1, u2);
  return {b.x * v[0] + b.y * v[1] + b.z * v[2], patchOf_[k], t};
}

}  // namespace hemirad::detail
