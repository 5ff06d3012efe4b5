#include "hemirad/memory.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "hemirad/settings.h"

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
// and only the settings that shrink that part for these settings.
std::vector<std::string> advice(const MemoryEstimate& e, const MemoryPlan& plan) {
  if (e.hemispheres <= e.scene + e.solver)
    return {"use a coarser mesh (fewer triangles and patches)"};
  std::vector<std::string> items;
  if (e.rayLog > e.hemispheres - e.rayLog) {
    const bool moreBatches = plan.batches < settingSpec(Setting::Batches).maximum;
    items.push_back(moreBatches ? "lower Rays or raise Batches (a Dynamic strategy logs each "
                                  "iteration's rays)"
                                : "lower Rays (a Dynamic strategy logs each iteration's rays)");
    items.push_back("use a strategy that is not Dynamic");
    return items;
  }
  if (e.lowerLevelHelps) items.push_back("lower MaxLevel");
  if (e.fewerRaysHelp) items.push_back("lower Rays (the subdivision's probes are half of them)");
  items.push_back("use the Uniform strategy");
  return items;
}

}  // namespace

MemoryPlan memoryPlan(Strategy strategy, const CriterionOptions& criterion,
                      const HemisphereOptions& hemisphere, const SolverOptions& solver) {
  const auto index = static_cast<size_t>(strategy);
  if (index >= std::size(kStrategies))
    throw std::invalid_argument("Strategy " + std::to_string(index) + " does not exist");
  const StrategySpec& spec = kStrategies[index];
  MemoryPlan plan;
  if (spec.criterion) {
    plan.criterion = spec.criterion(criterion);
    if (criterion.maxLevel > 0) {
      CriterionOptions coarser = criterion;
      coarser.maxLevel -= 1;
      plan.coarser = spec.criterion(coarser);
    }
  }
  plan.dynamic = spec.observes;
  plan.maxLevel = criterion.maxLevel;
  plan.maxLeaves = hemisphere.maxLeaves;
  plan.probeBudget = solver.rays / 2;  // what solve() gives Sampler::setProbeBudget
  plan.batches = solver.batches;
  plan.raysPerBatch = solver.rays / std::max<uint64_t>(1, solver.batches) + 1;
  return plan;
}

MemoryCounts memoryCounts(const SceneDescription& d) {
  MemoryCounts c;
  c.triangles = d.triangles.size();
  c.points = d.points.size();
  c.patches = d.reflectance.size();
  std::vector<char> hasTriangle(d.reflectance.size(), 0);
  for (const uint32_t p : d.trianglePatch)
    if (p < hasTriangle.size()) hasTriangle[p] = 1;
  for (size_t p = 0; p < hasTriangle.size(); ++p)
    c.shooting +=
        canShoot(hasTriangle[p] != 0, p < d.emission.size() ? d.emission[p] : glm::dvec3(0.0),
                 d.reflectance[p]);
  return c;
}

MemoryEstimate estimateMemory(const SceneDescription& d, const MemoryPlan& plan) {
  MemoryEstimate e = estimateMemory(memoryCounts(d), plan);
  if (!plan.hemispheres()) return e;
  const LeafSample sample = plan.criterion->sampledLeaves(d, kLeafSamples);
  if (sample.total < 0.0) return e;
  e.sampledPatches = sample.patches;
  e.sampledTotal = sample.total;
  // Clearly past the sampler's cap: the subdivision would fail once built.
  e.leafCapPassed = sample.total - 3.0 * sample.standardError > static_cast<double>(plan.maxLeaves);
  const double sampled = sample.total + 2.0 * sample.standardError;
  if (!(sampled < static_cast<double>(e.leafBound))) return e;
  const auto leaves = static_cast<uint64_t>(std::ceil(sampled));
  e.hemispheres -= kBytesPerLeaf * static_cast<double>(e.leafBound - leaves);
  e.leafBound = leaves;
  e.sampled = true;
  return e;
}

MemoryEstimate estimateMemory(const MemoryCounts& c, const MemoryPlan& plan) {
  const double patches = static_cast<double>(c.patches);
  MemoryEstimate e;
  e.scene = kFixedBytes + kBytesPerTriangle * static_cast<double>(c.triangles) +
            kBytesPerPoint * static_cast<double>(c.points) + kSceneBytesPerPatch * patches;
  e.solver = kSolverBytesPerPatch * patches;
  if (!plan.hemispheres()) return e;
  // HemisphereSampler::prepare: the probe budget shared by the patches that shoot.
  e.probeLimit = c.shooting > 0 ? plan.probeBudget / c.shooting : plan.probeBudget;
  const uint64_t perPatch = plan.criterion->maxLeaves(e.probeLimit);
  auto bound = [&](uint64_t leaves) {
    return c.shooting > 0 && leaves > plan.maxLeaves / c.shooting ? plan.maxLeaves
                                                                  : c.shooting * leaves;
  };
  e.leafBound = bound(perPatch);
  e.fewerRaysHelp = bound(plan.criterion->maxLeaves(e.probeLimit / 2)) < e.leafBound;
  e.lowerLevelHelps = plan.coarser && bound(plan.coarser->maxLeaves(e.probeLimit)) < e.leafBound;
  e.hemispheres =
      kHemisphereBytesPerPatch * patches + kBytesPerLeaf * static_cast<double>(e.leafBound);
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
  if (plan.hemispheres())
    m << ", hemispheres " << formatMiB(e.hemispheres) << " for "
      << (e.sampled ? "about " : "up to ") << e.leafBound << " leaves at MaxLevel " << plan.maxLevel
      << (e.sampled ? std::string(" (from a sample of the patches)")
                    : " and " + std::to_string(e.probeLimit) + " probe rays a patch");
  m << "), more than MemoryLimit " << limit.mib << " MiB"
    << (limit.automatic ? " (automatic: 3/4 of the physical memory)" : "") << "; ";
  std::vector<std::string> items = advice(e, plan);
  items.push_back("raise MemoryLimit");
  m << oneOf(items);
  return m.str();
}

std::string leafRefusal(const MemoryEstimate& e, const MemoryPlan& plan) {
  if (!e.leafCapPassed) return {};
  std::ostringstream m;
  m << "the hemisphere subdivision would need about "
    << static_cast<uint64_t>(std::llround(e.sampledTotal)) << " leaves (estimated "
    << "from " << e.sampledPatches << " patches' subdivisions), more than the limit of "
    << plan.maxLeaves << "; ";
  std::vector<std::string> items;
  if (plan.maxLevel > 0) items.push_back("lower MaxLevel");  // always fewer leaves
  items.push_back("raise DensityThreshold");
  items.push_back("use the Uniform strategy");
  m << oneOf(items);
  return m.str();
}

std::string outOfMemory(const std::string& step, const MemoryEstimate& e, const MemoryPlan& plan,
                        const MemoryLimit& limit) {
  std::ostringstream m;
  m << "out of memory while " << step << ": the estimate was " << formatMiB(e.total());
  if (limit.mib > 0)
    m << " (MemoryLimit " << limit.mib << " MiB"
      << (limit.automatic ? ", automatic: 3/4 of the physical memory" : "") << ")";
  std::vector<std::string> items = advice(e, plan);
  items.push_back("free memory for it");
  m << "; " << oneOf(items);
  return m.str();
}

}  // namespace hemirad
