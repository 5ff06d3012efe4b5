// What a solve needs in memory, estimated from the scene before anything big
// is built, and the message that refuses a solve that would not fit: what it
// would need, the limit, and what to change (only changes that would lower
// the estimate for these settings).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hemirad/criteria.h"
#include "hemirad/hemisphere_sampler.h"
#include "hemirad/scene.h"
#include "hemirad/solver.h"
#include "hemirad/strategy.h"

namespace hemirad {

/// What of the settings the estimate depends on (memoryPlan() makes it).
struct MemoryPlan {
  /// The strategy's criterion (null: no subdivision), asked for its most
  /// leaves per patch under the probe limit (Criterion::maxLeaves).
  std::shared_ptr<const Criterion> criterion;
  /// The same criterion at MaxLevel - 1 (null at MaxLevel 0): whether a
  /// lower MaxLevel would lower the estimate.
  std::shared_ptr<const Criterion> coarser;
  bool dynamic = false;  ///< the strategy logs each iteration's rays (the *Dynamic samplers)
  int maxLevel = 0;
  uint64_t maxLeaves = HemisphereOptions{}.maxLeaves;  ///< the sampler's cap over all patches
  uint64_t probeBudget = 0;   ///< probe rays of the solve, shared by the patches that shoot
  uint64_t raysPerBatch = 0;  ///< bound of one iteration's rays
  uint32_t batches = 0;
  bool hemispheres() const { return criterion != nullptr; }
};

/// The plan of a solve with these settings. Throws std::invalid_argument for
/// a strategy that is not in the table (or options its criterion rejects).
MemoryPlan memoryPlan(Strategy strategy, const CriterionOptions& criterion,
                      const HemisphereOptions& hemisphere, const SolverOptions& solver);

/// What the estimate reads of a scene: counts only, so that a caller can
/// estimate from its input before the engine's scene exists.
struct MemoryCounts {
  uint64_t triangles = 0, points = 0, patches = 0;
  uint64_t shooting = 0;  ///< patches that can shoot (at most `patches`)
};
/// The counts of a description; shooting: canShoot with any triangle
/// (degenerate ones count, which only overestimates).
MemoryCounts memoryCounts(const SceneDescription& scene);

// Bytes, measured (bench/memory.py, bench/results/memory.md: the filter's
// peak resident memory over the process just before it, one thread) or
// from the types; each says which.
/// Per triangle: the engine's triangle data (116 B), Embree's copies of the
/// vertices and indices and its high-quality BVH with spatial splits
/// (160 B), the description (16 B).
inline constexpr double kBytesPerTriangle = 116.0 + 160.0 + 16.0;
inline constexpr double kBytesPerPoint = 24.0;  ///< the description's dvec3
/// Per patch: its record, materials, the filter's output arrays and their
/// smooth-shaded point copies (700 B: measured, Uniform's solve peak grows by
/// 1500-1600 B a patch from 1e4 to 1e6 triangles, of which 2 triangles,
/// a point and the solver's 310 B above), and the solver's per-batch and
/// result state (310 B).
inline constexpr double kSceneBytesPerPatch = 700.0, kSolverBytesPerPatch = 310.0;
/// Whatever the mesh: the engine's code paged in, Embree's device and TBB's
/// workers (measured: Uniform's solve peak at 950 triangles, 3.4 MiB, less
/// the per-element bytes, is 2.7 MiB on one thread).
inline constexpr double kFixedBytes = 3.0 * (1 << 20);

/// What one hemisphere leaf costs: its region, its TriangleSampler and the
/// samplers' per-leaf arrays (cumulative shares, mixture, ray density, the
/// dynamic ratio) and its share of the lookup tree (a node for at most
/// every three leaves), rounded up to 16 bytes, from the types themselves
/// so that it stays true when they change (512 B with g++ 12 on x86_64);
/// plus 48 B measured: 548-560 B a leaf at 7 and at 201 leaves a patch
/// (bench/results/memory.md), the slack of the vectors grown a leaf at a
/// time and the allocator's headers.
inline constexpr double kBytesPerLeaf =
    static_cast<double>((sizeof(HemisphereRegion) + sizeof(TriangleSampler) + 4 * sizeof(double) +
                         (sizeof(HemisphereSampler::LookupNode) + 2) / 3 + 15) /
                            16 * 16 +
                        48);

/// Per patch of a subdividing strategy, with leaves or not, from the types:
/// its PatchHemisphere, its strata (two vectors) and the sampler's five
/// other per-patch vectors and flag, and the heap blocks of the two that
/// always hold an entry and of a shooting patch's strata (4 x 32 B, glibc's
/// smallest chunk).
inline constexpr double kHemisphereBytesPerPatch =
    static_cast<double>(sizeof(PatchHemisphere) + 7 * sizeof(std::vector<double>) + 1 + 4 * 32);

/// Bytes a solve needs, estimated conservatively:
/// - scene: kFixedBytes, kBytesPerTriangle, kBytesPerPoint, kSceneBytesPerPatch;
/// - solver: kSolverBytesPerPatch;
/// - hemispheres (strategies that subdivide): kHemisphereBytesPerPatch per
///   patch and kBytesPerLeaf per leaf for at
///   most Criterion::maxLeaves(probe limit) leaves per patch that can shoot
///   (the probe limit: Rays / 2 shared by those patches; the complete
///   subdivision, 4^(MaxLevel+1), when the probes do not bound it), capped
///   at the sampler's leaf limit; the *Dynamic strategies also log 8 B per
///   ray of an iteration (at most Rays / Batches).
/// Splitting everywhere reaches the leaf bound; an adaptive criterion
/// usually stays below.
struct MemoryEstimate {
  double scene = 0.0, solver = 0.0;
  double hemispheres = 0.0;  ///< leaves and, for *Dynamic, the ray log
  double rayLog = 0.0;       ///< of `hemispheres`: the *Dynamic ray log
  uint64_t leafBound = 0;    ///< leaves counted in `hemispheres`
  /// leafBound is Criterion::sampledLeaves' estimate (its total plus two
  /// standard errors), not a bound.
  bool sampled = false;
  uint32_t sampledPatches = 0;  ///< patches subdivided for the sample (0: none)
  double sampledTotal = 0.0;    ///< the sample's estimate of all the leaves
  /// The sample's total less three standard errors is above the sampler's
  /// leaf cap: the subdivision would fail after building (leafRefusal).
  bool leafCapPassed = false;
  uint64_t probeLimit = 0;  ///< probe rays a shooting patch may trace
  /// What would lower `hemispheres`' leaves: half the Rays (a lower probe
  /// limit), MaxLevel - 1.
  bool fewerRaysHelp = false, lowerLevelHelps = false;
  double total() const { return scene + solver + hemispheres; }
};
/// Patches Criterion::sampledLeaves subdivides for the estimate.
inline constexpr uint32_t kLeafSamples = 128;

/// From the counts alone: every leaf bound as above.
MemoryEstimate estimateMemory(const MemoryCounts& counts, const MemoryPlan& plan);
/// From the description: as above, but a criterion that can subdivide
/// without the ray tracer (GlobalDensity, adaptive) has its leaves estimated
/// from kLeafSamples evenly spread patches (Criterion::sampledLeaves; mean
/// plus two standard errors) where that is below the bound, which counts
/// every split (adaptive splitting takes 47-79% of them on the Cornell box,
/// bench/results/memory.md).
MemoryEstimate estimateMemory(const SceneDescription& scene, const MemoryPlan& plan);

/// The limit a solve is checked against, in MiB (2^20 bytes); 0: none.
struct MemoryLimit {
  uint64_t mib = 0;
  bool automatic = false;  ///< chosen by the caller (3/4 of the physical memory), not the user
};

/// Empty when the estimate fits the limit (or there is none). Otherwise
/// "the solve would need about 37.5 MiB (estimate: scene and ray-tracing
/// index ..., solver ..., hemispheres ... for up to N leaves at MaxLevel L),
/// more than MemoryLimit 30 MiB; lower MaxLevel, use the Uniform strategy or
/// raise MemoryLimit" naming only the changes that lower this estimate.
std::string memoryRefusal(const MemoryEstimate& estimate, const MemoryPlan& plan,
                          const MemoryLimit& limit);

/// Empty unless the sampled leaves are clearly above the sampler's cap
/// (MemoryEstimate::leafCapPassed), whatever the memory limit: "the
/// hemisphere subdivision would need about N leaves (estimated from M
/// patches' subdivisions), more than the limit of 20000000; lower MaxLevel,
/// raise DensityThreshold or use the Uniform strategy", before it is built.
std::string leafRefusal(const MemoryEstimate& estimate, const MemoryPlan& plan);

/// An allocation that failed anyway (the estimate passed, or was wrong):
/// "out of memory while STEP: the estimate was 37.5 MiB (MemoryLimit 30
/// MiB); lower MaxLevel, use the Uniform strategy or free memory", with the
/// same advice as memoryRefusal, the limit aside.
std::string outOfMemory(const std::string& step, const MemoryEstimate& estimate,
                        const MemoryPlan& plan, const MemoryLimit& limit);

/// "12.3 MiB" (one decimal below 1 GiB, none above).
std::string formatMiB(double bytes);

}  // namespace hemirad
