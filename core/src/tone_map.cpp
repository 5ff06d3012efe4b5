#include "hemirad/tone_map.h"

#include <algorithm>
#include <cmath>

namespace hemirad {
namespace {

// Step 1: the emitters' power-weighted colour at luminance 1 (1 when off).
glm::dvec3 whiteBalance(const std::vector<Patch>& patches) {
  glm::dvec3 power(0.0);
  for (const Patch& p : patches) power += p.emission * p.area;
  const double y = luminance(power);
  // A light without some channel cannot be balanced to white: leave it.
  if (y > 0.0 && power.x > 1e-9 * y && power.y > 1e-9 * y && power.z > 1e-9 * y) return power / y;
  return glm::dvec3(1.0);
}

// The 90th percentile of the balanced luminance of the non-emitting patches
// of positive area (of all patches of positive area when every one emits).
double automaticWhitePoint(const std::vector<Patch>& patches,
                           const std::vector<glm::dvec3>& radiosity, const glm::dvec3& balance) {
  std::vector<double> ys;
  for (int pass = 0; pass < 2 && ys.empty(); ++pass)
    for (size_t k = 0; k < patches.size(); ++k)
      if (patches[k].area > 0.0 && (pass == 1 || patches[k].emission == glm::dvec3(0.0)))
        ys.push_back(luminance(radiosity[k] / balance));
  if (ys.empty()) return 0.0;
  std::sort(ys.begin(), ys.end());
  const double at = 0.9 * static_cast<double>(ys.size() - 1);
  const size_t i = static_cast<size_t>(at);
  const double next = i + 1 < ys.size() ? ys[i + 1] : ys[i];
  return ys[i] + (at - static_cast<double>(i)) * (next - ys[i]);
}

}  // namespace

double luminance(const glm::dvec3& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

uint8_t srgbByte(double linear) {
  const double c = std::clamp(std::isfinite(linear) ? linear : 0.0, 0.0, 1.0);
  const double e = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
  return static_cast<uint8_t>(std::lround(255.0 * e));
}

std::array<uint8_t, 3> ToneMap::operator()(const glm::dvec3& radiosity) const {
  return {srgbByte(radiosity.x * scale.x), srgbByte(radiosity.y * scale.y),
          srgbByte(radiosity.z * scale.z)};
}

ToneMap makeToneMap(const std::vector<Patch>& patches, const std::vector<glm::dvec3>& radiosity,
                    const ToneMapOptions& options) {
  const glm::dvec3 balance = options.whiteBalance ? whiteBalance(patches) : glm::dvec3(1.0);
  ToneMap t;
  t.whitePoint = options.whitePoint > 0.0 ? options.whitePoint
                                          : automaticWhitePoint(patches, radiosity, balance);
  if (t.whitePoint > 0.0) t.scale = std::exp2(options.exposure) / (t.whitePoint * balance);
  return t;
}

}  // namespace hemirad
