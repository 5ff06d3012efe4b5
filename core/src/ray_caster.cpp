#include "ray_caster.h"

#include <glm/geometric.hpp>

namespace hemirad::detail {

void RayCaster::castRun(uint32_t p, uint64_t count, uint64_t first, uint64_t n, uint32_t stream,
                        CastRay* out, std::vector<DirectionSample>& dirs,
                        std::vector<double>& scratch) const {
  dirs.resize(n);
  sampler_.sample(p, count, first, first + n, points_, stream, dirs.data());
  // kOriginTriangle, kOriginU, kOriginV, kSide per ray
  scratch.resize(4 * n);
  points_.getRun({stream, p, first}, n, kOriginTriangle, 4, scratch.data());
  const bool twoSided = scene_.options().twoSided;
  const bool planar = scene_.patch(p).planar;
  for (uint64_t q = 0; q < n; ++q) {
    const double* u = scratch.data() + 4 * q;
    const DirectionSample& d = dirs[q];
    const SurfacePoint from = scene_.samplePoint(p, u[0], u[1], u[2]);
    // Directions are cosine-distributed about the normal of the point they
    // leave: the patch frame, turned onto the triangle's normal where the
    // patch is not flat.
    const Frame frame =
        planar ? frames_[p] : turnedFrame(frames_[p], scene_.triangleNormal(from.triangle));
    // Two-sided patches shoot from either face with probability 1/2.
    const double side = (twoSided && u[3] < 0.5) ? -1.0 : 1.0;
    CastRay& ray = out[q];
    ray.dir =
        glm::normalize(d.local.x * frame.t + d.local.y * frame.b + side * d.local.z * frame.n);
    const glm::dvec3 origin =
        from.position + (side * scene_.triangleOffset(from.triangle)) * frame.n;
    ray.sample = d;
    ray.hit = scene_.traceFrom(p, from, origin, ray.dir);
  }
}

}  // namespace hemirad::detail
