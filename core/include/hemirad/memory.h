// What a solve needs in memory, estimated from the scene before anything big
// is built, and the message that refuses a solve that would not fit: what it
// would need, the limit, and what to change (only changes that would lower
// the estimate for these settings).
#pragma once

#include <cstdint>
#include <string>

#include "hemirad/criteria.h"
#include "hemirad/hemisphere_sampler.h"
#include "hemirad/scene.h"
#include "hemirad/solver.h"
#include "hemirad/strategy.h"

namespace hemirad {

/// What of the settings the estimate depends on (memoryPlan() makes it).
struct MemoryPlan {
  bool hemispheres = false;  ///< the strategy subdivides (its row has a criterion)
  bool dynamic = false;      ///< the strategy logs each iteration's rays (the *Dynamic samplers)
  /// Regular subdivision of a criterion that honours the Subdivision setting
  /// (LocalDensity, GlobalDensity): Adaptive would split less. The others
  /// (VisibleSurface*, Auto) always split adaptively.
  bool adaptiveWouldHelp = false;
  int maxLevel = 0;
  uint64_t maxLeaves = HemisphereOptions{}.maxLeaves;  ///< the sampler's cap over all patches
  uint64_t raysPerBatch = 0;                           ///< bound of one iteration's rays
};

/// The plan of a solve with these settings. Throws std::invalid_argument for
/// a strategy that is not in the table.
MemoryPlan memoryPlan(Strategy strategy, const CriterionOptions& criterion,
                      const HemisphereOptions& hemisphere, const SolverOptions& solver);

/// Bytes a solve needs, estimated conservatively:
/// - scene: 116 B per triangle (the engine's triangle data), 160 B per
///   triangle for Embree (its copies of vertices and indices and a
///   high-quality BVH with spatial splits), the description (24 B per
///   point, 16 B per triangle) and 400 B per patch (patch record, materials,
///   output arrays);
/// - solver: 310 B per patch (per-batch and result state);
/// - hemispheres (strategies that subdivide): kBytesPerLeaf per leaf
///   (spherical triangle, its sampler, allocation and stratification data) for at most
///   4^(MaxLevel+1) leaves per patch that can shoot (canShoot: a triangle,
///   and emission or reflectance; degenerate triangles count, which only
///   overestimates), capped at the sampler's leaf limit; the *Dynamic
///   strategies also log 8 B per ray of an iteration (at most Rays / Batches).
/// Regular subdivision reaches the leaf bound; adaptive usually stays below.
/// What one hemisphere leaf costs: its region, its TriangleSampler and the
/// samplers' per-leaf arrays (cumulative shares, mixture, ray density, the
/// dynamic ratio) and its share of the lookup tree (a node for at most
/// every three leaves), rounded up to 16 bytes; from the types themselves,
/// so it stays true when they change (512 B with g++ 12 on x86_64).
inline constexpr double kBytesPerLeaf =
    static_cast<double>((sizeof(HemisphereRegion) + sizeof(TriangleSampler) + 4 * sizeof(double) +
                         (sizeof(HemisphereSampler::LookupNode) + 2) / 3 + 15) /
                        16 * 16);

struct MemoryEstimate {
  double scene = 0.0, solver = 0.0;
  double hemispheres = 0.0;  ///< leaves and, for *Dynamic, the ray log
  double rayLog = 0.0;       ///< of `hemispheres`: the *Dynamic ray log
  uint64_t leafBound = 0;    ///< leaves counted in `hemispheres`
  double total() const { return scene + solver + hemispheres; }
};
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

/// "12.3 MiB" (one decimal below 1 GiB, none above).
std::string formatMiB(double bytes);

}  // namespace hemirad
