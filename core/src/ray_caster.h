// A patch's rays from their numbers to what they met: the one place a ray
// leaves a patch (where on it, which face, which direction) and is traced.
// The batch's transport (batch.cpp) and the view factors (view_factors.cpp)
// both cast their rays here, so they see the same lines.
// Private to the engine.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "hemirad/points.h"
#include "hemirad/sampler.h"
#include "hemirad/sampling.h"
#include "hemirad/scene.h"

namespace hemirad::detail {

/// One cast ray: its direction (world, unit), the sampler's sample it came
/// from (weight, region) and what it met.
struct CastRay {
  glm::dvec3 dir{0.0};
  DirectionSample sample;
  Hit hit;
};

class RayCaster {
 public:
  /// `frames`: each patch's frame (its normal's); kept by reference.
  RayCaster(const Scene& scene, const Sampler& sampler, const PointSet& points,
            const std::vector<Frame>& frames)
      : scene_(scene), sampler_(sampler), points_(points), frames_(frames) {}

  /// Rays [first, first + n) of the `count` rays patch `p` shoots in
  /// `stream`: out gets n entries. A pure function of its arguments (any
  /// thread); `scratch` is the caller's, reused between calls.
  void castRun(uint32_t p, uint64_t count, uint64_t first, uint64_t n, uint32_t stream,
               CastRay* out, std::vector<DirectionSample>& dirs,
               std::vector<double>& scratch) const;

 private:
  const Scene& scene_;
  const Sampler& sampler_;
  const PointSet& points_;
  const std::vector<Frame>& frames_;
};

}  // namespace hemirad::detail
