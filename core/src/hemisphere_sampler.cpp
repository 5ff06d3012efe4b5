#include "hemirad/hemisphere_sampler.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <glm/geometric.hpp>
#include <stdexcept>

#include "hemirad/sampling.h"
#include "hemirad/scene.h"

namespace hemirad {
namespace {
// The largest double below 1.
constexpr double kBelowOne = 1.0 - 1.0 / 9007199254740992.0;

// The tree of HemisphereSampler::trees_ from leaves in subdivide()'s
// depth-first order: a leaf's level says where the splits were.
std::vector<HemisphereSampler::LookupNode> leafTree(const std::vector<HemisphereRegion>& leaves) {
  using Node = HemisphereSampler::LookupNode;
  std::vector<Node> tree(1);
  size_t next = 0;
  std::function<uint32_t(const SphericalTriangle&, int)> parse = [&](const SphericalTriangle& t,
                                                                     int level) -> uint32_t {
    if (next >= leaves.size() || leaves[next].level < level)
      throw std::logic_error("hemisphere leaves are not in depth-first order");
    if (leaves[next].level == level)
      return HemisphereSampler::kLeafEntry | static_cast<uint32_t>(next++);
    const auto node = static_cast<uint32_t>(tree.size());
    tree.emplace_back();
    // children(): (a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca).
    const auto c = t.children();
    const glm::dvec3 ab = c[0].b, bc = c[1].c, ca = c[0].c;
    tree[node].cut = {glm::cross(ab, ca), glm::cross(bc, ab), glm::cross(ca, bc)};
    for (uint32_t k = 0; k < 4; ++k) {
      const uint32_t entry = parse(c[k], level + 1);
      tree[node].child[k] = entry;
    }
    return node;
  };
  const auto initial = initialHemisphere();
  for (uint32_t k = 0; k < 4; ++k) tree[0].child[k] = parse(initial[k], 0);
  if (next != leaves.size()) throw std::logic_error("hemisphere leaves beyond the four triangles");
  return tree;
}
}  // namespace

HemisphereSampler::HemisphereSampler(Strategy strategy, std::unique_ptr<Criterion> criterion,
                                     HemisphereOptions options)
    : Sampler(strategy), criterion_(std::move(criterion)), options_(options) {
  if (!(options_.uniformFraction >= 0.0 && options_.uniformFraction <= 1.0))
    throw std::invalid_argument("UniformFraction must be in [0, 1]");
}

uint64_t HemisphereSampler::prepare(const Scene& scene) {
  const size_t n = scene.patchCount();
  hemispheres_.assign(n, PatchHemisphere{});
  strata_.assign(n, Strata{});
  criterion_->prepare(scene);
  uint64_t shooting = 0;
  for (size_t p = 0; p < n; ++p) shooting += scene.patch(static_cast<uint32_t>(p)).canShoot();
  criterion_->setProbeLimit(shooting > 0 ? probeBudget_ / shooting : probeBudget_);
  // A patch that can never hold power (no area, or black: E = 0, rho = 0)
  // never shoots: it is not subdivided, nor one the caller never samples
  // (setPreparedPatches). Each patch is independent and writes
  // only its own slot, so the result does not depend on the thread count.
  // The leaf limit is watched while building (once passed, the remaining
  // patches are skipped and the error below is certain, whatever the order).
  std::atomic<uint64_t> built{0};
  // In groups of patches, so that progress is reported (and a stop honoured)
  // from this thread between groups, every few tenths of a second.
  constexpr uint32_t kGroup = 2048;
  for (uint32_t first = 0; first < n; first += kGroup) {
    const uint32_t last = static_cast<uint32_t>(std::min<size_t>(n, size_t{first} + kGroup));
    tbb::parallel_for(tbb::blocked_range<uint32_t>(first, last, 16),
                      [&](const tbb::blocked_range<uint32_t>& r) {
                        for (uint32_t p = r.begin(); p < r.end(); ++p) {
                          if (built.load() > options_.maxLeaves) return;
                          if (!scene.patch(p).canShoot() || !preparing(p)) continue;
                          hemispheres_[p] = criterion_->build(scene, p);
                          built += hemispheres_[p].leaves.size();
                        }
                      });
    if (built.load() > options_.maxLeaves) break;
    reportPreparation(static_cast<double>(last) / static_cast<double>(n));
  }
  if (built.load() > options_.maxLeaves)
    throw std::runtime_error("the hemisphere subdivision needs more than " +
                             std::to_string(options_.maxLeaves) +
                             " leaves, the limit; lower MaxLevel or use adaptive subdivision");
  if (options_.allocation == Allocation::Projected) {
    for (auto& h : hemispheres_) {
      double sum = 0.0;
      for (auto& r : h.leaves) {
        r.allocation *= r.solidAngle > 0.0 ? r.projected / r.solidAngle : 0.0;
        sum += r.allocation;
      }
      // Nothing left to share (every scored leaf on the horizon): cosine shares.
      for (auto& r : h.leaves) r.allocation = sum > 0.0 ? r.allocation / sum : r.projected / kPi;
    }
  }
  uint64_t rays = 0;
  samplers_.assign(n, {});
  fCum_.assign(n, {});
  mixCum_.assign(n, {});
  mixDirty_.assign(n, 1);
  rayDensity_.assign(n, {});
  trees_.assign(n, {});
  for (size_t p = 0; p < n; ++p) {
    const auto& leaves = hemispheres_[p].leaves;
    rays += hemispheres_[p].probeRays;
    if (!leaves.empty()) trees_[p] = leafTree(leaves);
    fCum_[p].assign(leaves.size() + 1, 0.0);
    rayDensity_[p].assign(leaves.size() + 1, 0.0);
    for (size_t k = 0; k < leaves.size(); ++k) {
      samplers_[p].emplace_back(leaves[k].triangle);
      fCum_[p][k + 1] = fCum_[p][k] + leaves[k].projected / kPi;
    }
  }
  return rays;
}

double HemisphereSampler::allocation(uint32_t patch, size_t leaf) const {
  return hemispheres_[patch].leaves[leaf].allocation;
}

// Strata of one iteration. The n rays sit at the systematic positions
// (j + u) / n, j = 0..n-1, of the cumulative mixture
//   m_k = UniformFraction * f_k + (1 - UniformFraction) * a_k,
// f_k = Phi_k / pi the leaf's projected-solid-angle fraction (what cosine
// sampling gives it) and a_k the criterion's allocation, so leaf k gets
// n m_k rays in expectation (floor or ceil). Leaves that get none join the
// next leaf that gets some (in depth-first order, so a stratum is a compact
// patch of the hemisphere; trailing ones join the last), so no part of the
// hemisphere is left without rays, however few rays the patch has: with one
// ray the single stratum is the whole hemisphere (plain cosine sampling).
// Cost O(n log(L / n)) per patch and iteration (at most O(n + L)).
void HemisphereSampler::beginIteration(const std::vector<uint64_t>& counts, uint32_t stream,
                                       const PointSet& points) {
  const double uf = options_.uniformFraction;
  for (uint32_t p = 0; p < counts.size() && p < strata_.size(); ++p) {
    Strata& st = strata_[p];
    st.firstLeaf.clear();
    st.rayPrefix.clear();
    const auto& leaves = hemispheres_[p].leaves;
    const uint64_t n = counts[p];
    if (leaves.empty() || n == 0) continue;
    auto& mix = mixCum_[p];
    if (mixDirty_[p]) {
      mix.assign(leaves.size() + 1, 0.0);
      for (size_t k = 0; k < leaves.size(); ++k)
        mix[k + 1] = mix[k] + uf * leaves[k].projected / kPi + (1.0 - uf) * allocation(p, k);
      mixDirty_[p] = 0;
    }
    const double total = mix.back();
    if (!(total > 0.0) || !std::isfinite(total)) continue;  // plain cosine sampling
    const double offset = points.offset(stream, p);
    st.firstLeaf.push_back(0);
    st.rayPrefix.push_back(0);
    size_t lastLeaf = leaves.size();  // leaf of the previous position
    size_t next = 1;                  // first entry of mix above the current position
    for (uint64_t j = 0; j < n; ++j) {
      const double x = (static_cast<double>(j) + offset) / static_cast<double>(n) * total;
      // The positions increase: search for the upper bound of x forward from
      // the previous one, galloping, so an iteration costs O(n log(L / n)).
      size_t step = 1;
      while (next + step < mix.size() && !(x < mix[next + step])) step *= 2;
      next = static_cast<size_t>(
          std::upper_bound(mix.begin() + next, mix.begin() + std::min(next + step + 1, mix.size()),
                           x) -
          mix.begin());
      const size_t k = std::min(next - 1, leaves.size() - 1);
      if (k == lastLeaf) {
        ++st.rayPrefix.back();
      } else {
        st.firstLeaf.push_back(static_cast<uint32_t>(k + 1));
        st.rayPrefix.push_back(st.rayPrefix.back() + 1);
        lastLeaf = k;
      }
    }
    st.firstLeaf.back() = static_cast<uint32_t>(leaves.size());  // trailing leaves join the last
    // Expected rays per leaf, accumulated in O(strata).
    auto& density = rayDensity_[p];
    const auto& f = fCum_[p];
    for (size_t g = 0; g + 1 < st.rayPrefix.size(); ++g) {
      const double fg = f[st.firstLeaf[g + 1]] - f[st.firstLeaf[g]];
      if (!(fg > 0.0)) continue;
      const double perF = static_cast<double>(st.rayPrefix[g + 1] - st.rayPrefix[g]) / fg;
      density[st.firstLeaf[g]] += perF;
      density[st.firstLeaf[g + 1]] -= perF;
    }
  }
}

std::vector<double> HemisphereSampler::expectedLeafRays(uint32_t patch) const {
  const Strata& st = strata_[patch];
  const auto& f = fCum_[patch];
  std::vector<double> out(hemispheres_[patch].leaves.size(), 0.0);
  for (size_t g = 0; g + 1 < st.rayPrefix.size(); ++g) {
    const double fg = f[st.firstLeaf[g + 1]] - f[st.firstLeaf[g]];
    const double rays = static_cast<double>(st.rayPrefix[g + 1] - st.rayPrefix[g]);
    for (uint32_t k = st.firstLeaf[g]; k < st.firstLeaf[g + 1]; ++k)
      out[k] = fg > 0.0 ? rays * (f[k + 1] - f[k]) / fg : 0.0;
  }
  return out;
}

std::vector<double> HemisphereSampler::totalLeafRays(uint32_t patch) const {
  const auto& density = rayDensity_[patch];
  const auto& f = fCum_[patch];
  std::vector<double> out(hemispheres_[patch].leaves.size(), 0.0);
  double running = 0.0;
  for (size_t k = 0; k < out.size(); ++k) {
    running += density[k];
    out[k] = running * (f[k + 1] - f[k]);
  }
  return out;
}

// The unbiased weight, in one place. Patch p shoots its unshot power Phi with
// n rays; ray r carries Phi / n * w_r. The power that should reach patch j is
// Phi * F_pj = Phi * sum_G f_G P_G(j), summed over the strata G, with f_G the
// stratum's projected-solid-angle fraction and P_G(j) the probability that a
// cosine-distributed direction inside G reaches j. Stratum G gets n_G >= 1
// rays (fixed before tracing, independently of what they hit), each drawn
// with density cos / Phi_G inside it (a leaf chosen in proportion to f_k,
// then cosine-distributed inside the leaf), so the fraction of them reaching
// j estimates P_G(j) without bias, and
//     w = n f_G / n_G   gives   E[sum_r Phi/n w_r 1(r hits j)] = Phi sum_G f_G P_G(j).
// The weights of the n rays sum to n sum_G f_G = n: the patch sends exactly
// Phi (sampler.h's contract). Neither the criterion nor the allocation can
// bias this; they only move variance.
// Hemisphere strata take their directions from point sequences of their own:
// high words from 2^28 (next-event rays use 2^8).
constexpr uint64_t kStratumIndex = uint64_t{1} << 60;

void HemisphereSampler::sample(uint32_t patch, uint64_t count, uint64_t begin, uint64_t end,
                               const PointSet& points, uint32_t stream,
                               DirectionSample* out) const {
  const Strata& st = strata_[patch];
  double u[2];
  if (st.rayPrefix.size() < 2) return sampleCosineRun(patch, begin, end, points, stream, out);
  const auto& fCum = fCum_[patch];
  size_t g = static_cast<size_t>(std::upper_bound(st.rayPrefix.begin(), st.rayPrefix.end(), begin) -
                                 st.rayPrefix.begin() - 1);
  for (uint64_t r = begin; r < end; ++r) {
    while (st.rayPrefix[g + 1] <= r) ++g;
    const uint64_t ng = st.rayPrefix[g + 1] - st.rayPrefix[g];
    const double lo = fCum[st.firstLeaf[g]], hi = fCum[st.firstLeaf[g + 1]];
    // The stratum's directions are the first ng points of a sequence of its
    // own (points.h): with Sobol points a fresh (0,2)-net inside every
    // stratum, however the strata cut the patch's rays.
    points.get(
        {stream, patch, kStratumIndex | (static_cast<uint64_t>(g) << 32) | (r - st.rayPrefix[g])},
        kDirectionU, 2, u);
    // The leaf, in proportion to f_k within the stratum, from the first
    // number; what is left of it, rescaled, is the first number inside the
    // leaf: an area-preserving map of [0, 1)^2 onto the stratum.
    const double pick = lo + u[0] * (hi - lo);
    auto it = std::upper_bound(fCum.begin() + st.firstLeaf[g] + 1,
                               fCum.begin() + st.firstLeaf[g + 1], pick);
    const auto k = static_cast<size_t>(it - fCum.begin() - 1);
    const double width = fCum[k + 1] - fCum[k];
    const double inLeaf = width > 0.0 ? std::clamp((pick - fCum[k]) / width, 0.0, kBelowOne) : 0.5;
    out[r - begin] = DirectionSample{
        samplers_[patch][k].sampleCosine(inLeaf, u[1]),
        static_cast<double>(count) * (hi - lo) / static_cast<double>(ng), static_cast<uint32_t>(k)};
  }
}

uint32_t HemisphereSampler::leafAt(uint32_t patch, const glm::dvec3& d) const {
  const auto& tree = trees_[patch];
  if (tree.empty()) return 0;
  // The initial triangles are the quadrants (+x +y), (-x +y), (-x -y), (+x -y).
  uint32_t entry = tree[0].child[d.x >= 0.0 ? (d.y >= 0.0 ? 0 : 3) : (d.y >= 0.0 ? 1 : 2)];
  while (!(entry & kLeafEntry)) {
    // A corner child is the parent on its side of the inner edge it has.
    const LookupNode& node = tree[entry];
    uint32_t k = 3;
    for (uint32_t c = 0; c < 3; ++c)
      if (glm::dot(node.cut[c], d) > 0.0) {
        k = c;
        break;
      }
    entry = node.child[k];
  }
  return entry & ~kLeafEntry;
}

double HemisphereSampler::relativeDensity(uint32_t patch, const glm::dvec3& local) const {
  if (patch >= strata_.size()) return 1.0;
  const Strata& st = strata_[patch];
  if (st.rayPrefix.size() < 2) return 1.0;  // plain cosine sampling this iteration
  const uint32_t k = leafAt(patch, local);
  const auto g = static_cast<size_t>(std::upper_bound(st.firstLeaf.begin(), st.firstLeaf.end(), k) -
                                     st.firstLeaf.begin() - 1);
  const auto& f = fCum_[patch];
  const double fg = f[st.firstLeaf[g + 1]] - f[st.firstLeaf[g]];
  const auto rays = static_cast<double>(st.rayPrefix[g + 1] - st.rayPrefix[g]);
  return fg > 0.0 ? rays / (static_cast<double>(st.rayPrefix.back()) * fg) : 0.0;
}

double HemisphereSampler::complexity(uint32_t patch) const {
  return patch < hemispheres_.size() ? static_cast<double>(hemispheres_[patch].leaves.size()) : 0.0;
}

void DynamicHemisphereSampler::beginBatch() {
  ratio_.assign(hemispheres_.size(), {});
  normaliser_.assign(hemispheres_.size(), 0.0);
  for (uint32_t p = 0; p < hemispheres_.size(); ++p) markAllocationChanged(p);
}

void DynamicHemisphereSampler::observe(const IterationRays& rays) {
  std::vector<std::pair<uint32_t, uint32_t>> hits;  // (leaf, patch hit)
  for (uint32_t p = 0; p < rays.patchCount && p < hemispheres_.size(); ++p) {
    const size_t leaves = hemispheres_[p].leaves.size();
    if (leaves == 0 || strata_[p].rayPrefix.size() < 2) continue;
    std::vector<double> sent(leaves, 0.0), distinct(leaves, 0.0);
    hits.clear();
    for (uint64_t r = rays.rayOffset[p]; r < rays.rayOffset[p + 1]; ++r) {
      sent[rays.region[r]] += 1.0;
      if (rays.hitPatch[r] != kNoPatch) hits.emplace_back(rays.region[r], rays.hitPatch[r]);
    }
    std::sort(hits.begin(), hits.end());
    hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
    for (const auto& h : hits) distinct[h.first] += 1.0;
    auto& ratio = ratio_[p];
    if (ratio.empty()) ratio.assign(leaves, -1.0);  // -1: never observed
    double sum = 0.0, observed = 0.0;
    for (size_t k = 0; k < leaves; ++k) {
      if (sent[k] > 0.0) ratio[k] = distinct[k] / sent[k];
      if (ratio[k] >= 0.0) {
        sum += ratio[k];
        observed += 1.0;
      }
    }
    if (observed == 0.0) continue;  // nothing seen yet: keep the criterion's allocation
    // Leaves that never had a ray take the mean of the others.
    const double mean = sum / observed;
    for (auto& x : ratio)
      if (x < 0.0) x = mean;
    double norm = 0.0;
    for (size_t k = 0; k < leaves; ++k) norm += hemispheres_[p].leaves[k].allocation * ratio[k];
    normaliser_[p] = norm;
    markAllocationChanged(p);
  }
}

double DynamicHemisphereSampler::allocation(uint32_t patch, size_t leaf) const {
  const double base = hemispheres_[patch].leaves[leaf].allocation;
  // Not observed yet, or every leaf reached nothing: the criterion alone.
  if (patch >= normaliser_.size() || !(normaliser_[patch] > 0.0)) return base;
  return base * ratio_[patch][leaf] / normaliser_[patch];
}

}  // namespace hemirad
