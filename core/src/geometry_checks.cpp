#include "geometry_checks.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <glm/geometric.hpp>
#include <sstream>

#include "hemirad/sampling.h"
#include "hemirad/scene.h"

namespace hemirad::detail {
namespace {

double sum3(const glm::dvec3& v) { return v.x + v.y + v.z; }

std::string percent(double share) {
  std::ostringstream s;
  s.precision(share < 0.995 ? 2 : 3);
  s << 100.0 * share << "%";
  return s.str();
}

// Patches with rays (kMinRayWeight at least) whose rays' weight met no
// front face at all (below 0) or mostly not (below half): their count and
// the first.
struct Lost {
  size_t count = 0;
  uint32_t first = kNoPatch;
  void add(uint32_t p) {
    if (count++ == 0) first = p;
  }
};

Lost lostShooters(const Scene& scene, const LightTallies& t, bool emittersOnly, double below) {
  Lost lost;
  for (uint32_t i = 0; i < scene.patchCount(); ++i) {
    if (i >= t.rayWeight.size() || !(t.rayWeight[i] >= kMinRayWeight)) continue;
    if (emittersOnly && !(sum3(scene.patch(i).emission) > 0.0)) continue;
    if (t.frontWeight[i] <= below * t.rayWeight[i]) lost.add(i);
  }
  return lost;
}

// How many of kProbeRays fixed cosine-distributed directions from the back
// side of patch p meet a patch.
size_t probeBackSide(const Scene& scene, uint32_t p) {
  const Patch& P = scene.patch(p);
  const Frame frame(-P.normal);
  const glm::dvec3 origin = 2.0 * P.centroid - scene.probeOrigin(p);
  size_t met = 0;
  for (unsigned r = 0; r < kProbeRays; ++r) {
    // A Fibonacci spiral on the disc, lifted to the hemisphere.
    const double u = (r + 0.5) / kProbeRays, phi = 2.399963229728653 * r;
    const double s = std::sqrt(u);
    const glm::dvec3 d =
        s * std::cos(phi) * frame.t + s * std::sin(phi) * frame.b + std::sqrt(1.0 - u) * frame.n;
    met += scene.trace(origin, glm::normalize(d), p).patch != kNoPatch;
  }
  return met;
}

// Whether rays from the back sides of the patches stay inside the mesh
// (kEnclosedShare of the probes meet a patch): the mesh looks closed there.
bool backSidesEnclosed(const Scene& scene, uint64_t transportRays) {
  std::vector<uint32_t> probed;
  for (uint32_t i = 0; i < scene.patchCount(); ++i)
    if (scene.patch(i).triangleCount > 0 && scene.patch(i).area > 0.0) probed.push_back(i);
  if (probed.empty()) return false;
  // A few percent of a solve at most: the probes' share of its rays.
  const auto affordable = static_cast<size_t>(kProbeShare * static_cast<double>(transportRays) /
                                              static_cast<double>(kProbeRays));
  const size_t patches = std::clamp<size_t>(affordable, kMinProbePatches, kProbePatches);
  const size_t step = std::max<size_t>(1, probed.size() / patches);
  const size_t count = (probed.size() + step - 1) / step;
  // In parallel (the solve's threads): a sum of counts, the same on any number.
  const size_t met = tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, count, 4), size_t{0},
      [&](const tbb::blocked_range<size_t>& range, size_t sum) {
        for (size_t k = range.begin(); k < range.end(); ++k)
          sum += probeBackSide(scene, probed[k * step]);
        return sum;
      },
      std::plus<size_t>());
  const size_t rays = count * kProbeRays;
  return met >= kEnclosedShare * rays;
}

}  // namespace

std::vector<std::string> geometryWarnings(const Scene& scene, const EnergyTotals& energy,
                                          const LightTallies& tallies, uint64_t transportRays) {
  std::vector<std::string> out;
  const double emitted = sum3(energy.emitted);
  if (!(emitted > 0.0)) return out;
  const Lost blind = lostShooters(scene, tallies, true, 0.0);
  if (blind.count > 0)
    out.push_back(
        std::to_string(blind.count) + (blind.count == 1 ? " emitter" : " emitters") +
        " sent every ray to the sky or to back faces (the first: " +
        scene.describePatch(blind.first) +
        "): their light reaches no surface; normals facing away from the scene? (expected "
        "only for surfaces that radiate to open space)");
  if (scene.options().twoSided) return out;
  const double back = sum3(energy.backFace) / emitted;
  const Lost mostly = lostShooters(scene, tallies, false, 0.5);
  const std::string which =
      mostly.count == 0 ? ""
                        : " (" + std::to_string(mostly.count) +
                              " patches sent most of their rays' weight to no front face; the "
                              "first: " +
                              scene.describePatch(mostly.first) + ")";
  if (back > kBackFaceShare)
    out.push_back(percent(back) +
                  " of the emitted power was absorbed on back faces of one-sided patches" + which +
                  ": normals facing the wrong way, or thin sheets that need TwoSided?");
  const double escaped = sum3(energy.escaped) / emitted;
  if (escaped > kEscapedShare && backSidesEnclosed(scene, transportRays))
    out.push_back(
        "the mesh looks closed (rays from the back sides of its patches stay inside) "
        "but " +
        percent(escaped) + " of the emitted power left it" + which +
        ": normals facing outward (a volume mesh's surface faces out of the volume)? Expected "
        "only for the outside of a solid radiating to open space");
  return out;
}

}  // namespace hemirad::detail
