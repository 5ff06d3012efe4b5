#include "distribution.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "hemirad/sampler.h"
#include "hemirad/scene.h"

namespace hemirad::detail {
namespace {

// A fingerprint of what every process of a distributed solve must share:
// the scene (patch order included), the sampler and the options that steer
// the iterations. FNV-1a over their bytes, folded to 32 bits so that a sum
// of fingerprints over processes is exact in a double.
double fingerprint(const Scene& scene, const Sampler& sampler, const SolverOptions& o) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, size_t size) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  const uint64_t n = scene.patchCount();
  mix(&n, sizeof n);
  for (const Patch& p : scene.patches()) {
    mix(&p.area, sizeof p.area);
    mix(&p.centroid, sizeof p.centroid);
    mix(&p.normal, sizeof p.normal);
    mix(&p.reflectance, sizeof p.reflectance);
    mix(&p.emission, sizeof p.emission);
    mix(&p.surfaceId, sizeof p.surfaceId);
    mix(&p.triangleCount, sizeof p.triangleCount);
  }
  const char twoSided = scene.options().twoSided ? 1 : 0;
  mix(&twoSided, 1);
  const uint8_t kinds[3] = {static_cast<uint8_t>(sampler.strategy()),
                            static_cast<uint8_t>(o.estimator), static_cast<uint8_t>(o.points)};
  mix(kinds, sizeof kinds);
  mix(&o.rays, sizeof o.rays);
  mix(&o.convergenceThreshold, sizeof o.convergenceThreshold);
  mix(&o.maxIterations, sizeof o.maxIterations);
  mix(&o.seed, sizeof o.seed);
  mix(&o.batches, sizeof o.batches);
  return static_cast<double>((h ^ (h >> 32)) & 0xFFFFFFFFull);
}

}  // namespace

// Collective checks before a distributed solve, with the same outcome on
// every process: the same patch count, each patch with exactly one owner,
// and the same fingerprint everywhere.
// Returns whether any process asked to stop.
bool checkDistribution(const Scene& scene, const Sampler& sampler, const SolverOptions& o,
                       bool stop) {
  const Distribution& dist = o.distribution;
  const size_t n = scene.patchCount();
  // Sizes may differ between processes: never throw before the first sum.
  const bool sized = dist.owned.size() == n;
  const double f = fingerprint(scene, sampler, o);
  std::vector<double> v(n + 4, 0.0);
  v[0] = 1.0;
  v[1] = f;
  v[2] = stop ? 1.0 : 0.0;
  v[3] = sized ? 0.0 : 1.0;
  for (size_t i = 0; i < n && sized; ++i) v[4 + i] = dist.owned[i] ? 1.0 : 0.0;
  // The message below has n + 4 entries: first make sure n is the same
  // everywhere (a process sees a mismatch when sum n != P n; those that do
  // tell the others).
  double count[2] = {1.0, static_cast<double>(n)};
  dist.sumOverProcesses(count, 2);
  const double processes = count[0];
  double mismatch = count[1] != processes * static_cast<double>(n) ? 1.0 : 0.0;
  dist.sumOverProcesses(&mismatch, 1);
  if (mismatch > 0.0)
    throw std::invalid_argument(
        "the processes of a distributed solve have different scenes (their patch counts differ; "
        "this one has " +
        std::to_string(n) + ")");
  dist.sumOverProcesses(v.data(), v.size());
  // Every process has the same f iff sum (f_r - mean)^2 == 0; with sums only:
  // each process sends |f * P - sum f| (exact integers), summed again.
  double spread = std::abs(f * processes - v[1]);
  dist.sumOverProcesses(&spread, 1);
  if (v[3] > 0.0)
    throw std::invalid_argument("Distribution::owned must have one entry per patch (" +
                                std::to_string(n) + ") on every process");
  if (spread != 0.0)
    throw std::invalid_argument(
        "the processes of a distributed solve differ in their scene (patch order, geometry or "
        "materials), strategy or options; each must build the same scene in the same order");
  for (size_t i = 0; i < n; ++i)
    if (v[4 + i] != 1.0)
      throw std::invalid_argument(scene.describePatch(static_cast<uint32_t>(i)) + " is owned by " +
                                  std::to_string(static_cast<int64_t>(v[4 + i])) +
                                  " processes; every patch needs exactly one owner");
  return v[2] > 0.0;
}

bool exchangeDeposits(const Distribution& dist, Deposits& d, bool stopped) {
  const size_t n = d.received.size();
  std::vector<double> message(5 * n + 10, 0.0);
  for (size_t i = 0; i < n; ++i) {
    message[3 * i] = d.received[i].x;
    message[3 * i + 1] = d.received[i].y;
    message[3 * i + 2] = d.received[i].z;
    message[3 * n + i] = d.weightSum[i];
    message[4 * n + i] = d.frontWeight[i];
  }
  for (int c = 0; c < 3; ++c) {
    message[5 * n + c] = d.escaped[c];
    message[5 * n + 3 + c] = d.backFace[c];
    message[5 * n + 6 + c] = d.gatheringSurplus[c];
  }
  message[5 * n + 9] = stopped ? 1.0 : 0.0;
  dist.sumOverProcesses(message.data(), message.size());
  for (size_t i = 0; i < n; ++i) {
    d.received[i] = {message[3 * i], message[3 * i + 1], message[3 * i + 2]};
    d.weightSum[i] = message[3 * n + i];
    d.frontWeight[i] = message[4 * n + i];
  }
  for (int c = 0; c < 3; ++c) {
    d.escaped[c] = message[5 * n + c];
    d.backFace[c] = message[5 * n + 3 + c];
    d.gatheringSurplus[c] = message[5 * n + 6 + c];
  }
  return message[5 * n + 9] > 0.0;
}

void sumRaysOverProcesses(const Distribution& dist, std::vector<uint64_t>& rays) {
  std::vector<double> sum(rays.begin(), rays.end());
  dist.sumOverProcesses(sum.data(), sum.size());
  for (size_t i = 0; i < rays.size(); ++i) rays[i] = static_cast<uint64_t>(sum[i]);
}

}  // namespace hemirad::detail
