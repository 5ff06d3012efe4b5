#include <array>
#include <stdexcept>
#include <string>

#include "hemirad/points.h"
#include "hemirad/scene.h"

namespace hemirad {

void PhiloxPoints::get(const PointKey& key, uint32_t first, uint32_t count, double* out) const {
  const RayRandom rnd(gen_, {key.stream, key.patch, key.index});
  std::array<double, 4> block{};
  uint32_t loaded = ~0u;
  for (uint32_t d = first; d < first + count; ++d) {
    if (d / 4 != loaded) {
      loaded = d / 4;
      block = rnd.uniforms(loaded);
    }
    out[d - first] = block[d % 4];
  }
}

double PhiloxPoints::offset(uint32_t stream, uint32_t patch) const {
  // The iteration's offset sits on a counter no ray has (patch kNoPatch,
  // ray 0); a patch's on the counter of ray index 2^64 - 1.
  if (patch == kNoPatch) return toUnit(gen_({0, kNoPatch, stream, 0})[0]);
  return RayRandom(gen_, {stream, patch, ~uint64_t{0}}).uniforms(0)[0];
}

std::unique_ptr<PointSet> makePhiloxPoints(uint64_t seed) {
  return std::make_unique<PhiloxPoints>(seed);
}

std::unique_ptr<PointSet> makePointSet(PointSetKind kind, uint64_t seed) {
  const auto i = static_cast<size_t>(kind);
  if (i >= std::size(kPointSets))
    throw std::invalid_argument("point set " + std::to_string(i) + " does not exist");
  return kPointSets[i].make(seed);
}

}  // namespace hemirad
