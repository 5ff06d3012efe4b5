// The scene of a radiosity solve: triangles grouped into patches, per-patch
// materials and surfaces, and an Embree 3 BVH built once.
//
// Coordinates are recentred on the bounding-box centre before they are
// converted to float for Embree, so that a scene far from the origin (1e6 m)
// keeps the precision of one near it. Every position the Scene hands out or
// takes is in these recentred coordinates; `center()` maps back.
#pragma once

#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace hemirad {

/// Invalid input (a material out of range, a non-finite point, ...). The
/// message names the patch (and the caller's cell id), the quantity and the
/// value, and what would be accepted.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

constexpr uint32_t kNoPatch = std::numeric_limits<uint32_t>::max();

/// What the caller (e.g. the VTK adapter) hands to the Scene.
struct SceneDescription {
  std::vector<glm::dvec3> points;
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<uint32_t> trianglePatch;  ///< patch index of every triangle
  std::vector<glm::dvec3> reflectance;  ///< per patch, each channel in [0, 1)
  std::vector<glm::dvec3> emission;     ///< per patch, emitted exitance W/m^2, >= 0
  /// per patch; empty: derived (edge-connected patches with equal materials
  /// and normals within 1 degree form one surface, see deriveSurfaces)
  std::vector<int64_t> surfaceId;
  std::vector<int64_t> patchLabel;  ///< per patch id used in messages (input cell id); empty: index
  /// Names of the material arrays in messages (the caller's array names).
  std::string reflectanceName = "Reflectance";
  std::string emissionName = "Emission";
};

struct SceneOptions {
  /// One-sided (default): a patch emits, receives and reflects on the side its
  /// normal points to; a ray reaching a back face is absorbed (and counted).
  /// Two-sided: a thin sheet whose two faces each emit E and receive; of the
  /// power received on either face, rho is reflected, half from each face.
  /// Both faces share one radiosity B = E + rho H, with H the received power
  /// per unit area of the two faces (received / 2A).
  bool twoSided = false;
};

/// Whether a patch can ever hold power to shoot: it has area (a triangle) and
/// emits or reflects. One that cannot is never subdivided and never shoots.
inline bool canShoot(bool hasArea, const glm::dvec3& emission, const glm::dvec3& reflectance) {
  return hasArea && (emission != glm::dvec3(0.0) || reflectance != glm::dvec3(0.0));
}

/// The centre of the bounding box of the points the triangles use (the
/// origin when there are none): the Scene's recentred coordinates are taken
/// from it.
glm::dvec3 boundingBoxCentre(const SceneDescription& d, glm::dvec3* halfExtent = nullptr);

/// How far the probe rays of a patch start off its plane (Scene::probeOrigin):
/// 8 float ulps of the centroid's distance along the normal, and a millionth
/// of the patch's size.
inline double probeOffset(const glm::dvec3& centroid, const glm::dvec3& normal, double area) {
  return 8.0 * FLT_EPSILON * glm::dot(glm::abs(centroid), glm::abs(normal)) +
         1e-6 * std::sqrt(area);
}

struct Patch {
  double area = 0.0;  ///< m^2 (units of the input squared)
  /// All triangles in one plane (normals within 1e-9 of each other, vertices
  /// within 1e-9 of the patch size from the plane). A planar patch cannot see
  /// itself, so its rays ignore all its triangles; a non-planar one (a folded
  /// polygon, a curved strip) may light itself, so its rays ignore only the
  /// triangle they leave.
  bool planar = true;
  glm::dvec3 normal{0.0};      ///< unit, area-weighted over the patch's triangles
  glm::dvec3 centroid{0.0};    ///< area-weighted, recentred coordinates
  uint32_t firstTriangle = 0;  ///< into the Scene's patch-sorted triangle order
  uint32_t triangleCount = 0;  ///< non-degenerate triangles only
  glm::dvec3 reflectance{0.0};
  glm::dvec3 emission{0.0};
  int64_t surfaceId = 0;
  /// Another patch lies on this one, facing the same way (or either way
  /// when two-sided): a coincident, duplicated surface. Rays reaching the
  /// pair stop at whichever the tie-break picks, so visibility is not the
  /// same from both ends of a line (see BidirectionalEstimator). Found by a
  /// probe at each triangle's centroid (Scene::coincidentPatchCount()).
  uint32_t coincidentWith = kNoPatch;
  bool canShoot() const { return hemirad::canShoot(triangleCount > 0, emission, reflectance); }
};

/// A point on a patch and the triangle it lies on.
struct SurfacePoint {
  glm::dvec3 position{0.0};
  uint32_t triangle = 0;
};

/// The first thing a ray meets.
struct Hit {
  uint32_t patch = kNoPatch;  ///< kNoPatch: the ray escaped
  bool frontFace = false;     ///< met on the side of the triangle's normal
  uint32_t triangle = 0;      ///< the triangle met (the Scene's patch-sorted order)
  double distance = 0.0;
};

class Scene {
 public:
  /// Validates and builds the BVH. Throws InputError on bad input. Triangles
  /// of zero area are dropped; patches left without area take no part in
  /// transport (`degeneratePatchCount()`).
  Scene(SceneDescription description, SceneOptions options = {});
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  size_t patchCount() const { return patches_.size(); }
  const Patch& patch(uint32_t i) const { return patches_[i]; }
  const std::vector<Patch>& patches() const { return patches_; }
  size_t triangleCount() const { return triPatch_.size(); }
  size_t degeneratePatchCount() const { return degeneratePatches_; }
  /// Patches with Patch::coincidentWith set.
  size_t coincidentPatchCount() const { return coincidentPatches_; }
  const SceneOptions& options() const { return options_; }
  /// Label of a patch in messages: "cell 17" (the caller's label), else "patch 3".
  std::string describePatch(uint32_t i) const;
  /// The caller's label of a patch (its cell id), else its index: messages
  /// name the lowest of the patches they count.
  int64_t patchLabel(uint32_t i) const { return i < labels_.size() ? labels_[i] : i; }

  glm::dvec3 center() const { return center_; }

  /// Vertices (recentred) of triangle t, in the Scene's patch-sorted order:
  /// patch p owns triangles [firstTriangle, firstTriangle + triangleCount).
  const std::array<glm::dvec3, 3>& triangleVertices(uint32_t t) const { return triVerts_[t]; }
  /// Unit normal of triangle t (the Scene's patch-sorted order).
  const glm::dvec3& triangleNormal(uint32_t t) const { return triNormal_[t]; }
  /// Distance a ray origin on triangle t is pushed along its normal: a few
  /// float ulps of the triangle's own (recentred) coordinates, projected on
  /// its normal, which is what rounding the origin and the vertices to float
  /// can cost. It does not grow with the size of the scene, so thin gaps do
  /// not leak.
  double triangleOffset(uint32_t t) const { return triOffset_[t]; }

  double totalEmittedPowerSum() const;  ///< sum over channels of E*A (x2 two-sided), W

  /// Uniform point on patch `p` (density 1/area) from three uniforms.
  SurfacePoint samplePoint(uint32_t p, double u0, double u1, double u2) const;

  /// First hit along origin + t*dir, t > 0, ignoring every triangle of
  /// `excludePatch` and the triangle `excludeTriangle` (kNoPatch: none).
  Hit trace(const glm::dvec3& origin, const glm::dvec3& dir, uint32_t excludePatch,
            uint32_t excludeTriangle = kNoPatch) const;
  /// The patch's centroid pushed off its plane like a ray origin: where the
  /// probe rays of the hemisphere criteria start.
  glm::dvec3 probeOrigin(uint32_t p) const;

  /// Number of distinct patches the whole line origin + t*dir, t > 0, crosses
  /// (every hit, not only the first), ignoring `excludePatch`.
  uint32_t countPatchesAlong(const glm::dvec3& origin, const glm::dvec3& dir,
                             uint32_t excludePatch) const;

  /// trace() for a ray leaving point `from` of patch `p`: ignores what the
  /// patch cannot light (see Patch::planar).
  Hit traceFrom(uint32_t p, const SurfacePoint& from, const glm::dvec3& origin,
                const glm::dvec3& dir) const {
    return trace(origin, dir, patches_[p].planar ? p : kNoPatch, from.triangle);
  }
  /// Whether any face, front or back, lies on origin + t*dir for t in (0,
  /// distance), ignoring what trace() ignores: a shadow ray.
  bool occluded(const glm::dvec3& origin, const glm::dvec3& dir, double distance,
                uint32_t excludePatch, uint32_t excludeTriangle = kNoPatch) const;
  /// occluded() for a ray leaving point `from` of patch `p` (as traceFrom).
  bool occludedFrom(uint32_t p, const SurfacePoint& from, const glm::dvec3& origin,
                    const glm::dvec3& dir, double distance) const {
    return occluded(origin, dir, distance, patches_[p].planar ? p : kNoPatch, from.triangle);
  }

 private:
  void validate(const SceneDescription& d) const;
  void buildPatches(const SceneDescription& d);
  double recentre(const SceneDescription& d);
  void addTriangles(const SceneDescription& d, uint32_t patch, const std::vector<uint32_t>& tris,
                    const glm::dvec3& areaNormal);
  void buildBvh();
  void deriveSurfaces(const SceneDescription& d);
  void findCoincidentPatches();

  SceneOptions options_;
  std::vector<Patch> patches_;
  std::vector<int64_t> labels_;
  // Non-degenerate triangles, sorted by patch.
  std::vector<std::array<glm::dvec3, 3>> triVerts_;
  std::vector<glm::dvec3> triNormal_;
  std::vector<uint32_t> triPatch_;
  std::vector<double> triCdf_;     ///< cumulative area fraction within the patch
  std::vector<double> triOffset_;  ///< see triangleOffset()
  size_t degeneratePatches_ = 0;
  size_t coincidentPatches_ = 0;
  glm::dvec3 center_{0.0};
  // The ray tracer's coordinates are the recentred ones times toTracer_, a
  // power of two that brings the scene's half-extent into [0.5, 1): Embree's
  // float triangle tests multiply three coordinates, which underflowed below
  // about 1e-12 units and overflowed above about 1e12 (light escaping, NaN).
  // A power of two scales without rounding, so results do not depend on the
  // units (bitwise, for units a power of two apart).
  double toTracer_ = 1.0;

  struct Bvh;
  std::unique_ptr<Bvh> bvh_;
};

}  // namespace hemirad
