#include "hemirad/hemisphere_sampler.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <stdexcept>

#include "hemirad/sampling.h"
#include "hemirad/scene.h"

namespace hemirad {
namespace {
// Tries of the cosine rejection sampler per ray (see sampleCosine).
constexpr uint32_t kMaxTries = 200;
// Counter slot of a patch's per-iteration allocation offset (no ray has it).
constexpr uint64_t kAllocationRay = ~uint64_t{0};
}  // namespace

HemisphereSampler::HemisphereSampler(std::unique_ptr<Criterion> criterion,
                                     HemisphereOptions options)
    : criterion_(std::move(criterion)), options_(options) {
  if (!(options_.uniformFraction >= 0.0 && options_.uniformFraction <= 1.0))
    throw std::invalid_argument("UniformFraction must be in [0, 1]");
}

uint64_t HemisphereSampler::prepare(const Scene& scene, const Philox4x32& gen) {
  const size_t n = scene.patchCount();
  hemispheres_.assign(n, PatchHemisphere{});
  prefix_.assign(n, {});
  criterion_->prepare(scene);
  // A patch that can never hold power (no area, or black: E = 0, rho = 0)
  // never shoots: it is not subdivided. Each patch is independent and writes
  // only its own slot, so the result does not depend on the thread count.
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, static_cast<uint32_t>(n), 16),
                    [&](const tbb::blocked_range<uint32_t>& r) {
                      for (uint32_t p = r.begin(); p < r.end(); ++p) {
                        const Patch& P = scene.patch(p);
                        const bool shoots =
                            P.triangleCount > 0 &&
                            (P.emission != glm::dvec3(0.0) || P.reflectance != glm::dvec3(0.0));
                        if (shoots) hemispheres_[p] = criterion_->build(scene, p, gen);
                      }
                    });
  uint64_t rays = 0, leaves = 0;
  for (const auto& h : hemispheres_) {
    rays += h.probeRays;
    leaves += h.leaves.size();
  }
  if (leaves > options_.maxLeaves)
    throw std::runtime_error("the hemisphere subdivision made " + std::to_string(leaves) +
                             " leaves, above the limit of " + std::to_string(options_.maxLeaves) +
                             "; lower MaxLevel or use adaptive subdivision");
  return rays;
}

double HemisphereSampler::allocation(uint32_t patch, size_t leaf) const {
  return hemispheres_[patch].leaves[leaf].allocation;
}

// Rays per leaf. With L leaves and n >= L rays, every leaf gets one ray and
// the other n - L are spread systematically over the mixture
//   m_k = UniformFraction * f_k + (1 - UniformFraction) * a_k,
// f_k = Phi_k / pi the leaf's projected-solid-angle fraction (what cosine
// sampling gives it) and a_k the criterion's allocation. With n < L the patch
// uses plain cosine sampling this iteration (no stratum may be left empty).
void HemisphereSampler::beginIteration(const std::vector<uint64_t>& counts, uint32_t stream,
                                       const Philox4x32& gen) {
  const double uf = options_.uniformFraction;
  for (uint32_t p = 0; p < counts.size() && p < hemispheres_.size(); ++p) {
    auto& prefix = prefix_[p];
    prefix.clear();
    const auto& leaves = hemispheres_[p].leaves;
    const uint64_t n = counts[p];
    if (leaves.empty() || n < leaves.size()) continue;
    std::vector<double> mix(leaves.size());
    for (size_t k = 0; k < leaves.size(); ++k)
      mix[k] = uf * leaves[k].projected / kPi + (1.0 - uf) * allocation(p, k);
    const double offset = RayRandom(gen, {stream, p, kAllocationRay}).uniforms(0)[0];
    const std::vector<uint64_t> extra = systematicCounts(mix, n - leaves.size(), offset);
    prefix.assign(leaves.size() + 1, 0);
    for (size_t k = 0; k < leaves.size(); ++k) prefix[k + 1] = prefix[k] + 1 + extra[k];
  }
}

std::vector<uint64_t> HemisphereSampler::leafRays(uint32_t patch) const {
  std::vector<uint64_t> out;
  const auto& prefix = prefix_[patch];
  for (size_t k = 0; k + 1 < prefix.size(); ++k) out.push_back(prefix[k + 1] - prefix[k]);
  return out;
}

// The unbiased weight, in one place. Patch p shoots its unshot power Phi with
// n rays; ray r carries Phi / n * w_r. The power that should reach patch j is
// Phi * F_pj = Phi * sum_k f_k P_k(j), P_k(j) the probability that a
// cosine-distributed direction inside leaf k reaches j. Leaf k gets n_k >= 1
// rays (fixed before tracing, independently of what they hit), each drawn
// with density cos / Phi_k inside it, so the fraction of them reaching j
// estimates P_k(j) without bias, and
//     w = n f_k / n_k   gives   E[sum_r Phi/n w_r 1(r hits j)] = Phi sum_k f_k P_k(j).
// The weights of the n rays sum to n sum_k f_k = n: the patch sends exactly
// Phi (sampler.h's contract). Neither the criterion nor the allocation can
// bias this; they only move variance.
void HemisphereSampler::sample(uint32_t patch, uint64_t count, uint64_t begin, uint64_t end,
                               const Philox4x32& gen, uint32_t stream, DirectionSample* out) const {
  const auto& prefix = prefix_[patch];
  if (prefix.empty()) {
    for (uint64_t r = begin; r < end; ++r) {
      const auto u = RayRandom(gen, {stream, patch, r}).uniforms(kFirstSamplerDraw);
      out[r - begin] = DirectionSample{sampleCosineHemisphere(u[0], u[1]), 1.0, 0};
    }
    return;
  }
  const auto& leaves = hemispheres_[patch].leaves;
  size_t k = static_cast<size_t>(std::upper_bound(prefix.begin(), prefix.end(), begin) -
                                 prefix.begin() - 1);
  for (uint64_t r = begin; r < end; ++r) {
    while (prefix[k + 1] <= r) ++k;
    const uint64_t nk = prefix[k + 1] - prefix[k];
    const RayRandom rnd(gen, {stream, patch, r});
    const double f = leaves[k].projected / kPi;
    out[r - begin] = DirectionSample{
        leaves[k].triangle.sampleCosine(rnd, kFirstSamplerDraw, kMaxTries),
        static_cast<double>(count) * f / static_cast<double>(nk), static_cast<uint32_t>(k)};
  }
}

double HemisphereSampler::complexity(uint32_t patch) const {
  return patch < hemispheres_.size() ? static_cast<double>(hemispheres_[patch].leaves.size()) : 0.0;
}

void DynamicHemisphereSampler::beginBatch() {
  ratio_.assign(hemispheres_.size(), {});
  normaliser_.assign(hemispheres_.size(), 0.0);
}

void DynamicHemisphereSampler::observe(const IterationRays& rays) {
  std::vector<std::pair<uint32_t, uint32_t>> hits;  // (leaf, patch hit)
  for (uint32_t p = 0; p < rays.patchCount && p < hemispheres_.size(); ++p) {
    const auto& prefix = prefix_[p];
    if (prefix.empty()) continue;  // plain cosine this iteration: no leaf statistics
    const size_t leaves = prefix.size() - 1;
    hits.clear();
    for (uint64_t r = rays.rayOffset[p]; r < rays.rayOffset[p + 1]; ++r)
      if (rays.hitPatch[r] != kNoPatch) hits.emplace_back(rays.region[r], rays.hitPatch[r]);
    std::sort(hits.begin(), hits.end());
    hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
    std::vector<double> distinct(leaves, 0.0);
    for (const auto& h : hits) distinct[h.first] += 1.0;
    auto& ratio = ratio_[p];
    ratio.assign(leaves, 0.0);
    for (size_t k = 0; k < leaves; ++k)
      ratio[k] = distinct[k] / static_cast<double>(prefix[k + 1] - prefix[k]);
    double norm = 0.0;
    for (size_t k = 0; k < leaves; ++k) norm += hemispheres_[p].leaves[k].allocation * ratio[k];
    normaliser_[p] = norm;
  }
}

double DynamicHemisphereSampler::allocation(uint32_t patch, size_t leaf) const {
  const double base = hemispheres_[patch].leaves[leaf].allocation;
  // Not observed yet, or every leaf reached nothing: the criterion alone.
  if (patch >= normaliser_.size() || !(normaliser_[patch] > 0.0)) return base;
  return base * ratio_[patch][leaf] / normaliser_[patch];
}

}  // namespace hemirad
