#include "hemirad/criteria.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <glm/geometric.hpp>
#include <stdexcept>
#include <unordered_map>

#include "hemirad/centroid_tree.h"
#include "hemirad/hemisphere_neighbours.h"
#include "hemirad/sampling.h"
#include "hemirad/scene.h"

namespace hemirad {
namespace {

// Probe values of one patch's hemisphere, cached by direction: subdivided
// triangles share their vertices (the same midpoint computation gives the
// same bits), so each vertex is traced once.
template <class Value>
class ProbeCache {
 public:
  using Probe = std::function<Value(const glm::dvec3& world)>;
  ProbeCache(const Frame& frame, Probe probe) : frame_(frame), probe_(std::move(probe)) {}
  Value operator()(const glm::dvec3& local) {
    const Key key{local.x, local.y, local.z};
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    const Value v = probe_(glm::normalize(frame_.toWorld(local)));
    cache_.emplace(key, v);
    return v;
  }
  uint64_t rays() const { return cache_.size(); }

 private:
  using Key = std::array<double, 3>;
  // Hash of the three coordinates' bits (keys are compared exactly, as the
  // same midpoint computation gives the same bits).
  struct KeyHash {
    size_t operator()(const Key& k) const {
      uint64_t h = 0x9e3779b97f4a7c15ull;
      for (double x : k) {
        x += 0.0;  // -0 and +0 compare equal: one hash
        uint64_t b;
        std::memcpy(&b, &x, sizeof b);
        h ^= b + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
      }
      return static_cast<size_t>(h);
    }
  };
  Frame frame_;
  Probe probe_;
  std::unordered_map<Key, Value, KeyHash> cache_;
};

HemisphereRegion region(const SphericalTriangle& t, int level) {
  HemisphereRegion r;
  r.triangle = t;
  r.level = level;
  r.solidAngle = t.solidAngle();
  r.projected = t.projectedSolidAngle();
  return r;
}

// Probes of the four initial triangles' vertices (the pole and four
// equator points): a patch whose probe limit is below this keeps plain
// cosine sampling.
constexpr uint64_t kInitialProbes = 5;

// Depth-first subdivision of the four initial triangles: `split` decides
// from a triangle's vertex values, `score` gives a leaf its density. A split
// traces at most three new probes (the edge midpoints); none is made that
// could pass `limit`.
template <class Value, class Split, class Score>
std::vector<HemisphereRegion> subdivide(ProbeCache<Value>& probe, int maxLevel, uint64_t limit,
                                        Split split, Score score) {
  std::vector<HemisphereRegion> leaves;
  std::function<void(const SphericalTriangle&, int)> visit = [&](const SphericalTriangle& t,
                                                                 int level) {
    const std::array<Value, 3> v{probe(t.a), probe(t.b), probe(t.c)};
    if (level < maxLevel && probe.rays() + 3 <= limit && split(v)) {
      const auto children = t.children();
      // Trace the three midpoints now, so that the limit seen by the first
      // child already counts what its siblings need.
      for (const auto& c : children) probe(c.a), probe(c.b), probe(c.c);
      for (const auto& c : children) visit(c, level + 1);
      return;
    }
    HemisphereRegion r = region(t, level);
    score(v, r);
    leaves.push_back(r);
  };
  const auto initial = initialHemisphere();
  for (const auto& t : initial) probe(t.a), probe(t.b), probe(t.c);  // kInitialProbes
  for (const auto& t : initial) visit(t, 0);
  return leaves;
}

// Leaves of the complete subdivision to maxLevel: 4^(maxLevel + 1).
uint64_t completeLeaves(int maxLevel) { return uint64_t{1} << (2 * (maxLevel + 1)); }

// Vertex probes of the complete subdivision: the half sphere triangulated
// into F = 4^(L+1) faces with B = 4 * 2^L edges on the equator has
// E = (3F + B) / 2 edges and (Euler, a disc) V = 1 + E - F vertices.
uint64_t completeVertexProbes(int maxLevel) {
  const uint64_t f = completeLeaves(maxLevel), b = uint64_t{4} << maxLevel;
  return 1 + (3 * f + b) / 2 - f;
}

// The most leaves subdivide() gives under `limit` probes: every split taken,
// so that only MaxLevel and the limit stop it (probes all alike).
uint64_t vertexSubdivisionLeaves(int maxLevel, uint64_t limit) {
  if (limit < kInitialProbes) return 0;
  if (limit >= completeVertexProbes(maxLevel)) return completeLeaves(maxLevel);
  ProbeCache<int> probe(Frame(glm::dvec3(0, 0, 1)), [](const glm::dvec3&) { return 0; });
  return subdivide(
             probe, maxLevel, limit, [](const std::array<int, 3>&) { return true; },
             [](const std::array<int, 3>&, HemisphereRegion&) {})
      .size();
}

void equalAllocation(std::vector<HemisphereRegion>& leaves) {
  for (auto& r : leaves) r.allocation = 1.0 / static_cast<double>(leaves.size());
}

// Visible-surface criteria: equal rays per leaf, except that a leaf whose
// probes all escaped (it sees only the sky, as far as the probes tell) has no
// visual complexity and keeps only the UniformFraction share: rays that
// leave the scene carry power to no patch, so they inform no estimate. (An
// object the probes missed is still sampled, through that share and through
// the stratum merging of HemisphereSampler: the estimate stays unbiased.)
// Nothing but sky: cosine shares.
void surfaceAllocation(std::vector<HemisphereRegion>& leaves) {
  size_t seen = 0;
  for (const auto& r : leaves) seen += r.density > 0.0;
  for (auto& r : leaves)
    r.allocation =
        seen == 0 ? r.projected / kPi : (r.density > 0.0 ? 1.0 / static_cast<double>(seen) : 0.0);
}

// Regular: rays in proportion to density (a hemisphere that sees nothing
// keeps the cosine share); adaptive: equal rays per leaf.
void densityAllocation(std::vector<HemisphereRegion>& leaves, bool regular) {
  if (!regular) return equalAllocation(leaves);
  double sum = 0.0;
  for (const auto& r : leaves) sum += r.density;
  for (auto& r : leaves) r.allocation = sum > 0.0 ? r.density / sum : r.projected / kPi;
}

// Auto's importance of a direction: how much a ray that way lowers the
// area-weighted relative error of the radiosity. Patch i's rays reaching j
// with density rho (relative to cosine sampling) add to j's relative
// variance in proportion to P_ij / (A_j B_j^2 rho), P_ij the form factor;
// for a fixed number of rays the sum over j weighted by A_j is least for
// rho_j proportional to 1 / (B_j sqrt(A_j)), whatever the shooter. Before
// the solve B is unknown, so the importance is 1 / sqrt(A_j): small patches
// need denser rays for the same relative error, large ones fewer; a ray that
// escapes or meets a back face informs no radiosity (importance 0).
struct Seen {
  int64_t surface = kSkySurface;
  double importance = 0.0;
};

Seen seenAlong(const Scene& scene, const glm::dvec3& origin, const glm::dvec3& dir,
               uint32_t patch) {
  const Hit hit = scene.trace(origin, dir, patch);
  if (hit.patch == kNoPatch) return {};
  const Patch& P = scene.patch(hit.patch);
  return {P.surfaceId, hit.frontFace && P.area > 0.0 ? 1.0 / std::sqrt(P.area) : 0.0};
}

// The surface a probe from `origin` sees first (kSkySurface when it escapes).
int64_t surfaceSeen(const Scene& scene, const glm::dvec3& origin, const glm::dvec3& dir,
                    uint32_t patch) {
  return seenAlong(scene, origin, dir, patch).surface;
}

// How many different surfaces three probes saw (1 to 3).
int distinctSurfaces(int64_t a, int64_t b, int64_t c) { return 1 + (b != a) + (c != a && c != b); }

void checkOptions(const CriterionOptions& o) {
  std::string error = rangeError(Setting::MaxLevel, o.maxLevel);
  if (error.empty()) error = rangeError(Setting::DensityThreshold, o.densityThreshold);
  if (!error.empty()) throw std::invalid_argument(error);
}

class LocalDensity final : public Criterion {
 public:
  explicit LocalDensity(const CriterionOptions& o) : o_(o) { checkOptions(o); }
  PatchHemisphere build(const Scene& scene, uint32_t p) const override {
    if (probeLimit() < kInitialProbes) return {};
    const glm::dvec3 origin = scene.probeOrigin(p);
    ProbeCache<double> probe(Frame(scene.patch(p).normal), [&](const glm::dvec3& dir) {
      return static_cast<double>(scene.countPatchesAlong(origin, dir, p));
    });
    auto mean = [](const std::array<double, 3>& v) { return (v[0] + v[1] + v[2]) / 3.0; };
    const bool regular = o_.subdivision == Subdivision::Regular;
    const double threshold = o_.densityThreshold;
    PatchHemisphere h;
    h.leaves = subdivide(
        probe, o_.maxLevel, probeLimit(),
        [&](const std::array<double, 3>& v) { return regular || mean(v) > threshold; },
        [&](const std::array<double, 3>& v, HemisphereRegion& r) { r.density = mean(v); });
    // Adaptive: equal rays per leaf, bar leaves whose probes crossed nothing.
    if (regular)
      densityAllocation(h.leaves, true);
    else
      surfaceAllocation(h.leaves);
    h.probeRays = probe.rays();
    return h;
  }
  uint64_t maxLeaves(uint64_t limit) const override {
    return vertexSubdivisionLeaves(o_.maxLevel, limit);
  }

 private:
  CriterionOptions o_;
};

// GlobalDensity's subdivision of the hemisphere of a patch at `origin` with
// this normal: splits a spherical triangle while its pyramid holds more
// than DensityThreshold centroids (every one when regular), down to
// MaxLevel; onLeaf(triangle, level, count) for each leaf, in order.
template <class OnLeaf>
void globalDensityLeaves(const CentroidTree& tree, const CriterionOptions& o,
                         const glm::dvec3& origin, const glm::dvec3& normal, uint32_t patch,
                         OnLeaf&& onLeaf) {
  const Frame frame(normal);
  const bool regular = o.subdivision == Subdivision::Regular;
  std::function<void(const SphericalTriangle&, int)> visit = [&](const SphericalTriangle& t,
                                                                 int level) {
    const double count = tree.countInPyramid(origin, frame.toWorld(t.a), frame.toWorld(t.b),
                                             frame.toWorld(t.c), patch);
    if (level < o.maxLevel && (regular || count > o.densityThreshold)) {
      for (const auto& c : t.children()) visit(c, level + 1);
      return;
    }
    onLeaf(t, level, count);
  };
  for (const auto& t : initialHemisphere()) visit(t, 0);
}

// What sampledLeaves reads of a description: each patch's area-weighted
// centroid and normal and whether it can shoot, as the Scene computes them
// (in its recentred coordinates, so that the counts are the build's), bar
// its fallback normal for folded polygons and its area threshold.
struct DescribedPatches {
  std::vector<glm::dvec3> centroid, normal;
  std::vector<double> area;
  std::vector<uint32_t> shooting;
};

DescribedPatches describePatches(const SceneDescription& d) {
  const size_t n = d.reflectance.size();
  DescribedPatches out;
  out.centroid.assign(n, glm::dvec3(0.0));
  out.normal.assign(n, glm::dvec3(0.0));
  out.area.assign(n, 0.0);
  const glm::dvec3 centre = boundingBoxCentre(d);
  for (size_t t = 0; t < d.triangles.size() && t < d.trianglePatch.size(); ++t) {
    const uint32_t p = d.trianglePatch[t];
    if (p >= n) continue;
    const auto& tri = d.triangles[t];
    const glm::dvec3 a = d.points[tri[0]] - centre, b = d.points[tri[1]] - centre,
                     c = d.points[tri[2]] - centre;
    const glm::dvec3 cr = glm::cross(b - a, c - a);
    const double area = 0.5 * glm::length(cr);
    if (!(area > 0.0)) continue;
    out.normal[p] += 0.5 * cr;
    out.area[p] += area;
    out.centroid[p] += area * (a + b + c) / 3.0;
  }
  for (uint32_t p = 0; p < n; ++p) {
    if (!(out.area[p] > 0.0)) continue;
    out.centroid[p] /= out.area[p];
    const double len = glm::length(out.normal[p]);
    out.normal[p] = len > 0.0 ? out.normal[p] / len : glm::dvec3(0.0, 0.0, 1.0);
    if (canShoot(true, p < d.emission.size() ? d.emission[p] : glm::dvec3(0.0), d.reflectance[p]))
      out.shooting.push_back(p);
  }
  return out;
}

// The sample's mean and standard error (with the finite-population
// correction: a sample of every patch is exact), times the population.
LeafSample sampleTotal(const std::vector<double>& sample, size_t population) {
  const double k = static_cast<double>(sample.size()), n = static_cast<double>(population);
  double sum = 0.0, m2 = 0.0;
  for (double x : sample) sum += x;
  const double mean = sum / k;
  for (double x : sample) m2 += (x - mean) * (x - mean);
  const double variance = k > 1.0 ? m2 / (k - 1.0) : 0.0;
  return {sum * (n / k), n * std::sqrt(variance / k * std::max(0.0, 1.0 - k / n)),
          static_cast<uint32_t>(sample.size())};
}

class GlobalDensity final : public Criterion {
 public:
  explicit GlobalDensity(const CriterionOptions& o) : o_(o) { checkOptions(o); }
  void prepare(const Scene& scene) override {
    std::vector<glm::dvec3> points;
    std::vector<uint32_t> ids;
    for (uint32_t p = 0; p < scene.patchCount(); ++p) {
      if (scene.patch(p).triangleCount == 0) continue;
      points.push_back(scene.patch(p).centroid);
      ids.push_back(p);
    }
    tree_ = std::make_unique<CentroidTree>(std::move(points), std::move(ids));
  }
  PatchHemisphere build(const Scene& scene, uint32_t p) const override {
    PatchHemisphere h;
    globalDensityLeaves(*tree_, o_, scene.probeOrigin(p), scene.patch(p).normal, p,
                        [&](const SphericalTriangle& t, int level, double count) {
                          HemisphereRegion r = region(t, level);
                          r.density = count;
                          h.leaves.push_back(r);
                        });
    densityAllocation(h.leaves, o_.subdivision == Subdivision::Regular);
    return h;
  }
  /// No probe rays (centroid counts): the limit does not bound it.
  uint64_t maxLeaves(uint64_t) const override { return completeLeaves(o_.maxLevel); }
  /// Centroids are all it needs: the sample is subdivided as build() would.
  LeafSample sampledLeaves(const SceneDescription& d, uint32_t samples) const override {
    if (o_.subdivision == Subdivision::Regular || o_.maxLevel == 0 || samples == 0) return {};
    const DescribedPatches patches = describePatches(d);
    const size_t n = patches.shooting.size();
    if (n == 0) return {0.0, 0.0, 0};
    std::vector<glm::dvec3> points;
    std::vector<uint32_t> ids;
    for (uint32_t p = 0; p < patches.area.size(); ++p)
      if (patches.area[p] > 0.0) {
        points.push_back(patches.centroid[p]);
        ids.push_back(p);
      }
    const CentroidTree tree(std::move(points), std::move(ids));
    // Evenly spread over the shooting patches (in mesh order: every surface
    // in proportion), each subdivided on its own thread.
    const size_t k = std::min<size_t>(n, samples);
    std::vector<double> leaves(k, 0.0);
    tbb::parallel_for(size_t{0}, k, [&](size_t i) {
      const uint32_t p = patches.shooting[(2 * i + 1) * n / (2 * k)];
      const glm::dvec3 c = patches.centroid[p], nrm = patches.normal[p];
      const glm::dvec3 origin = c + probeOffset(c, nrm, patches.area[p]) * nrm;
      globalDensityLeaves(tree, o_, origin, nrm, p,
                          [&](const SphericalTriangle&, int, double) { leaves[i] += 1.0; });
    });
    return sampleTotal(leaves, n);
  }

 private:
  CriterionOptions o_;
  std::unique_ptr<CentroidTree> tree_;
};

class VisibleSurface final : public Criterion {
 public:
  explicit VisibleSurface(const CriterionOptions& o) : o_(o) { checkOptions(o); }
  PatchHemisphere build(const Scene& scene, uint32_t p) const override {
    if (probeLimit() < kInitialProbes) return {};
    const glm::dvec3 origin = scene.probeOrigin(p);
    ProbeCache<int64_t> probe(Frame(scene.patch(p).normal), [&](const glm::dvec3& dir) {
      return surfaceSeen(scene, origin, dir, p);
    });
    auto distinct = [](const std::array<int64_t, 3>& v) {
      return distinctSurfaces(v[0], v[1], v[2]);
    };
    auto skyOnly = [](const std::array<int64_t, 3>& v) {
      return v[0] == kSkySurface && v[1] == kSkySurface && v[2] == kSkySurface;
    };
    PatchHemisphere h;
    h.leaves = subdivide(
        probe, o_.maxLevel, probeLimit(),
        [&](const std::array<int64_t, 3>& v) { return distinct(v) > 1; },
        [&](const std::array<int64_t, 3>& v, HemisphereRegion& r) {
          r.density = skyOnly(v) ? 0.0 : distinct(v);
          r.visibleSurface = v[0];
        });
    surfaceAllocation(h.leaves);
    h.probeRays = probe.rays();
    return h;
  }
  uint64_t maxLeaves(uint64_t limit) const override {
    return vertexSubdivisionLeaves(o_.maxLevel, limit);
  }

 private:
  CriterionOptions o_;
};

class VisibleSurfaceNeighbours final : public Criterion {
 public:
  explicit VisibleSurfaceNeighbours(const CriterionOptions& o) : o_(o) { checkOptions(o); }
  PatchHemisphere build(const Scene& scene, uint32_t p) const override {
    if (probeLimit() < 4) return {};  // the four initial zones' centres
    const glm::dvec3 origin = scene.probeOrigin(p);
    ProbeCache<int64_t> probe(Frame(scene.patch(p).normal), [&](const glm::dvec3& dir) {
      return surfaceSeen(scene, origin, dir, p);
    });
    struct Zone {
      SphericalTriangle t;
      int level;
      int64_t surface;
    };
    std::vector<Zone> zones;
    for (const auto& t : initialHemisphere()) zones.push_back({t, 0, probe(t.centroidDirection())});
    auto neighbours = [&] {
      std::vector<SphericalTriangle> tris;
      for (const auto& z : zones) tris.push_back(z.t);
      return findEdgeNeighbours(tris);
    };
    for (int level = 0; level < o_.maxLevel; ++level) {
      const auto nb = neighbours();
      std::vector<Zone> next;
      bool split = false;
      for (size_t i = 0; i < zones.size(); ++i) {
        // A split probes its four children's centres; none may pass the limit.
        const bool differs = zones[i].level == level && probe.rays() + 4 <= probeLimit() &&
                             std::any_of(nb[i].begin(), nb[i].end(), [&](const Neighbour& n) {
                               return zones[n.leaf].surface != zones[i].surface;
                             });
        if (!differs) {
          next.push_back(zones[i]);
          continue;
        }
        split = true;
        for (const auto& c : zones[i].t.children())
          next.push_back({c, level + 1, probe(c.centroidDirection())});
      }
      zones.swap(next);
      if (!split) break;
    }
    const auto nb = neighbours();
    PatchHemisphere h;
    for (size_t i = 0; i < zones.size(); ++i) {
      HemisphereRegion r = region(zones[i].t, zones[i].level);
      std::vector<int64_t> seen{zones[i].surface};
      for (const auto& n : nb[i]) seen.push_back(zones[n.leaf].surface);
      std::sort(seen.begin(), seen.end());
      const auto distinct = std::unique(seen.begin(), seen.end()) - seen.begin();
      const bool skyOnly = distinct == 1 && seen[0] == kSkySurface;
      r.density = skyOnly ? 0.0 : static_cast<double>(distinct);
      r.visibleSurface = zones[i].surface;
      h.leaves.push_back(r);
    }
    surfaceAllocation(h.leaves);
    h.probeRays = probe.rays();
    return h;
  }
  /// The four initial zones' centres, then three more leaves a split for at
  /// least three new centres (the middle child's is its parent's).
  uint64_t maxLeaves(uint64_t limit) const override {
    if (limit < 4) return 0;
    return std::min(completeLeaves(o_.maxLevel), 4 + 3 * ((limit - 4) / 3));
  }

 private:
  CriterionOptions o_;
};

class Auto final : public Criterion {
 public:
  explicit Auto(const CriterionOptions& o) : o_(o) { checkOptions(o); }
  PatchHemisphere build(const Scene& scene, uint32_t p) const override {
    // Auto's probes for a patch: at most 1/kProbeShare of its probe limit,
    // i.e. 1/16 of the rays a patch shoots on average. A subdivision can
    // only save part of its own patch's rays, and most patches shoot little
    // (on the Cornell box at resolution 4 the patches the pilot subdivides
    // carry 0.8% of the power), so with few rays per patch a subdivision's
    // fixed cost (its probes and leaves) outweighs what it saves: bench/
    // paired.py measured Auto 1.2x slower than Uniform to equal error at
    // 1e5 rays there with the whole limit. Too few for the pilot: cosine.
    const uint64_t limit = probeLimit() / kProbeShare;
    if (limit < kInitialProbes + kPilot) return {};
    const glm::dvec3 origin = scene.probeOrigin(p);
    const Frame frame(scene.patch(p).normal);
    ProbeCache<Seen> probe(frame,
                           [&](const glm::dvec3& dir) { return seenAlong(scene, origin, dir, p); });
    // The pilot: the pole and the centres of the four initial triangles.
    std::array<Seen, kPilot> pilot;
    pilot[0] = probe(glm::dvec3(0, 0, 1));
    const auto initial = initialHemisphere();
    for (size_t k = 0; k < initial.size(); ++k)
      pilot[k + 1] = probe(initial[k].centroidDirection());
    if (!worthSubdividing(pilot)) {
      PatchHemisphere h;  // no leaves: plain cosine sampling
      h.probeRays = probe.rays();
      return h;
    }
    // VisibleSurface's subdivision (split where the vertices see different
    // surfaces); each leaf's share is its mean importance at its vertices
    // times its solid angle, which the Projected allocation turns into a ray
    // density, relative to cosine sampling, proportional to the importance.
    auto distinct = [](const std::array<Seen, 3>& v) {
      return distinctSurfaces(v[0].surface, v[1].surface, v[2].surface);
    };
    PatchHemisphere h;
    h.leaves = subdivide(
        probe, o_.maxLevel, limit, [&](const std::array<Seen, 3>& v) { return distinct(v) > 1; },
        [&](const std::array<Seen, 3>& v, HemisphereRegion& r) {
          r.density = (v[0].importance + v[1].importance + v[2].importance) / 3.0;
          r.visibleSurface = v[0].surface;
        });
    double sum = 0.0;
    for (const auto& r : h.leaves) sum += r.density * r.solidAngle;
    for (auto& r : h.leaves)
      r.allocation = sum > 0.0 ? r.density * r.solidAngle / sum : r.projected / kPi;
    h.probeRays = probe.rays();
    return h;
  }
  /// VisibleSurface's under its share of the limit, less the pilot's four
  /// centres (its pole is a vertex probe of the subdivision too).
  uint64_t maxLeaves(uint64_t probeLimit) const override {
    const uint64_t limit = probeLimit / kProbeShare;
    if (limit < kInitialProbes + kPilot) return 0;
    return vertexSubdivisionLeaves(o_.maxLevel, limit - (kPilot - 1));
  }

 private:
  static constexpr size_t kPilot = 5;
  static constexpr uint64_t kProbeShare = 8;
  // Whether the pilot promises a saving that repays the hemisphere sampling:
  // the patches it reaches differ in importance by 4x or more (in area by
  // 16x or more). Measured, smaller contrasts gain under 10% in MSE at equal
  // rays (the Cornell box's blocks against its walls, 11x in area), less
  // than the sampling costs. A pilot that mostly escapes used to subdivide
  // too (cosine sampling wastes those rays on the sky), but with every
  // other default on (Sobol points, bidirectional transfers, direct light,
  // the control variate) that lost at all six points measured on the three
  // open bench scenes: 1.3-2.3x Uniform's time to equal error, the MSE no
  // better and the spherical-triangle sampling 1.3-1.8x the cost of a
  // cosine direction (bench/results/variance_g.md). Otherwise the patch
  // keeps plain cosine sampling: it then costs Uniform plus the pilot.
  static bool worthSubdividing(const std::array<Seen, kPilot>& pilot) {
    double lo = INFINITY, hi = 0.0;
    for (const auto& s : pilot) {
      if (s.importance <= 0.0) continue;
      lo = std::min(lo, s.importance);
      hi = std::max(hi, s.importance);
    }
    return hi > 0.0 && hi >= 4.0 * lo;
  }
  CriterionOptions o_;
};

}  // namespace

std::unique_ptr<Criterion> makeAutoCriterion(const CriterionOptions& options) {
  return std::make_unique<Auto>(options);
}

std::unique_ptr<Criterion> makeVisibleSurfaceNeighboursCriterion(const CriterionOptions& options) {
  return std::make_unique<VisibleSurfaceNeighbours>(options);
}

std::unique_ptr<Criterion> makeLocalDensityCriterion(const CriterionOptions& options) {
  return std::make_unique<LocalDensity>(options);
}

std::unique_ptr<Criterion> makeGlobalDensityCriterion(const CriterionOptions& options) {
  return std::make_unique<GlobalDensity>(options);
}

std::unique_ptr<Criterion> makeVisibleSurfaceCriterion(const CriterionOptions& options) {
  return std::make_unique<VisibleSurface>(options);
}

}  // namespace hemirad
