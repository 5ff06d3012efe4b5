#include <algorithm>

#include "hemirad/sampler.h"
#include "hemirad/sampling.h"

namespace hemirad {

void sampleCosineRun(uint32_t patch, uint64_t begin, uint64_t end, const PointSet& points,
                     uint32_t stream, DirectionSample* out) {
  constexpr uint64_t kChunk = 64;
  double u[2 * kChunk];
  for (uint64_t r = begin; r < end; r += kChunk) {
    const uint64_t n = std::min(kChunk, end - r);
    points.getRun({stream, patch, r}, n, kDirectionU, 2, u);
    for (uint64_t i = 0; i < n; ++i)
      out[r - begin + i] = DirectionSample{sampleCosineHemisphere(u[2 * i], u[2 * i + 1]), 1.0, 0};
  }
}

void UniformSampler::sample(uint32_t patch, uint64_t /*count*/, uint64_t begin, uint64_t end,
                            const PointSet& points, uint32_t stream, DirectionSample* out) const {
  sampleCosineRun(patch, begin, end, points, stream, out);
}

}  // namespace hemirad
