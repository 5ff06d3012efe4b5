#include "hemirad/sampler.h"
#include "hemirad/sampling.h"

namespace hemirad {

void UniformSampler::sample(uint32_t patch, uint64_t /*count*/, uint64_t begin, uint64_t end,
                            const PointSet& points, uint32_t stream, DirectionSample* out) const {
  for (uint64_t r = begin; r < end; ++r) {
    double u[2];
    points.get({stream, patch, r}, kDirectionU, 2, u);
    out[r - begin] = DirectionSample{sampleCosineHemisphere(u[0], u[1]), 1.0, 0};
  }
}

}  // namespace hemirad
