#include "hemirad/scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <glm/geometric.hpp>
#include <map>
#include <new>
#include <numeric>
#include <sstream>
#include <tuple>

#include "hemirad/sampling.h"

namespace hemirad {
namespace {

std::string formatValue(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

std::string formatVec(const glm::dvec3& v) {
  return "(" + formatValue(v.x) + ", " + formatValue(v.y) + ", " + formatValue(v.z) + ")";
}

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Embree reports errors through a callback; keep the last one for the throw.
void embreeError(void* user, RTCError code, const char* message) {
  auto* last = static_cast<std::string*>(user);
  *last =
      "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (message ? message : "");
}

// Embree's errors as exceptions: running out of memory is std::bad_alloc,
// as it is everywhere else in the engine (the callers report it as such).
[[noreturn]] void throwEmbree(const std::string& last) {
  if (last.rfind("Embree error " + std::to_string(static_cast<int>(RTC_ERROR_OUT_OF_MEMORY)) + ":",
                 0) == 0)
    throw std::bad_alloc();
  throw std::runtime_error(last);
}

// The ray context carries the source patch and triangle; the filter rejects
// them, so a ray never re-hits the surface it leaves (no absolute epsilon).
//
// One-sided scenes: a back face is not taken as the hit at once. Its distance
// is remembered and traversal goes on, so that a front face at the same
// distance (a wall modelled as two coincident, back-to-back faces) wins over
// it; otherwise the nearest back face absorbs the ray as before.
struct ExcludeContext {
  RTCIntersectContext base;
  const uint32_t* triPatch;
  bool oneSided;  // false: two-sided (every face is a front)
  uint32_t excludePatch;
  uint32_t excludeTriangle;
  float backDistance;
  uint32_t backPrim;
};

void excludeSource(const RTCFilterFunctionNArguments* args) {
  auto* ctx = reinterpret_cast<ExcludeContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    if (prim == ctx->excludeTriangle || ctx->triPatch[prim] == ctx->excludePatch) {
      args->valid[i] = 0;
      continue;
    }
    if (!ctx->oneSided) continue;
    // Embree's geometry normal points out of the front face (the side from
    // which the vertices are counter-clockwise), as the patch normals do;
    // using it spares a lookup of the triangle's normal in memory.
    const float facing =
        RTCRayN_dir_x(args->ray, args->N, i) * RTCHitN_Ng_x(args->hit, args->N, i) +
        RTCRayN_dir_y(args->ray, args->N, i) * RTCHitN_Ng_y(args->hit, args->N, i) +
        RTCRayN_dir_z(args->ray, args->N, i) * RTCHitN_Ng_z(args->hit, args->N, i);
    if (facing >= 0.0f) {  // a back face: remember, go on
      const float t = RTCRayN_tfar(args->ray, args->N, i);
      if (t < ctx->backDistance) {
        ctx->backDistance = t;
        ctx->backPrim = prim;
      }
      args->valid[i] = 0;
    }
  }
}

void initExclude(ExcludeContext& ctx, const uint32_t* triPatch, uint32_t excludePatch,
                 uint32_t excludeTriangle, bool oneSided) {
  rtcInitIntersectContext(&ctx.base);
  ctx.base.filter = excludeSource;
  ctx.triPatch = triPatch;
  ctx.excludePatch = excludePatch;
  ctx.excludeTriangle = excludeTriangle;
  ctx.oneSided = oneSided;
  ctx.backDistance = std::numeric_limits<float>::infinity();
  ctx.backPrim = 0;
}

// A ray from origin (recentred coordinates, times toTracer for the ray
// tracer's) along dir, every field set, t in (0, inf).
RTCRayHit newRayHit(const glm::dvec3& origin, const glm::dvec3& dir, double toTracer) {
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(origin.x * toTracer);
  rh.ray.org_y = static_cast<float>(origin.y * toTracer);
  rh.ray.org_z = static_cast<float>(origin.z * toTracer);
  rh.ray.dir_x = static_cast<float>(dir.x);
  rh.ray.dir_y = static_cast<float>(dir.y);
  rh.ray.dir_z = static_cast<float>(dir.z);
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

// The first problem of patch p's materials, "" when there is none.
std::string materialError(const SceneDescription& d, size_t p) {
  for (int c = 0; c < 3; ++c) {
    const double r = d.reflectance[p][c];
    if (!(r >= 0.0 && r < 1.0))
      return d.reflectanceName + " channel " + std::to_string(c) + " is " + formatValue(r) +
             "; it must be in [0, 1) (1 or more would create energy)";
    const double e = d.emission[p][c];
    if (!(e >= 0.0) || !std::isfinite(e))
      return d.emissionName + " channel " + std::to_string(c) + " is " + formatValue(e) +
             "; it must be finite and >= 0 (W/m^2)";
    // Emission times area, summed over the scene, must stay finite too; and
    // squared (the variances) it must not underflow, which would leave a few
    // bits of precision (subnormals) or none.
    if (e > 1e100)
      return d.emissionName + " channel " + std::to_string(c) + " is " + formatValue(e) +
             "; at most 1e100 W/m^2 keeps powers and variances finite";
    if (e > 0.0 && e < 1e-100)
      return d.emissionName + " channel " + std::to_string(c) + " is " + formatValue(e) +
             "; it must be 0 or at least 1e-100 W/m^2, which keeps powers and variances from "
             "underflowing (rescale the units)";
  }
  return {};
}

}  // namespace

struct Scene::Bvh {
  std::string lastError;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Bvh() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

Scene::Scene(SceneDescription d, SceneOptions options) : options_(options) {
  validate(d);
  buildPatches(d);
  if (d.surfaceId.empty()) deriveSurfaces(d);
  buildBvh();
  findCoincidentPatches();
}

void Scene::deriveSurfaces(const SceneDescription& d) {
  // Union-find over patches: two patches sharing an edge (by endpoint
  // coordinates, so duplicated points still connect) join when their
  // materials are equal and their normals within 1 degree. A surface's id is
  // its smallest patch index.
  std::vector<uint32_t> root(patches_.size());
  std::iota(root.begin(), root.end(), 0u);
  auto find = [&](uint32_t x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  using Key = std::array<double, 6>;
  std::map<Key, uint32_t> firstPatchOfEdge;
  const double cosLimit = std::cos(kPi / 180.0);
  for (size_t t = 0; t < d.triangles.size(); ++t) {
    const uint32_t p = d.trianglePatch[t];
    if (patches_[p].triangleCount == 0) continue;
    for (int e = 0; e < 3; ++e) {
      glm::dvec3 u = d.points[d.triangles[t][e]], v = d.points[d.triangles[t][(e + 1) % 3]];
      if (std::tie(v.x, v.y, v.z) < std::tie(u.x, u.y, u.z)) std::swap(u, v);
      const Key key{u.x, u.y, u.z, v.x, v.y, v.z};
      auto [it, inserted] = firstPatchOfEdge.emplace(key, p);
      if (inserted || it->second == p) continue;
      const Patch &a = patches_[p], &b = patches_[it->second];
      if (a.reflectance == b.reflectance && a.emission == b.emission &&
          glm::dot(a.normal, b.normal) >= cosLimit) {
        const uint32_t ra = find(p), rb = find(it->second);
        root[std::max(ra, rb)] = std::min(ra, rb);
      }
    }
  }
  for (uint32_t p = 0; p < patches_.size(); ++p) patches_[p].surfaceId = find(p);
}

Scene::~Scene() = default;

std::string Scene::describePatch(uint32_t i) const {
  if (!labels_.empty() && i < labels_.size()) return "cell " + std::to_string(labels_[i]);
  return "patch " + std::to_string(i);
}

void Scene::validate(const SceneDescription& d) const {
  const size_t nPatches = d.reflectance.size();
  if (d.emission.size() != nPatches)
    throw InputError("emission has " + std::to_string(d.emission.size()) +
                     " entries but reflectance has " + std::to_string(nPatches));
  if (d.trianglePatch.size() != d.triangles.size())
    throw InputError("trianglePatch has " + std::to_string(d.trianglePatch.size()) +
                     " entries for " + std::to_string(d.triangles.size()) + " triangles");
  if (!d.surfaceId.empty() && d.surfaceId.size() != nPatches)
    throw InputError("surfaceId has " + std::to_string(d.surfaceId.size()) + " entries for " +
                     std::to_string(nPatches) + " patches");
  if (!d.patchLabel.empty() && d.patchLabel.size() != nPatches)
    throw InputError("patchLabel has " + std::to_string(d.patchLabel.size()) + " entries for " +
                     std::to_string(nPatches) + " patches");
  if (nPatches >= kNoPatch) throw InputError("too many patches");
  auto label = [&](size_t p) {
    if (!d.patchLabel.empty()) return "cell " + std::to_string(d.patchLabel[p]);
    return "patch " + std::to_string(p);
  };
  // The first triangle using each point, to name a cell in messages.
  constexpr size_t kUnused = std::numeric_limits<size_t>::max();
  std::vector<size_t> firstUse(d.points.size(), kUnused);
  for (size_t t = 0; t < d.triangles.size(); ++t) {
    if (d.trianglePatch[t] >= nPatches)
      throw InputError("triangle " + std::to_string(t) + " belongs to patch " +
                       std::to_string(d.trianglePatch[t]) + " but there are " +
                       std::to_string(nPatches) + " patches");
    for (uint32_t v : d.triangles[t]) {
      if (v >= d.points.size())
        throw InputError("triangle " + std::to_string(t) + " of " + label(d.trianglePatch[t]) +
                         " refers to point " + std::to_string(v) + " but there are " +
                         std::to_string(d.points.size()) + " points");
      if (firstUse[v] == kUnused) firstUse[v] = t;
    }
  }
  for (size_t v = 0; v < d.points.size(); ++v)
    if (firstUse[v] != kUnused && !finite(d.points[v]))
      throw InputError("point " + std::to_string(v) + " (of " +
                       label(d.trianglePatch[firstUse[v]]) + ") has a non-finite coordinate " +
                       formatVec(d.points[v]) + "; every coordinate must be finite");
  // Every patch is checked, so that the message names the bad cell of the
  // lowest id (patches come in the filter's canonical order) and counts the rest.
  size_t bad = 0, first = 0;
  std::string firstError;
  for (size_t p = 0; p < nPatches; ++p) {
    std::string e = materialError(d, p);
    if (e.empty()) continue;
    if (bad++ == 0 || (!d.patchLabel.empty() && d.patchLabel[p] < d.patchLabel[first])) {
      first = p;
      firstError = std::move(e);
    }
  }
  if (bad > 1)
    firstError += " (and " + std::to_string(bad - 1) + " other " +
                  (d.patchLabel.empty() ? "patch" : "cell") + (bad > 2 ? "s" : "") +
                  " with a bad material)";
  if (bad > 0) throw InputError(label(first) + ": " + firstError);
}

void Scene::buildPatches(const SceneDescription& d) {
  const size_t nPatches = d.reflectance.size();
  labels_ = d.patchLabel;
  const double scale = recentre(d);
  // A triangle whose area is below this (relative to the scene) is degenerate.
  const double minArea = 1e-14 * scale * scale;
  patches_.assign(nPatches, Patch{});
  std::vector<glm::dvec3> areaNormal(nPatches, glm::dvec3(0.0));
  std::vector<std::vector<uint32_t>> trisOf(nPatches);
  for (size_t t = 0; t < d.triangles.size(); ++t) {
    const auto& tri = d.triangles[t];
    const glm::dvec3 a = d.points[tri[0]] - center_, b = d.points[tri[1]] - center_,
                     c = d.points[tri[2]] - center_;
    const glm::dvec3 cr = glm::cross(b - a, c - a);
    const double area = 0.5 * glm::length(cr);
    if (!(area > minArea)) continue;
    const uint32_t p = d.trianglePatch[t];
    trisOf[p].push_back(static_cast<uint32_t>(t));
    areaNormal[p] += 0.5 * cr;
    patches_[p].area += area;
    patches_[p].centroid += area * (a + b + c) / 3.0;
  }
  for (uint32_t p = 0; p < nPatches; ++p) {
    Patch& P = patches_[p];
    P.reflectance = d.reflectance[p];
    P.emission = d.emission[p];
    P.surfaceId =
        d.surfaceId.empty() ? static_cast<int64_t>(p) : d.surfaceId[p];  // see deriveSurfaces
    P.firstTriangle = static_cast<uint32_t>(triPatch_.size());
    P.triangleCount = static_cast<uint32_t>(trisOf[p].size());
    if (P.triangleCount == 0) {
      ++degeneratePatches_;
      P.area = 0.0;
      P.centroid = glm::dvec3(0.0);
      continue;
    }
    P.centroid /= P.area;
    addTriangles(d, p, trisOf[p], areaNormal[p]);
  }
}

// Recentre on the bounding box of the points the triangles use; returns half
// its largest extent.
glm::dvec3 boundingBoxCentre(const SceneDescription& d, glm::dvec3* halfExtent) {
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (const auto& tri : d.triangles)
    for (uint32_t v : tri) {
      lo = glm::min(lo, d.points[v]);
      hi = glm::max(hi, d.points[v]);
    }
  if (d.triangles.empty()) lo = hi = glm::dvec3(0.0);
  if (halfExtent) *halfExtent = 0.5 * (hi - lo);
  return 0.5 * (lo + hi);
}

double Scene::recentre(const SceneDescription& d) {
  glm::dvec3 half;
  center_ = boundingBoxCentre(d, &half);
  double scale = std::max({half.x, half.y, half.z});
  if (!(scale > 0.0)) scale = 1.0;
  // Areas, powers and their variances are doubles in the input's units.
  if (!(scale < 1e30))
    throw InputError("the points span " + formatValue(2 * scale) +
                     " units; at most 1e30 keeps areas and their variances finite "
                     "(rescale the units)");
  if (!(scale > 1e-30))
    throw InputError("the points span " + formatValue(2 * scale) +
                     " units; at least 1e-30 keeps areas and their variances from underflowing "
                     "(rescale the units)");
  int e = 0;
  std::frexp(scale, &e);
  toTracer_ = std::ldexp(1.0, -e);
  return scale;
}

// Patch p's triangles in the patch-sorted order (vertices, normals, ray
// offsets, area CDF), then its normal and whether it is planar.
void Scene::addTriangles(const SceneDescription& d, uint32_t p, const std::vector<uint32_t>& tris,
                         const glm::dvec3& areaNormal) {
  Patch& P = patches_[p];
  const double len = glm::length(areaNormal);
  // A folded polygon can cancel its own normal: fall back to its largest triangle.
  double cumulative = 0.0;
  double largest = -1.0;
  glm::dvec3 largestNormal(0.0, 0.0, 1.0);
  for (uint32_t t : tris) {
    const auto& tri = d.triangles[t];
    const glm::dvec3 a = d.points[tri[0]] - center_, b = d.points[tri[1]] - center_,
                     c = d.points[tri[2]] - center_;
    const glm::dvec3 cr = glm::cross(b - a, c - a);
    const double area = 0.5 * glm::length(cr);
    triVerts_.push_back({a, b, c});
    triNormal_.push_back(cr / (2.0 * area));
    // Rounding the origin and the vertices to float moves each coordinate
    // by half an ulp of its magnitude, i.e. off the plane by up to
    // sum_i ulp(|x_i|) |n_i|; 8 ulps of that clears it with margin. A
    // millionth of the triangle's size covers Embree's own rounding.
    const glm::dvec3 n = cr / (2.0 * area);
    const glm::dvec3 big = glm::max(glm::abs(a), glm::max(glm::abs(b), glm::abs(c)));
    triOffset_.push_back(8.0 * FLT_EPSILON * glm::dot(big, glm::abs(n)) + 1e-6 * std::sqrt(area));
    triPatch_.push_back(p);
    cumulative += area;
    triCdf_.push_back(cumulative / P.area);
    if (area > largest) {
      largest = area;
      largestNormal = cr / (2.0 * area);
    }
  }
  triCdf_.back() = 1.0;
  P.normal = len > 1e-3 * P.area ? areaNormal / len : largestNormal;
  const double size = std::sqrt(P.area);
  const double plane = glm::dot(P.normal, P.centroid);
  for (uint32_t t = P.firstTriangle; t < P.firstTriangle + P.triangleCount; ++t) {
    bool inPlane = glm::dot(triNormal_[t], P.normal) >= 1.0 - 1e-9;
    for (const auto& v : triVerts_[t])
      inPlane = inPlane && std::abs(glm::dot(P.normal, v) - plane) <= 1e-9 * size;
    P.planar = P.planar && inPlane;
  }
}

void Scene::buildBvh() {
  bvh_ = std::make_unique<Bvh>();
  // Embree's kernels for AVX-512 and for AVX2 round the ray-triangle tests
  // differently: a ray along an edge shared by two triangles can meet
  // either, so the same seed gave different bits on the two kinds of CPU
  // (VisibleSurfaceNeighbours' centre probes in test_checksums.cpp). AVX2 at
  // most: the same bits on any x86-64 CPU that has it (every one since
  // 2015), and for single rays no slower (hemirad_bench_engine_overhead,
  // column avx2_cap_ratio: raw Embree's rays/s with AVX-512 over AVX2 were
  // 0.94-0.99 on one core of an AMD EPYC, furnaces of 48 to 49152 triangles).
  bvh_->device = rtcNewDevice("max_isa=avx2");
  if (!bvh_->device) throw std::runtime_error("Embree: cannot create a device");
  rtcSetDeviceErrorFunction(bvh_->device, embreeError, &bvh_->lastError);
  bvh_->scene = rtcNewScene(bvh_->device);
  rtcSetSceneFlags(bvh_->scene, RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION | RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(bvh_->scene, RTC_BUILD_QUALITY_HIGH);
  const size_t n = triVerts_.size();
  if (n > 0) {
    RTCGeometry geom = rtcNewGeometry(bvh_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * n));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), n));
    if (!v || !idx)
      throwEmbree(bvh_->lastError.empty() ? "Embree: cannot allocate buffers" : bvh_->lastError);
    for (size_t t = 0; t < n; ++t)
      for (int k = 0; k < 3; ++k) {
        for (int c = 0; c < 3; ++c)
          v[9 * t + 3 * k + c] = static_cast<float>(triVerts_[t][k][c] * toTracer_);
        idx[3 * t + k] = static_cast<unsigned>(3 * t + k);
      }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(bvh_->scene, geom);
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(bvh_->scene);
  if (!bvh_->lastError.empty()) throwEmbree(bvh_->lastError);
}

double Scene::totalEmittedPowerSum() const {
  double s = 0.0;
  for (const auto& p : patches_) s += p.area * (p.emission.x + p.emission.y + p.emission.z);
  return options_.twoSided ? 2.0 * s : s;
}

SurfacePoint Scene::samplePoint(uint32_t p, double u0, double u1, double u2) const {
  const Patch& P = patches_[p];
  const auto first = triCdf_.begin() + P.firstTriangle;
  const auto last = first + P.triangleCount;
  auto it = std::upper_bound(first, last, u0);
  if (it == last) --it;
  const auto t = static_cast<uint32_t>(it - triCdf_.begin());
  const auto& tri = triVerts_[t];
  const double s = std::sqrt(u1);
  return {(1.0 - s) * tri[0] + s * (1.0 - u2) * tri[1] + s * u2 * tri[2], t};
}

namespace {
// Collects the distinct patches along a ray and rejects every hit, so that
// traversal visits them all.
struct CountContext {
  RTCIntersectContext base;
  const uint32_t* triPatch;
  uint32_t exclude;
  std::vector<uint32_t>* seen;
};

void countEveryPatch(const RTCFilterFunctionNArguments* args) {
  const auto* ctx = reinterpret_cast<const CountContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const uint32_t p = ctx->triPatch[RTCHitN_primID(args->hit, args->N, i)];
    if (p != ctx->exclude && std::find(ctx->seen->begin(), ctx->seen->end(), p) == ctx->seen->end())
      ctx->seen->push_back(p);
    args->valid[i] = 0;
  }
}
}  // namespace

namespace {
// Collects the patches a short probe crosses within a window of distances.
struct CoincidentContext {
  RTCIntersectContext base;
  const uint32_t* triPatch;
  const glm::dvec3* triNormal;
  glm::dvec3 normal;  ///< the probed triangle's
  bool twoSided;
  uint32_t self;
  float lo, hi;
  uint32_t found;
};

void findCoincident(const RTCFilterFunctionNArguments* args) {
  auto* ctx = reinterpret_cast<CoincidentContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    args->valid[i] = 0;  // reject: traversal goes on
    const float t = RTCRayN_tfar(args->ray, args->N, i);
    const uint32_t prim = RTCHitN_primID(args->hit, args->N, i);
    const uint32_t p = ctx->triPatch[prim];
    if (p == ctx->self || t < ctx->lo || t > ctx->hi || ctx->found != kNoPatch) continue;
    if (ctx->twoSided || glm::dot(ctx->triNormal[prim], ctx->normal) > 0.0) ctx->found = p;
  }
}
}  // namespace

// A ray from just above each triangle's centroid down through it: another
// patch crossed at the triangle's own distance (within the rounding of
// float coordinates) lies on it. One probe a triangle (about 1 s for 10^6).
void Scene::findCoincidentPatches() {
  for (uint32_t t = 0; t < triVerts_.size(); ++t) {
    const uint32_t p = triPatch_[t];
    if (patches_[p].coincidentWith != kNoPatch) continue;
    const auto& v = triVerts_[t];
    const glm::dvec3 c = (v[0] + v[1] + v[2]) / 3.0;
    const double size =
        std::max({glm::length(v[1] - v[0]), glm::length(v[2] - v[1]), glm::length(v[0] - v[2])});
    const double tol = 4.0 * triOffset_[t] + 1e-6 * size;
    const double lift = 2.0 * tol + 1e-4 * size;
    CoincidentContext ctx;
    rtcInitIntersectContext(&ctx.base);
    ctx.base.filter = findCoincident;
    ctx.triPatch = triPatch_.data();
    ctx.triNormal = triNormal_.data();
    ctx.normal = triNormal_[t];
    ctx.twoSided = options_.twoSided;
    ctx.self = p;
    ctx.lo = static_cast<float>((lift - tol) * toTracer_);
    ctx.hi = static_cast<float>((lift + tol) * toTracer_);
    ctx.found = kNoPatch;
    RTCRayHit rh = newRayHit(c + lift * triNormal_[t], -triNormal_[t], toTracer_);
    rh.ray.tfar = static_cast<float>((lift + 2.0 * tol) * toTracer_);
    rtcIntersect1(bvh_->scene, &ctx.base, &rh);
    if (ctx.found == kNoPatch) continue;
    for (const uint32_t q : {p, ctx.found})
      if (patches_[q].coincidentWith == kNoPatch) {
        patches_[q].coincidentWith = q == p ? ctx.found : p;
        ++coincidentPatches_;
      }
  }
}

glm::dvec3 Scene::probeOrigin(uint32_t p) const {
  const Patch& P = patches_[p];
  return P.centroid + probeOffset(P.centroid, P.normal, P.area) * P.normal;
}

uint32_t Scene::countPatchesAlong(const glm::dvec3& origin, const glm::dvec3& dir,
                                  uint32_t excludePatch) const {
  if (triVerts_.empty()) return 0;
  std::vector<uint32_t> seen;
  CountContext ctx;
  rtcInitIntersectContext(&ctx.base);
  ctx.base.filter = countEveryPatch;
  ctx.triPatch = triPatch_.data();
  ctx.exclude = excludePatch;
  ctx.seen = &seen;
  RTCRayHit rh = newRayHit(origin, dir, toTracer_);
  rtcIntersect1(bvh_->scene, &ctx.base, &rh);
  return static_cast<uint32_t>(seen.size());
}

bool Scene::occluded(const glm::dvec3& origin, const glm::dvec3& dir, double distance,
                     uint32_t excludePatch, uint32_t excludeTriangle) const {
  if (triVerts_.empty() || !(distance > 0.0)) return false;
  ExcludeContext ctx;
  initExclude(ctx, triPatch_.data(), excludePatch, excludeTriangle, false);  // back faces block
  RTCRayHit rh = newRayHit(origin, dir, toTracer_);
  rh.ray.tfar = static_cast<float>(distance * toTracer_);
  rtcOccluded1(bvh_->scene, &ctx.base, &rh.ray);
  return rh.ray.tfar < 0.0f;  // Embree sets -inf when something is met
}

Hit Scene::trace(const glm::dvec3& origin, const glm::dvec3& dir, uint32_t excludePatch,
                 uint32_t excludeTriangle) const {
  Hit hit;
  if (triVerts_.empty()) return hit;
  ExcludeContext ctx;
  initExclude(ctx, triPatch_.data(), excludePatch, excludeTriangle, !options_.twoSided);
  RTCRayHit rh = newRayHit(origin, dir, toTracer_);
  rtcIntersect1(bvh_->scene, &ctx.base, &rh);
  const bool front = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  // A front face within float rounding of the nearest back face wins.
  const float tol = 1e-6f * ctx.backDistance;
  if (front && !(rh.ray.tfar > ctx.backDistance + tol)) {
    hit.patch = triPatch_[rh.hit.primID];
    hit.triangle = rh.hit.primID;
    hit.distance = rh.ray.tfar / toTracer_;
    hit.frontFace = true;
  } else if (ctx.backDistance < std::numeric_limits<float>::infinity()) {
    hit.patch = triPatch_[ctx.backPrim];
    hit.triangle = ctx.backPrim;
    hit.distance = ctx.backDistance / toTracer_;
    hit.frontFace = false;
  }
  return hit;
}

}  // namespace hemirad
