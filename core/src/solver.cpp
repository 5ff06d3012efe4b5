#include "hemirad/solver.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <glm/geometric.hpp>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "hemirad/ray_plan.h"
#include "hemirad/rng.h"
#include "hemirad/sampler.h"
#include "hemirad/sampling.h"
#include "hemirad/scene.h"

namespace hemirad {

double EnergyTotals::balanceError() const {
  double worst = 0.0;
  for (int c = 0; c < 3; ++c) {
    if (!(emitted[c] > 0.0)) continue;
    const double rest = absorbed[c] + escaped[c] + unshot[c];
    worst = std::max(worst, std::abs(emitted[c] - rest) / emitted[c]);
  }
  return worst;
}

namespace {

// Rays traced between two progress polls; also the unit of the serial,
// ray-ordered accumulation that makes results independent of thread count.
constexpr uint64_t kBlockRays = uint64_t{1} << 16;
// Iterations of one batch recorded in SolverResult::history (memory bound).
constexpr size_t kMaxHistory = 100000;

enum class Outcome : uint8_t { Miss, Front, Back };

struct RayRecord {
  double weight;
  uint32_t hit;
  uint32_t region;
  Outcome outcome;
};

uint32_t streamOf(uint32_t batch, uint32_t iteration) { return (batch << 24) | iteration; }

double sum3(const glm::dvec3& v) { return v.x + v.y + v.z; }

std::string formatNumber(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

class BatchRunner {
 public:
  BatchRunner(const Scene& scene, Sampler& sampler, const SolverOptions& opt, const Philox4x32& gen,
              const std::vector<Frame>& frames)
      : scene_(scene), sampler_(sampler), opt_(opt), gen_(gen), frames_(frames) {}

  struct Output {
    std::vector<glm::dvec3> received;  // W, per patch
    std::vector<uint64_t> rays;
    EnergyTotals energy;
    uint32_t iterations = 0;
    bool converged = false;
    bool budgetSpent = false;        // stopped because no ray was left
    bool iterationsReached = false;  // stopped because MaxIterations was reached
    bool aborted = false;
    double unshotFraction = 0.0;  // unshot / emitted power when the batch stopped
    uint64_t spent = 0;           // rays all processes traced in the batch
    struct Step {
      uint32_t iteration;  // 1-based
      uint64_t rays;       // rays traced in the batch so far (all processes)
      std::chrono::steady_clock::time_point when;
      double unshotFraction;  // after the iteration
    };
    std::vector<Step> steps;  // at most kMaxHistory per batch
  };

  /// `progress(raysDoneInBatch, iteration)` returns false to abort; it is
  /// called after every block of kBlockRays rays (and at least once per iteration).
  Output run(uint32_t batch, uint64_t budget,
             const std::function<bool(uint64_t, uint32_t)>& progress);

 private:
  void traceBlock(uint32_t stream, const std::vector<uint64_t>& counts,
                  const std::vector<uint64_t>& offsets, uint64_t begin, uint64_t end,
                  std::vector<RayRecord>& records) const;

  const Scene& scene_;
  Sampler& sampler_;
  const SolverOptions& opt_;
  const Philox4x32& gen_;
  const std::vector<Frame>& frames_;
};

void BatchRunner::traceBlock(uint32_t stream, const std::vector<uint64_t>& counts,
                             const std::vector<uint64_t>& offsets, uint64_t begin, uint64_t end,
                             std::vector<RayRecord>& records) const {
  const bool twoSided = scene_.options().twoSided;
  const auto& patches = scene_.patches();
  tbb::parallel_for(
      tbb::blocked_range<uint64_t>(begin, end, 256), [&](const tbb::blocked_range<uint64_t>& r) {
        std::vector<DirectionSample> dirs;
        auto p = static_cast<uint32_t>(std::upper_bound(offsets.begin(), offsets.end(), r.begin()) -
                                       offsets.begin() - 1);
        for (uint64_t a = r.begin(); a < r.end();) {
          while (offsets[p + 1] <= a) ++p;
          const uint64_t segEnd = std::min<uint64_t>(r.end(), offsets[p + 1]);
          const uint64_t first = a - offsets[p];
          dirs.resize(segEnd - a);
          sampler_.sample(p, counts[p], first, first + (segEnd - a), gen_, stream, dirs.data());
          const bool planar = patches[p].planar;
          for (uint64_t q = a; q < segEnd; ++q) {
            const uint64_t local = q - offsets[p];
            const auto u = RayRandom(gen_, {stream, p, local}).uniforms(0);
            const DirectionSample& d = dirs[q - a];
            const SurfacePoint from = scene_.samplePoint(p, u[0], u[1], u[2]);
            // Directions are cosine-distributed about the normal of the point
            // they leave: the patch frame, turned onto the triangle's normal
            // where the patch is not flat.
            const Frame frame =
                planar ? frames_[p] : turnedFrame(frames_[p], scene_.triangleNormal(from.triangle));
            // Two-sided patches shoot from either face with probability 1/2.
            const double side = (twoSided && u[3] < 0.5) ? -1.0 : 1.0;
            const glm::dvec3 dir = glm::normalize(d.local.x * frame.t + d.local.y * frame.b +
                                                  side * d.local.z * frame.n);
            const glm::dvec3 origin =
                from.position + (side * scene_.triangleOffset(from.triangle)) * frame.n;
            const Hit hit = scene_.traceFrom(p, from, origin, dir);
            RayRecord& rec = records[q - begin];
            rec.weight = d.weight;
            rec.region = d.region;
            rec.hit = hit.patch;
            rec.outcome = hit.patch == kNoPatch ? Outcome::Miss
                                                : (hit.frontFace ? Outcome::Front : Outcome::Back);
          }
          a = segEnd;
        }
      });
}

BatchRunner::Output BatchRunner::run(uint32_t batch, uint64_t budget,
                                     const std::function<bool(uint64_t, uint32_t)>& progress) {
  const size_t n = scene_.patchCount();
  const auto& patches = scene_.patches();
  const Distribution& dist = opt_.distribution;
  const bool distributed = dist.active();
  Output out;
  out.received.assign(n, glm::dvec3(0.0));
  out.rays.assign(n, 0);

  std::vector<glm::dvec3> unshot(n);
  double areaSum = 0.0, rhoArea = 0.0;
  const double faces = scene_.options().twoSided ? 2.0 : 1.0;
  for (size_t i = 0; i < n; ++i) {
    unshot[i] = patches[i].emission * (faces * patches[i].area);
    out.energy.emitted += unshot[i];
    areaSum += patches[i].area;
    rhoArea += patches[i].area * sum3(patches[i].reflectance) / 3.0;
  }
  const double emittedSum = sum3(out.energy.emitted);
  if (!(emittedSum > 0.0)) {
    out.converged = true;
    return out;
  }
  // First guess of the per-iteration decay of unshot power; measured after.
  double ratio = areaSum > 0.0 ? rhoArea / areaSum : 0.0;

  sampler_.beginBatch();
  std::vector<double> weights(n);
  std::vector<uint64_t> offsets(n + 1), mine;
  std::vector<glm::dvec3> share(n, glm::dvec3(0.0)), fresh(n, glm::dvec3(0.0));
  std::vector<double> weightSum(n);
  std::vector<RayRecord> records;
  std::vector<uint32_t> regionLog, hitLog;
  std::vector<double> message;  // what one iteration sums over processes
  uint64_t remaining = budget;
  uint64_t done = 0;          // rays this process traced in the batch
  uint64_t globalBefore = 0;  // rays all processes traced in earlier iterations

  for (uint32_t it = 0; it < opt_.maxIterations; ++it) {
    double unshotSum = 0.0;
    for (size_t i = 0; i < n; ++i) unshotSum += (weights[i] = sum3(unshot[i]));
    // Patches holding power now (ignoring rounding residues of shot power).
    uint64_t holders = 0;
    for (size_t i = 0; i < n; ++i) holders += weights[i] > 1e-12 * unshotSum;
    if (unshotSum <= opt_.convergenceThreshold * emittedSum) {
      out.converged = true;
      break;
    }
    if (remaining == 0) {
      out.budgetSpent = true;
      break;
    }
    const uint32_t stream = streamOf(batch, it);
    const uint64_t rays =
        raysThisIteration(remaining, ratio, unshotSum / emittedSum, opt_.convergenceThreshold,
                          opt_.maxIterations - it, holders);
    const double offset = toUnit(gen_({0, kNoPatch, stream, 0})[0]);
    // The counts are a function of the (replicated) unshot power, so they are
    // the same on every process; this process traces those of its patches.
    const std::vector<uint64_t> counts = systematicCounts(weights, rays, offset);
    if (distributed) {
      mine.assign(n, 0);
      for (size_t i = 0; i < n; ++i)
        if (dist.owned[i]) mine[i] = counts[i];
    }
    const std::vector<uint64_t>& traced = distributed ? mine : counts;
    sampler_.beginIteration(traced, stream, gen_);
    offsets[0] = 0;
    for (size_t i = 0; i < n; ++i) {
      offsets[i + 1] = offsets[i] + traced[i];
      share[i] = counts[i] > 0 ? unshot[i] / static_cast<double>(counts[i]) : glm::dvec3(0.0);
      weightSum[i] = 0.0;
    }
    const uint64_t local = offsets[n];
    const bool logRays = sampler_.observes();
    if (logRays) {
      regionLog.resize(local);
      hitLog.resize(local);
    }

    bool stopped = false;  // this process's progress callback said stop
    glm::dvec3 escaped(0.0), backFace(0.0);
    for (uint64_t begin = 0; begin < local && !stopped; begin += kBlockRays) {
      const uint64_t end = std::min(local, begin + kBlockRays);
      records.resize(end - begin);
      traceBlock(stream, traced, offsets, begin, end, records);
      // Serial, in ray order: the sums do not depend on the thread count.
      auto p = static_cast<uint32_t>(std::upper_bound(offsets.begin(), offsets.end(), begin) -
                                     offsets.begin() - 1);
      for (uint64_t q = begin; q < end; ++q) {
        while (offsets[p + 1] <= q) ++p;
        const RayRecord& rec = records[q - begin];
        const glm::dvec3 power = share[p] * rec.weight;
        weightSum[p] += rec.weight;
        ++out.rays[p];
        switch (rec.outcome) {
          case Outcome::Miss:
            escaped += power;
            break;
          case Outcome::Back:
            backFace += power;
            break;
          case Outcome::Front:
            fresh[rec.hit] += power;
            break;
        }
        if (logRays) {
          regionLog[q] = rec.region;
          hitLog[q] = rec.outcome == Outcome::Front ? rec.hit : kNoPatch;
        }
      }
      done += end - begin;
      // Progress in rays of the whole solve: this process's share of the
      // iteration stands for the iteration.
      const uint64_t estimate =
          globalBefore +
          static_cast<uint64_t>(static_cast<double>(rays) * static_cast<double>(end) / local);
      if (progress && !progress(distributed ? estimate : done, it)) stopped = true;
    }
    out.aborted = stopped;
    if (distributed) {
      // One message per iteration: received power and weights sent (3 + 1
      // doubles per patch), escaped and back-face power, the abort flag.
      // Only a patch's owner sends its weights, so their sum is exact.
      message.assign(4 * n + 7, 0.0);
      for (size_t i = 0; i < n; ++i) {
        message[3 * i] = fresh[i].x;
        message[3 * i + 1] = fresh[i].y;
        message[3 * i + 2] = fresh[i].z;
        message[3 * n + i] = weightSum[i];
      }
      for (int c = 0; c < 3; ++c) {
        message[4 * n + c] = escaped[c];
        message[4 * n + 3 + c] = backFace[c];
      }
      message[4 * n + 6] = stopped ? 1.0 : 0.0;
      dist.sumOverProcesses(message.data(), message.size());
      for (size_t i = 0; i < n; ++i) {
        fresh[i] = {message[3 * i], message[3 * i + 1], message[3 * i + 2]};
        weightSum[i] = message[3 * n + i];
      }
      for (int c = 0; c < 3; ++c) {
        escaped[c] = message[4 * n + c];
        backFace[c] = message[4 * n + 3 + c];
      }
      out.aborted = message[4 * n + 6] > 0.0;
    }
    out.energy.escaped += escaped;
    out.energy.absorbed += backFace;
    out.energy.backFace += backFace;

    // What each shooter sent is share * (sum of its weights), which is what
    // leaves its unshot power: the balance holds by construction. A complete
    // iteration sends all of it (the weights sum to the count, to rounding);
    // an aborted one keeps what it did not send. From here on every process
    // computes the same numbers from the same sums.
    double nextSum = 0.0;
    for (uint32_t i = 0; i < n; ++i) {
      if (counts[i] > 0) {
        if (!out.aborted && std::abs(weightSum[i] - counts[i]) > 1e-6 * counts[i]) {
          throw std::logic_error(std::string("sampler ") + strategySpec(sampler_.strategy()).name +
                                 " broke the weight contract on " + scene_.describePatch(i) +
                                 ": weights sum to " + std::to_string(weightSum[i]) + " for " +
                                 std::to_string(counts[i]) + " rays");
        }
        const glm::dvec3 before = unshot[i];
        unshot[i] -= share[i] * weightSum[i];
        // What is left of a fully shot patch is rounding (1e-16 of what it
        // had), of either sign: count it as absorbed, so that no patch holds
        // a sliver of negative power and the balance stays exact.
        for (int c = 0; c < 3; ++c)
          if (std::abs(unshot[i][c]) <= 1e-9 * std::abs(before[c])) {
            out.energy.absorbed[c] += unshot[i][c];
            unshot[i][c] = 0.0;
          }
      }
      const glm::dvec3 rho = patches[i].reflectance;
      unshot[i] += rho * fresh[i];
      nextSum += sum3(unshot[i]);
      out.energy.absorbed += (1.0 - rho) * fresh[i];
      out.received[i] += fresh[i];
      fresh[i] = glm::dvec3(0.0);
    }
    if (logRays && !out.aborted) {
      IterationRays view;
      view.rayOffset = offsets.data();
      view.region = regionLog.data();
      view.hitPatch = hitLog.data();
      view.patchCount = n;
      sampler_.observe(view);
    }
    remaining -= rays;
    globalBefore += rays;
    out.iterations = it + 1;
    if (out.steps.size() < kMaxHistory)
      out.steps.push_back(
          {it + 1, globalBefore, std::chrono::steady_clock::now(), nextSum / emittedSum});
    // The observed decay, power kept by patches without rays included: the
    // plan then sees how fast the unshot power really falls.
    ratio = std::clamp(nextSum / unshotSum, 0.0, 0.9999);
    if (out.aborted) break;
  }
  double unshotSum = 0.0;
  for (const auto& u : unshot) unshotSum += sum3(u);
  out.unshotFraction = unshotSum / emittedSum;
  if (!out.converged && !out.aborted) {
    out.converged = unshotSum <= opt_.convergenceThreshold * emittedSum;
    // The loop ran through MaxIterations without a break: whatever is left of
    // the budget, the iteration bound stopped it (the plan gives the last
    // allowed iteration every remaining ray, so `remaining` is 0 then).
    if (!out.converged && !out.budgetSpent) out.iterationsReached = true;
  }
  for (const auto& u : unshot) out.energy.unshot += u;
  out.spent = globalBefore;
  if (distributed) {
    // Rays per patch: only the owner counted them, so the sum is exact.
    std::vector<double> rays(out.rays.begin(), out.rays.end());
    dist.sumOverProcesses(rays.data(), rays.size());
    for (size_t i = 0; i < n; ++i) out.rays[i] = static_cast<uint64_t>(rays[i]);
  }
  return out;
}

// sqrt(area-weighted mean over patches and channels of SE^2) / (area-weighted
// mean over patches and channels of B), SE the standard error of the mean of
// `done` batches from the Welford sums m2 (SolverResult::batchHistory). 0
// (unknown) below 2 batches or without light: outputs hold no NaN.
double relativeError(const std::vector<Patch>& patches, const std::vector<glm::dvec3>& mean,
                     const std::vector<glm::dvec3>& m2, uint32_t done) {
  if (done < 2) return 0.0;
  const double k = done;
  double se2 = 0.0, b = 0.0, area = 0.0;  // sums of A * (sum over channels), and of A
  for (size_t i = 0; i < patches.size(); ++i) {
    se2 += patches[i].area * sum3(m2[i]) / (k * (k - 1.0));
    b += patches[i].area * sum3(mean[i]);
    area += patches[i].area;
  }
  return b > 0.0 ? std::sqrt(se2 / (3.0 * area)) / (b / (3.0 * area)) : 0.0;
}

void checkOptions(const SolverOptions& o) {
  // The settings table's ranges (settings.h); whole numbers beyond 2^53 are
  // compared exactly.
  std::string error;
  if (o.rays == 0 || o.rays > static_cast<uint64_t>(kMaxRays))
    error = "Rays is " + std::to_string(o.rays) + "; it must be in [1, 2^62]";
  else if (o.threads < 0)
    error = "NumberOfThreads is " + std::to_string(o.threads) + "; it must be >= 0 (0: all cores)";
  if (error.empty()) error = rangeError(Setting::ConvergenceThreshold, o.convergenceThreshold);
  if (error.empty()) error = rangeError(Setting::MaxIterations, o.maxIterations);
  if (error.empty()) error = rangeError(Setting::Batches, o.batches);
  if (error.empty()) error = rangeError(Setting::NumberOfThreads, o.threads);
  if (!error.empty()) throw std::invalid_argument(error);
}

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
  const auto strategy = static_cast<uint8_t>(sampler.strategy());
  mix(&strategy, 1);
  mix(&o.rays, sizeof o.rays);
  mix(&o.convergenceThreshold, sizeof o.convergenceThreshold);
  mix(&o.maxIterations, sizeof o.maxIterations);
  mix(&o.seed, sizeof o.seed);
  mix(&o.batches, sizeof o.batches);
  return static_cast<double>((h ^ (h >> 32)) & 0xFFFFFFFFull);
}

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

}  // namespace

SolverResult solve(const Scene& scene, Sampler& sampler, const SolverOptions& opt) {
  checkOptions(opt);
  const auto start = std::chrono::steady_clock::now();
  const size_t n = scene.patchCount();
  const auto& patches = scene.patches();
  SolverResult res;
  res.radiosity.assign(n, glm::dvec3(0.0));
  res.irradiance.assign(n, glm::dvec3(0.0));
  res.radiosityStdError.assign(n, glm::dvec3(0.0));
  res.transportRays.assign(n, 0);
  res.complexity.assign(n, 0.0);

  std::vector<Frame> frames;
  frames.reserve(n);
  for (const auto& p : patches)
    frames.emplace_back(p.triangleCount > 0 ? p.normal : glm::dvec3(0.0, 0.0, 1.0));

  const Philox4x32 gen(opt.seed);
  const double faces = scene.options().twoSided ? 2.0 : 1.0;
  uint32_t batches = static_cast<uint32_t>(std::min<uint64_t>(opt.batches, opt.rays));
  const int threads = opt.threads > 0 ? opt.threads : tbb::info::default_concurrency();
  tbb::task_arena arena(threads);

  std::vector<glm::dvec3> m2(n, glm::dvec3(0.0));  // Welford over batches
  uint32_t done = 0;
  bool budgetSpent = false, iterationsReached = false;
  uint32_t notConverged = 0;  // finished batches above the threshold
  double worstUnshot = 0.0;   // the largest unshot fraction of a finished batch
  uint64_t tracedRays = 0;    // transport rays traced, those of an aborted batch included
  uint64_t spentBefore = 0;   // rays (all processes) of the batches before this one
  auto since = [&start](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(t - start).count();
  };
  const StrategySpec& strategy = strategySpec(sampler.strategy());
  const bool subdivides = strategy.criterion != nullptr;
  arena.execute([&] {
    // Progress is the fraction of Rays traced: subdivision rays first, then
    // transport rays, polled every kBlockRays rays (see BatchRunner::run).
    const std::string preparing =
        subdivides ? "Subdividing hemispheres (" + std::string(strategy.name) + ")"
                   : "Preparing the solve";
    bool stop = opt.progress && !opt.progress(0.0, preparing);
    if (opt.distribution.active()) stop = checkDistribution(scene, sampler, opt, stop);
    if (stop) {
      res.aborted = true;
      return;
    }
    // Preprocessing may use at most half of the budget (Sampler::setProbeBudget).
    sampler.setProbeBudget(opt.rays / 2);
    // Progress (and a stop) during the subdivision too, in serial solves: a
    // process of a distributed solve must not leave alone (the others would
    // wait for its sums), so there a stop waits for the first iteration.
    if (subdivides && opt.progress && !opt.distribution.active())
      sampler.setPreparationProgress([&](double fraction) {
        return opt.progress(0.0, preparing + ": " +
                                     std::to_string(static_cast<int>(100.0 * fraction)) +
                                     "% of the patches");
      });
    try {
      res.subdivisionRayCount = sampler.prepare(scene, gen);
    } catch (const PreparationAborted&) {
      sampler.setPreparationProgress(nullptr);
      res.aborted = true;
      return;
    }
    sampler.setPreparationProgress(nullptr);
    for (uint32_t i = 0; i < n; ++i) res.complexity[i] = sampler.complexity(i);
    const double rayBudget = static_cast<double>(opt.rays);
    if (subdivides && opt.progress &&
        !opt.progress(std::min(1.0, res.subdivisionRayCount / rayBudget),
                      "Subdivided hemispheres (" + std::to_string(res.subdivisionRayCount) +
                          " probe rays)")) {
      res.aborted = true;
      return;
    }
    // Subdivision rays come out of the same budget as transport rays.
    if (res.subdivisionRayCount >= opt.rays) {
      res.warnings.push_back("the hemisphere subdivision used " +
                             std::to_string(res.subdivisionRayCount) + " rays, all of Rays (" +
                             std::to_string(opt.rays) +
                             "): no transport was done; raise Rays or lower MaxLevel");
      return;
    }
    const uint64_t transport = opt.rays - res.subdivisionRayCount;
    batches = static_cast<uint32_t>(std::min<uint64_t>(batches, transport));
    BatchRunner runner(scene, sampler, opt, gen, frames);
    uint64_t before = 0;
    for (uint32_t b = 0; b < batches && !res.aborted; ++b) {
      const uint64_t budget = transport / batches + (b < transport % batches ? 1 : 0);
      const std::string phase = "Shooting rays: batch " + std::to_string(b + 1) + " of " +
                                std::to_string(batches) + ", iteration ";
      auto report = [&](uint64_t raysDone, uint32_t iteration) {
        const double traced = static_cast<double>(res.subdivisionRayCount + before + raysDone);
        return !opt.progress || opt.progress(std::min(1.0, traced / rayBudget),
                                             phase + std::to_string(iteration + 1));
      };
      const BatchRunner::Output o = runner.run(b, budget, report);
      before += budget;
      for (const uint64_t r : o.rays) tracedRays += r;
      for (const auto& step : o.steps)
        res.history.push_back(
            {b, step.iteration, spentBefore + step.rays, since(step.when), step.unshotFraction});
      spentBefore += o.spent;
      res.aborted = o.aborted;
      // An aborted batch stopped part-way through an iteration, so it is
      // biased low; it is used only when no batch finished (marked partial).
      if (o.aborted && done > 0) break;
      budgetSpent |= o.budgetSpent;
      iterationsReached |= o.iterationsReached;
      notConverged += o.converged ? 0 : 1;
      worstUnshot = std::max(worstUnshot, o.unshotFraction);
      res.iterations = std::max(res.iterations, o.iterations);
      ++done;
      const double k = done;
      for (size_t i = 0; i < n; ++i) {
        res.transportRays[i] += o.rays[i];
        // Irradiance per unit area of emitting, receiving face(s).
        const glm::dvec3 h =
            patches[i].area > 0.0 ? o.received[i] / (faces * patches[i].area) : glm::dvec3(0.0);
        const glm::dvec3 b = patches[i].emission + patches[i].reflectance * h;
        const glm::dvec3 delta = b - res.radiosity[i];
        res.radiosity[i] += delta / k;
        m2[i] += delta * (b - res.radiosity[i]);
        res.irradiance[i] += (h - res.irradiance[i]) / k;
      }
      res.batchHistory.push_back({b, spentBefore, since(std::chrono::steady_clock::now()),
                                  relativeError(patches, res.radiosity, m2, done)});
      res.energy.emitted += o.energy.emitted;
      res.energy.absorbed += o.energy.absorbed;
      res.energy.backFace += o.energy.backFace;
      res.energy.escaped += o.energy.escaped;
      res.energy.unshot += o.energy.unshot;
    }
  });

  if (done == 0) {
    // Aborted before any transport: only the emission is known.
    for (size_t i = 0; i < n; ++i) res.radiosity[i] = patches[i].emission;
    const double faces = scene.options().twoSided ? 2.0 : 1.0;
    for (const auto& p : patches) res.energy.emitted += p.emission * (faces * p.area);
    res.energy.unshot = res.energy.emitted;
  }
  const double k = std::max<uint32_t>(done, 1);
  res.energy.emitted /= k;
  res.energy.absorbed /= k;
  res.energy.backFace /= k;
  res.energy.escaped /= k;
  res.energy.unshot /= k;
  for (size_t i = 0; i < n; ++i) {
    // With one batch there is no spread to measure: report the value itself
    // as the (conservative) error rather than a false zero.
    res.radiosityStdError[i] = done >= 2 ? glm::sqrt(m2[i] / (k * (k - 1.0)))
                                         : glm::abs(res.radiosity[i] - patches[i].emission);
    res.transportRayCount += res.transportRays[i];
  }
  res.converged = done > 0 && notConverged == 0 && !res.aborted;
  res.worstUnshotFraction = worstUnshot;
  res.tracedRayCount = res.subdivisionRayCount + tracedRays;

  if (!(scene.totalEmittedPowerSum() > 0.0))
    res.warnings.push_back("no patch emits light: every radiosity is zero");
  if (res.aborted)
    res.warnings.push_back("the solve was aborted after " + std::to_string(res.tracedRayCount) +
                           " of " + std::to_string(opt.rays) + " rays: the result is partial (" +
                           std::to_string(done) + " of " + std::to_string(batches) + " batches" +
                           (done <= 1 ? ", the error estimate is unreliable" : "") + ")");
  // With threshold 0 the budget is meant to end the solve: no warning then.
  if (notConverged > 0 && !res.aborted && opt.convergenceThreshold > 0.0) {
    // Convergence is judged per batch: state the worst batch, the one that
    // failed the threshold, and only then the mean (which may be below it).
    const std::string iterationBound = "MaxIterations (" + std::to_string(opt.maxIterations) + ")";
    std::ostringstream s;
    s << "unshot power is above ConvergenceThreshold " << opt.convergenceThreshold << " in "
      << notConverged << " of " << done << " batches (the worst stopped with "
      << formatNumber(worstUnshot) << " of its emitted power unshot; mean over batches "
      << formatNumber(sum3(res.energy.unshot) / std::max(1e-300, sum3(res.energy.emitted))) << ", "
      << formatNumber(sum3(res.energy.unshot)) << " W): stopped because ";
    if (budgetSpent && iterationsReached)
      s << "the ray budget (Rays) was spent in some batches and " << iterationBound
        << " was reached in others; radiosity misses that power (raise Rays and MaxIterations)";
    else if (iterationsReached)
      s << iterationBound << " was reached; radiosity misses that power (raise MaxIterations)";
    else
      s << "the ray budget (Rays) was spent; radiosity misses that power (raise Rays)";
    res.warnings.push_back(s.str());
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace hemirad
