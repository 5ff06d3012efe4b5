// Radiosity (W/m^2, linear RGB) to display sRGB bytes: the one tone map of
// HemiRad (the filter's RadiosityColor; the command line's pictures use
// those bytes).
//   1. White balance (optional): divide by the emitters' mean emission colour
//      (power weighted) scaled to luminance 1, so that light of the lamp's
//      colour looks white; luminance is unchanged.
//   2. Exposure: multiply by 2^exposure / W, W the white point: whitePoint,
//      or (whitePoint 0) the 90th percentile of the balanced luminance
//      Y = 0.2126 R + 0.7152 G + 0.0722 B over the non-emitting patches of
//      positive area (all patches of positive area when every one emits;
//      linear interpolation between order statistics, as numpy.percentile).
//   3. Clamp to [0, 1] (brighter than the white point saturates: the lamp is
//      white) and encode with the sRGB transfer function, then round(255 c).
#pragma once

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "hemirad/scene.h"
#include "hemirad/settings.h"

namespace hemirad {

struct ToneMapOptions {
  double exposure = settingDefault<double>(Setting::Exposure);      ///< stops
  double whitePoint = settingDefault<double>(Setting::WhitePoint);  ///< W/m^2; 0: automatic
  bool whiteBalance = settingDefault<bool>(Setting::WhiteBalance);  ///< by the emitters' colour
};

struct ToneMap {
  glm::dvec3 scale{
      0.0};  ///< per channel: 1 / balance x 2^exposure / whitePoint (0: no white point)
  double whitePoint = 0.0;  ///< the one used (W/m^2), 0 when every luminance is 0
  /// The sRGB bytes of a radiosity: srgbByte(radiosity[c] * scale[c]).
  std::array<uint8_t, 3> operator()(const glm::dvec3& radiosity) const;
};

/// Relative luminance of linear sRGB (Rec. 709 weights).
double luminance(const glm::dvec3& rgb);

/// A linear value clamped to [0, 1] (non-finite: 0), sRGB-encoded, times 255, rounded.
uint8_t srgbByte(double linear);

/// The tone map of a result: `radiosity` per patch, in the order of `patches`
/// (whose emission and area it reads).
ToneMap makeToneMap(const std::vector<Patch>& patches, const std::vector<glm::dvec3>& radiosity,
                    const ToneMapOptions& options);

}  // namespace hemirad
