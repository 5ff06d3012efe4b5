// Warnings about geometry that loses light (issue 15, item 3): emitters
// whose rays meet no front face, power absorbed on back faces, and a mesh
// that looks closed but lets its light escape (normals facing outward).
// Private to the engine: solver.cpp adds them to the result's warnings.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hemirad/solver.h"

namespace hemirad {
class Scene;
namespace detail {

/// Per patch, over every iteration of every batch: the weights of its rays
/// and of those that met a front face (the same on every process).
struct LightTallies {
  std::vector<double> rayWeight, frontWeight;
};

/// Fraction of the emitted power above which losses to back faces, or to
/// the sky in a mesh that looks closed, are named.
constexpr double kBackFaceShare = 0.25;
constexpr double kEscapedShare = 0.5;
/// The closedness probe: rays from the back sides of at most kProbePatches
/// patches (evenly spread; fewer when the solve was small: at most
/// kProbeShare of its transport rays, but kMinProbePatches at least),
/// kProbeRays fixed directions each; the mesh
/// looks closed when at least kEnclosedShare of them meet a patch.
constexpr unsigned kProbePatches = 256;
constexpr unsigned kProbeRays = 16;
constexpr unsigned kMinProbePatches = 16;
constexpr double kProbeShare = 0.01;
constexpr double kEnclosedShare = 0.9;
/// A patch is named as losing its light only when its rays' weights add up
/// to at least this (about as many rays): with fewer, all of them may leave
/// by chance (a light cell of the Cornell box with 2 rays, both out of its
/// open front).
constexpr double kMinRayWeight = 16.0;

/// The warnings for a finished solve (mean energy totals over its batches).
/// Deterministic; costs at most kProbePatches x kProbeRays rays, and at
/// most kProbeShare of `transportRays` (the solve's) above
/// kMinProbePatches x kProbeRays.
std::vector<std::string> geometryWarnings(const Scene& scene, const EnergyTotals& energy,
                                          const LightTallies& tallies, uint64_t transportRays);

}  // namespace detail
}  // namespace hemirad
