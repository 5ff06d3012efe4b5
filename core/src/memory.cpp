#include "hemirad/memory.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace hemirad {
namespace {

constexpr double kMiB = 1 << 20;

// "a, b or c"
std::string oneOf(const std::vector<std::string>& items) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i)
    out += (i == 0 ? "" : (i + 1 == items.size() ? " or " : ", ")) + items[i];
  return out;
}

// What to change so that the estimate falls: the part that dominates it,
// and only the settings that shrink that part.
std::string advice(const MemoryEstimate& e, const MemoryPlan& plan) {
  if (e.hemispheres <= e.scene + e.solver)
    return "use a coarser mesh (fewer triangles and patches) or raise MemoryLimit";
  std::vector<std::string> items;
  if (e.rayLog > e.hemispheres - e.rayLog) {
    items = {"lower Rays or raise Batches (a Dynamic strategy logs each iteration's rays)",
             "use a strategy that is not Dynamic"};
  } else {
    if (plan.maxLevel > 0) items.push_back("lower MaxLevel");
    if (plan.adaptiveWouldHelp) items.push_back("use Adaptive subdivision");
    items.push_back("use the Uniform strategy");
  }
  items.push_back("raise MemoryLimit");
  return oneOf(items);
}

}  // namespace

MemoryPlan memoryPlan(Strategy strategy, const CriterionOptions& criterion,
                      const HemisphereOptions& hemisphere, const SolverOptions& solver) {
  const auto index = static_cast<size_t>(strategy);
  if (index >= std::size(kStrategies))
    throw std::invalid_argument("Strategy " + std::to_string(index) + " does not exist");
  const StrategySpec& spec = kStrategies[index];
  MemoryPlan plan;
  plan.hemispheres = spec.criterion != nullptr;
  plan.dynamic = spec.observes;
  plan.adaptiveWouldHelp = criterion.subdivision == Subdivision::Regular && spec.readsSubdivision;
  plan.maxLevel = criterion.maxLevel;
  plan.maxLeaves = hemisphere.maxLeaves;
  plan.raysPerBatch = solver.rays / std::max<uint64_t>(1, solver.batches) + 1;
  return plan;
}

MemoryEstimate estimateMemory(const SceneDescription& d, const MemoryPlan& plan) {
  const double triangles = static_cast<double>(d.triangles.size());
  const double patches = static_cast<double>(d.reflectance.size());
  MemoryEstimate e;
  e.scene = (116.0 + 160.0 + 16.0) * triangles + 24.0 * static_cast<double>(d.points.size()) +
            400.0 * patches;
  e.solver = 310.0 * patches;
  if (!plan.hemispheres) return e;
  std::vector<char> hasTriangle(d.reflectance.size(), 0);
  for (const uint32_t p : d.trianglePatch)
    if (p < hasTriangle.size()) hasTriangle[p] = 1;
  uint64_t shooting = 0;
  for (size_t p = 0; p < hasTriangle.size(); ++p)
    shooting += canShoot(hasTriangle[p] != 0,
                         p < d.emission.size() ? d.emission[p] : glm::dvec3(0.0), d.reflectance[p]);
  const uint64_t perPatch = uint64_t{1} << (2 * (std::max(0, plan.maxLevel) + 1));  // 4^(L+1)
  const uint64_t cap = plan.maxLeaves;
  e.leafBound = shooting > cap / perPatch ? cap : shooting * perPatch;
  e.hemispheres = kBytesPerLeaf * static_cast<double>(e.leafBound);
  if (plan.dynamic) {
    e.rayLog = 8.0 * static_cast<double>(plan.raysPerBatch);
    e.hemispheres += e.rayLog;
  }
  return e;
}

std::string formatMiB(double bytes) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(bytes < 1024.0 * kMiB ? 1 : 0);
  s << bytes / kMiB << " MiB";
  return s.str();
}

std::string memoryRefusal(const MemoryEstimate& e, const MemoryPlan& plan,
                          const MemoryLimit& limit) {
  if (limit.mib == 0 || e.total() <= static_cast<double>(limit.mib) * kMiB) return {};
  std::ostringstream m;
  m << "the solve would need about " << formatMiB(e.total()) << " (estimate: scene and "
    << "ray-tracing index " << formatMiB(e.scene) << ", solver " << formatMiB(e.solver);
  if (e.hemispheres > 0)
    m << ", hemispheres " << formatMiB(e.hemispheres) << " for up to " << e.leafBound
      << " leaves at MaxLevel " << plan.maxLevel;
  m << "), more than MemoryLimit " << limit.mib << " MiB"
    << (limit.automatic ? " (automatic: 3/4 of the physical memory)" : "") << "; "
    << advice(e, plan);
  return m.str();
}

}  // namespace hemirad
