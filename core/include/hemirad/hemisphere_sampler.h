// Hemisphere subdivision sampling (Plemenos et al.; shared/seed/): each
// patch's hemisphere is split into spherical triangles by a Criterion, and
// the patch's rays are spread over the leaves by their estimated visual
// complexity, stratified, with weights that keep the estimate unbiased and
// the power of every patch exactly conserved.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hemirad/sampler.h"
#include "hemirad/settings.h"
#include "hemirad/spherical_triangle.h"

namespace hemirad {

constexpr int64_t kSkySurface = INT64_MIN;  ///< what a probe ray that escapes "sees"

/// One leaf of a patch's subdivided hemisphere.
struct HemisphereRegion {
  SphericalTriangle triangle;
  double solidAngle = 0.0;               ///< sr
  double projected = 0.0;                ///< projected solid angle (sums to pi)
  double density = 0.0;                  ///< the criterion's score (patches, surfaces, ...)
  double allocation = 0.0;               ///< share of the complexity-driven rays (sums to 1)
  int level = 0;                         ///< 0: one of the four initial triangles
  int64_t visibleSurface = kSkySurface;  ///< first surface seen towards its centre
};

struct PatchHemisphere {
  std::vector<HemisphereRegion> leaves;  ///< empty: plain cosine sampling
  uint64_t probeRays = 0;                ///< subdivision rays spent on it
};

/// Subdivides one patch's hemisphere and scores its leaves. Must be a pure
/// function of its arguments (patches are built in parallel).
struct SceneDescription;

/// Criterion::sampledLeaves: the sample's mean times the patches that shoot,
/// and its standard error (0 when every one of them was sampled).
struct LeafSample {
  double total = -1.0, standardError = 0.0;
  uint32_t patches = 0;  ///< sampled
};

class Criterion {
 public:
  virtual ~Criterion() = default;
  /// Once per solve, before the patches are built (e.g. a spatial index).
  virtual void prepare(const Scene& scene) { (void)scene; }
  /// The most probe rays build() may trace for one patch; when the next
  /// split would pass it, subdivision stops there (below the initial probes
  /// the patch keeps plain cosine sampling). Set before the builds.
  virtual void setProbeLimit(uint64_t perPatch) { probeLimit_ = perPatch; }
  uint64_t probeLimit() const { return probeLimit_; }
  virtual PatchHemisphere build(const Scene& scene, uint32_t patch) const = 0;
  /// The most leaves build() can give one patch under this probe limit
  /// (whatever the scene: as if every split were taken); 0: the patch keeps
  /// plain cosine sampling. The memory estimate's bound (memory.h).
  virtual uint64_t maxLeaves(uint64_t probeLimit) const = 0;
  /// The leaves build() would give all the patches that can shoot,
  /// estimated from the description alone (no ray tracer) by subdividing an
  /// evenly spread sample of at most `samples` of them (LeafSample). None
  /// (total < 0) when this criterion cannot: its splits need probe rays, or
  /// every split is taken (maxLeaves bounds it then). For the memory
  /// estimate (memory.h).
  virtual LeafSample sampledLeaves(const SceneDescription& scene, uint32_t samples) const {
    (void)scene, (void)samples;
    return {};
  }

 private:
  uint64_t probeLimit_ = UINT64_MAX;
};

/// How the criterion's scores become ray shares (HemisphereOptions::allocation).
/// Values are the Allocation setting's choices (settings.h).
enum class Allocation {
  /// The paper's rule, times each leaf's mean cosine Phi_k / Omega_k. The
  /// paper spreads rays over solid angle (equal rays per leaf, or in
  /// proportion to a score); HemiRad's rays are cosine-distributed, so taken
  /// literally that rule sends the thin leaves along the horizon, which carry
  /// almost no power, as many rays as the leaves near the normal. With the
  /// correction, a leaf's ray density relative to cosine sampling is what the
  /// paper's ray density is relative to uniform sampling: finer or denser
  /// leaves get proportionally more, wherever they are.
  Projected = 0,
  /// The paper's rule as written: equal rays per leaf (adaptive) or in
  /// proportion to the score (regular), whatever the leaf's cosine.
  PerLeaf = 1
};

struct HemisphereOptions {
  Allocation allocation = settingDefault<Allocation>(Setting::Allocation);
  /// Fraction of each patch's rays spread by projected solid angle, i.e. as
  /// plain cosine-weighted sampling spreads them (section 4 of the paper):
  /// no region starves, whatever its complexity.
  double uniformFraction = settingDefault<double>(Setting::UniformFraction);
  /// Upper bound on leaves over all patches (memory: about 150 bytes each).
  uint64_t maxLeaves = 20000000;
};

class HemisphereSampler : public Sampler {
 public:
  /// A split spherical triangle of a patch's subdivision, for leafAt: the
  /// normals of the great circles through its inner edges, each of which
  /// cuts a corner child off (children() order), and its four children,
  /// each the index of a node, or of a leaf with kLeafEntry set.
  struct LookupNode {
    std::array<glm::dvec3, 3> cut{};
    std::array<uint32_t, 4> child{};
  };
  static constexpr uint32_t kLeafEntry = 0x80000000u;

  HemisphereSampler(Strategy strategy, std::unique_ptr<Criterion> criterion,
                    HemisphereOptions options);
  uint64_t prepare(const Scene& scene) override;
  /// Shared equally by the patches that shoot (each patch's share is a
  /// function of the scene alone, so results stay deterministic).
  void setProbeBudget(uint64_t rays) override { probeBudget_ = rays; }
  void beginIteration(const std::vector<uint64_t>& counts, uint32_t stream,
                      const PointSet& points) override;
  void sample(uint32_t patch, uint64_t count, uint64_t begin, uint64_t end, const PointSet& points,
              uint32_t stream, DirectionSample* out) const override;
  /// Number of leaves of the patch's hemisphere (0: not subdivided).
  double complexity(uint32_t patch) const override;
  /// Patches left without a subdivision shoot plain cosine directions.
  bool cosineDistributed(uint32_t patch) const override {
    return patch >= hemispheres_.size() || hemispheres_[patch].leaves.empty();
  }
  /// Rays per projected solid angle of the stratum holding the leaf that
  /// contains `local` (a descent of the patch's subdivision, one level a
  /// step), over the patch's n rays / pi.
  double relativeDensity(uint32_t patch, const glm::dvec3& local) const override;
  /// The leaf of `patch` that contains the direction `local` (z >= 0).
  uint32_t leafAt(uint32_t patch, const glm::dvec3& local) const;

  const PatchHemisphere& hemisphere(uint32_t patch) const { return hemispheres_[patch]; }
  /// Expected rays of each leaf of `patch` in the current iteration (its
  /// stratum's rays shared in proportion to projected solid angle).
  std::vector<double> expectedLeafRays(uint32_t patch) const;
  /// The same summed over every iteration of the solve (zeros: never shot).
  std::vector<double> totalLeafRays(uint32_t patch) const;

 protected:
  /// Allocation weights (sum 1) of the complexity-driven rays; dynamic
  /// strategies override it from what earlier iterations saw.
  virtual double allocation(uint32_t patch, size_t leaf) const;

  /// One patch's strata in the current iteration (see beginIteration).
  struct Strata {
    std::vector<uint32_t> firstLeaf;  ///< stratum g: leaves [firstLeaf[g], firstLeaf[g+1])
    std::vector<uint64_t> rayPrefix;  ///< stratum g: rays [rayPrefix[g], rayPrefix[g+1])
  };
  /// Recompute a patch's cumulative allocation mixture before its next
  /// iteration (dynamic strategies call it when they change an allocation).
  void markAllocationChanged(uint32_t patch) { mixDirty_[patch] = 1; }

  std::unique_ptr<Criterion> criterion_;
  HemisphereOptions options_;
  uint64_t probeBudget_ = UINT64_MAX;
  std::vector<PatchHemisphere> hemispheres_;
  std::vector<Strata> strata_;                          ///< per patch, for the current iteration
  std::vector<std::vector<TriangleSampler>> samplers_;  ///< per patch, per leaf
  /// Per patch, the subdivision as a tree for leafAt (node 0: the four
  /// initial triangles).
  std::vector<std::vector<LookupNode>> trees_;
  std::vector<std::vector<double>> fCum_;    ///< per patch: cumulative f_k (L + 1 entries)
  std::vector<std::vector<double>> mixCum_;  ///< per patch: cumulative mixture m_k
  std::vector<char> mixDirty_;               ///< per patch: mixCum_ must be recomputed
  /// Per patch, a difference array over leaves of rays / f_G of the strata so
  /// far: the expected rays of leaf k are f_k times its prefix sum.
  std::vector<std::vector<double>> rayDensity_;
};

/// Section 2.4's dynamic improvement, for any criterion: after each
/// iteration, each leaf's ratio (distinct patches that received power from
/// its rays) / (rays sent into it) measures how much of the scene the leaf
/// really reaches; the next iteration's allocation is the criterion's times
/// that ratio (a leaf that has had no ray yet takes the mean ratio of those
/// that have; a patch not yet observed uses the criterion's). The allocation
/// of an iteration depends only on earlier iterations, so the estimate stays
/// unbiased; each batch starts afresh, so batches stay independent.
class DynamicHemisphereSampler final : public HemisphereSampler {
 public:
  using HemisphereSampler::HemisphereSampler;
  void beginBatch() override;
  bool observes() const override { return true; }
  void observe(const IterationRays& rays) override;

 protected:
  double allocation(uint32_t patch, size_t leaf) const override;

 private:
  std::vector<std::vector<double>> ratio_;  ///< per patch, per leaf
  std::vector<double> normaliser_;          ///< per patch: sum of base * ratio; 0: unobserved
};

}  // namespace hemirad
