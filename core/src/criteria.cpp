#include "hemirad/criteria.h"

#include <algorithm>
#include <array>
#include <functional>
#include <glm/geometric.hpp>
#include <map>
#include <stdexcept>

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
    const std::array<double, 3> key{local.x, local.y, local.z};
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    const Value v = probe_(glm::normalize(frame_.toWorld(local)));
    cache_.emplace(key, v);
    return v;
  }
  uint64_t rays() const { return cache_.size(); }

 private:
  Frame frame_;
  Probe probe_;
  std::map<std::array<double, 3>, Value> cache_;
};

HemisphereRegion region(const SphericalTriangle& t, int level) {
  HemisphereRegion r;
  r.triangle = t;
  r.level = level;
  r.solidAngle = t.solidAngle();
  r.projected = t.projectedSolidAngle();
  return r;
}

// Depth-first subdivision of the four initial triangles: `split` decides
// from a triangle's vertex values, `score` gives a leaf its density.
template <class Value, class Split, class Score>
std::vector<HemisphereRegion> subdivide(ProbeCache<Value>& probe, int maxLevel, Split split,
                                        Score score) {
  std::vector<HemisphereRegion> leaves;
  std::function<void(const SphericalTriangle&, int)> visit = [&](const SphericalTriangle& t,
                                                                 int level) {
    const std::array<Value, 3> v{probe(t.a), probe(t.b), probe(t.c)};
    if (level < maxLevel && split(v)) {
      for (const auto& c : t.children()) visit(c, level + 1);
      return;
    }
    HemisphereRegion r = region(t, level);
    score(v, r);
    leaves.push_back(r);
  };
  for (const auto& t : initialHemisphere()) visit(t, 0);
  return leaves;
}

void equalAllocation(std::vector<HemisphereRegion>& leaves) {
  for (auto& r : leaves) r.allocation = 1.0 / static_cast<double>(leaves.size());
}

void checkOptions(const CriterionOptions& o) {
  if (o.maxLevel < 0 || o.maxLevel > 10)
    throw std::invalid_argument("MaxLevel is " + std::to_string(o.maxLevel) +
                                "; it must be in [0, 10]");
}

class LocalDensity final : public Criterion {
 public:
  explicit LocalDensity(const CriterionOptions& o) : o_(o) { checkOptions(o); }
  std::string name() const override { return "LocalDensity"; }
  PatchHemisphere build(const Scene& scene, uint32_t p, const Philox4x32&) const override {
    const glm::dvec3 origin = scene.probeOrigin(p);
    ProbeCache<double> probe(Frame(scene.patch(p).normal), [&](const glm::dvec3& dir) {
      return static_cast<double>(scene.countPatchesAlong(origin, dir, p));
    });
    auto mean = [](const std::array<double, 3>& v) { return (v[0] + v[1] + v[2]) / 3.0; };
    const bool regular = o_.subdivision == Subdivision::Regular;
    const double threshold = o_.densityThreshold;
    PatchHemisphere h;
    h.leaves = subdivide(
        probe, o_.maxLevel,
        [&](const std::array<double, 3>& v) { return regular || mean(v) > threshold; },
        [&](const std::array<double, 3>& v, HemisphereRegion& r) { r.density = mean(v); });
    if (regular) {
      // Rays in proportion to density; a hemisphere that sees nothing keeps
      // the cosine share.
      double sum = 0.0;
      for (const auto& r : h.leaves) sum += r.density;
      for (auto& r : h.leaves) r.allocation = sum > 0.0 ? r.density / sum : r.projected / kPi;
    } else {
      equalAllocation(h.leaves);
    }
    h.probeRays = probe.rays();
    return h;
  }

 private:
  CriterionOptions o_;
};

class VisibleSurface final : public Criterion {
 public:
  explicit VisibleSurface(const CriterionOptions& o) : o_(o) { checkOptions(o); }
  std::string name() const override { return "VisibleSurface"; }
  PatchHemisphere build(const Scene& scene, uint32_t p, const Philox4x32&) const override {
    const glm::dvec3 origin = scene.probeOrigin(p);
    ProbeCache<int64_t> probe(Frame(scene.patch(p).normal), [&](const glm::dvec3& dir) {
      const Hit hit = scene.trace(origin, dir, p);
      return hit.patch == kNoPatch ? kSkySurface : scene.patch(hit.patch).surfaceId;
    });
    auto distinct = [](const std::array<int64_t, 3>& v) {
      return 1 + (v[1] != v[0]) + (v[2] != v[0] && v[2] != v[1]);
    };
    PatchHemisphere h;
    h.leaves = subdivide(
        probe, o_.maxLevel, [&](const std::array<int64_t, 3>& v) { return distinct(v) > 1; },
        [&](const std::array<int64_t, 3>& v, HemisphereRegion& r) {
          r.density = distinct(v);
          r.visibleSurface = v[0];
        });
    equalAllocation(h.leaves);
    h.probeRays = probe.rays();
    return h;
  }

 private:
  CriterionOptions o_;
};

}  // namespace

std::unique_ptr<Criterion> makeLocalDensityCriterion(const CriterionOptions& options) {
  return std::make_unique<LocalDensity>(options);
}

std::unique_ptr<Criterion> makeVisibleSurfaceCriterion(const CriterionOptions& options) {
  return std::make_unique<VisibleSurface>(options);
}

}  // namespace hemirad
