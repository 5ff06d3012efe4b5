#include "batch.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <stdexcept>
#include <string>

#include "distribution.h"
#include "hemirad/ray_plan.h"
#include "hemirad/sampler.h"
#include "hemirad/scene.h"
#include "ray_caster.h"

namespace hemirad::detail {

struct BatchRunner::State {
  std::vector<glm::dvec3> unshot;  ///< W per patch, replicated on every process
  double emittedSum = 0.0;         ///< W, all channels
  double ratio = 0.0;              ///< observed decay of the unshot power per iteration
  uint64_t remaining = 0;          ///< rays left in the batch's budget
  uint64_t done = 0;               ///< rays this process traced in the batch
  uint64_t globalBefore = 0;       ///< rays all processes traced in earlier iterations
  IterationPlan plan;
  std::vector<double> weights;  ///< the plan's: unshot power per patch, all channels
  /// W per patch that the rays shoot: the unshot power, less the control
  /// variate's field when there is one
  std::vector<glm::dvec3> shot;
  /// Per patch, over the batch's iterations so far: the weights of its rays,
  /// and of those that met a front face (Deposits::frontWeight).
  std::vector<double> rayWeight, frontWeight;
  IterationView view;  ///< the plan, as the estimator sees it
  Deposits deposits;
  std::vector<RayRecord> records;
  std::vector<uint32_t> regionLog, hitLog;  ///< for samplers that observe()
};

BatchRunner::BatchRunner(const Scene& scene, Sampler& sampler, const Estimator& estimator,
                         const SolverOptions& options, const PointSet& points,
                         const std::vector<Frame>& frames)
    : scene_(scene),
      sampler_(sampler),
      estimator_(estimator),
      opt_(options),
      points_(points),
      frames_(frames) {
  const double faces = scene.options().twoSided ? 2.0 : 1.0;
  for (const Patch& P : scene.patches()) shootingArea_.push_back(faces * P.area);
  // Fixed for the solve (the sampler is prepared): IterationView::twoWay.
  // A strategy that learns from each iteration's rays (observes()) knows a
  // subdivided patch's density only on the process that traces it, so such
  // patches shoot plainly in every run: distributed stays equal to serial.
  std::vector<uint8_t> densityKnown(scene.patchCount());
  for (uint32_t i = 0; i < scene.patchCount(); ++i) {
    densityKnown[i] = !sampler.observes() || sampler.cosineDistributed(i);
    twoWay_.push_back(densityKnown[i] && scene.patch(i).coincidentWith == kNoPatch);
  }
  if (options.directLight) direct_ = std::make_unique<DirectLight>(scene, densityKnown);
  // The control variate's gathering assumes symmetric visibility, which a
  // surface modelled twice breaks (as for bidirectional transfers).
  fieldGathers_ = options.controlVariate && scene.coincidentPatchCount() == 0;
  mixesLines_ = options.estimator == EstimatorKind::Bidirectional;
  // Patches without area (no triangle left) neither shoot nor receive.
  for (const Patch& P : scene.patches()) {
    hasArea_.push_back(P.triangleCount > 0 && P.area > 0.0);
    areaPatches_ += hasArea_.back();
  }
}

BatchOutput BatchRunner::run(uint32_t batch, uint64_t budget, const Progress& progress) {
  BatchOutput out;
  State s;
  s.remaining = budget;
  start(s, out);
  if (!(s.emittedSum > 0.0)) {
    out.converged = true;
    return out;
  }
  sampler_.beginBatch();
  for (uint32_t it = 0; it < opt_.maxIterations; ++it) {
    if (!plan(s, batch, it, out)) break;
    bool stopped = shoot(s, progress, out);
    if (!stopped && !s.plan.nextEvent.empty()) stopped = shootDirect(s, progress, out);
    out.aborted = stopped;
    if (opt_.distribution.active())
      out.aborted = exchangeDeposits(opt_.distribution, s.deposits, stopped);
    bookkeeping(s, out);
    if (out.aborted) break;
  }
  finish(s, out);
  return out;
}

// The emitted power is the first unshot power; the first guess of its decay
// per iteration is the area-weighted mean reflectance (measured after).
void BatchRunner::start(State& s, BatchOutput& out) const {
  const size_t n = scene_.patchCount();
  const auto& patches = scene_.patches();
  out.received.assign(n, glm::dvec3(0.0));
  out.rays.assign(n, 0);
  s.unshot.resize(n);
  double areaSum = 0.0, rhoArea = 0.0;
  for (size_t i = 0; i < n; ++i) {
    s.unshot[i] = patches[i].emission * shootingArea_[i];
    out.energy.emitted += s.unshot[i];
    areaSum += patches[i].area;
    rhoArea += patches[i].area * sum3(patches[i].reflectance) / 3.0;
  }
  s.emittedSum = sum3(out.energy.emitted);
  s.ratio = areaSum > 0.0 ? rhoArea / areaSum : 0.0;
  s.deposits.reset(n);
  s.rayWeight.assign(n, 0.0);
  s.frontWeight.assign(n, 0.0);
}

// Rays of the iteration spread over the patches in proportion to their
// unshot power (systematic sampling); false when the batch stops first
// (converged, or no ray left).
bool BatchRunner::plan(State& s, uint32_t batch, uint32_t it, BatchOutput& out) {
  const size_t n = scene_.patchCount();
  IterationPlan& p = s.plan;
  std::vector<double>& weights = s.weights;
  weights.resize(n);
  p.unshotSum = 0.0;
  for (size_t i = 0; i < n; ++i) p.unshotSum += (weights[i] = sum3(s.unshot[i]));
  // Patches holding power now (ignoring rounding residues of shot power).
  uint64_t holders = 0;
  for (size_t i = 0; i < n; ++i) holders += weights[i] > 1e-12 * p.unshotSum;
  if (p.unshotSum <= opt_.convergenceThreshold * s.emittedSum) {
    out.converged = true;
    return false;
  }
  if (s.remaining == 0) {
    out.budgetSpent = true;
    return false;
  }
  p.iteration = it;
  p.stream = streamOf(batch, it);
  p.rays = raysThisIteration(s.remaining, s.ratio, p.unshotSum / s.emittedSum,
                             opt_.convergenceThreshold, opt_.maxIterations - it, holders);
  planCounts(s, it == 0 && direct_ && direct_->active() && p.rays >= 2);
  p.traced = p.counts;
  if (opt_.distribution.active())
    for (size_t i = 0; i < n; ++i)
      if (!opt_.distribution.owned[i]) p.traced[i] = 0;
  // Every process knows every patch's strata: the reverse densities of
  // bidirectional transfers and direct light read those of patches that
  // other processes trace.
  sampler_.beginIteration(p.counts, p.stream, points_);
  p.offsets.assign(n + 1, 0);
  p.share.resize(n);
  for (size_t i = 0; i < n; ++i) {
    p.offsets[i + 1] = p.offsets[i] + p.traced[i];
    p.share[i] = p.counts[i] > 0 ? s.shot[i] / static_cast<double>(p.counts[i]) : glm::dvec3(0.0);
  }
  s.view = {p.share.data(), s.shot.data(), p.counts.data(), shootingArea_.data(), twoWay_.data()};
  s.deposits.reset(n);
  return true;
}

// This process's rays of the iteration, traced and estimated block by block,
// with a progress poll after each; true when the poll said stop.
bool BatchRunner::shoot(State& s, const Progress& progress, BatchOutput& out) {
  const IterationPlan& p = s.plan;
  const uint64_t local = p.offsets.back();
  if (sampler_.observes()) {
    s.regionLog.resize(local);
    s.hitLog.resize(local);
  }
  for (uint64_t begin = 0; begin < local; begin += kBlockRays) {
    const uint64_t end = std::min(local, begin + kBlockRays);
    s.records.resize(end - begin);
    trace(p, begin, end, s.records);
    estimate(s, begin, end, out);
    s.done += end - begin;
    // Progress in rays of the whole solve: this process's share of the
    // iteration stands for the iteration.
    const uint64_t estimate =
        s.globalBefore +
        static_cast<uint64_t>(static_cast<double>(p.rays) * static_cast<double>(end) / local);
    if (progress && !progress(opt_.distribution.active() ? estimate : s.done, p.iteration))
      return true;
  }
  return false;
}

// Rays [begin, end) of the iteration (in patch order) to records, in parallel:
// each ray is a pure function of its (stream, patch, index).
void BatchRunner::trace(const IterationPlan& plan, uint64_t begin, uint64_t end,
                        std::vector<RayRecord>& records) const {
  const auto& offsets = plan.offsets;
  const RayCaster caster(scene_, sampler_, points_, frames_);
  tbb::parallel_for(
      tbb::blocked_range<uint64_t>(begin, end, 256), [&](const tbb::blocked_range<uint64_t>& r) {
        std::vector<DirectionSample> dirs;
        std::vector<double> scratch;
        std::vector<CastRay> rays;
        auto p = static_cast<uint32_t>(std::upper_bound(offsets.begin(), offsets.end(), r.begin()) -
                                       offsets.begin() - 1);
        for (uint64_t a = r.begin(); a < r.end();) {
          while (offsets[p + 1] <= a) ++p;
          const uint64_t segEnd = std::min<uint64_t>(r.end(), offsets[p + 1]);
          rays.resize(segEnd - a);
          caster.castRun(p, plan.traced[p], a - offsets[p], segEnd - a, plan.stream, rays.data(),
                         dirs, scratch);
          for (uint64_t q = a; q < segEnd; ++q) record(plan, p, rays[q - a], records[q - begin]);
          a = segEnd;
        }
      });
}

// A cast ray of patch p as the estimators see it.
void BatchRunner::record(const IterationPlan& plan, uint32_t p, const CastRay& ray,
                         RayRecord& rec) const {
  const Hit& hit = ray.hit;
  rec.weight = ray.sample.weight;
  rec.region = ray.sample.region;
  rec.hit = hit.patch;
  rec.outcome = hit.patch == kNoPatch ? RayOutcome::Miss
                                      : (hit.frontFace ? RayOutcome::Front : RayOutcome::Back);
  rec.delivered = 1.0;
  rec.reverseDensity = mixesLines_ && rec.outcome == RayOutcome::Front
                           ? reverseDensity(plan, hit.patch, hit.triangle, ray.dir)
                           : 1.0;
  if (rec.outcome == RayOutcome::Front && !plan.nextEvent.empty() && plan.nextEvent[hit.patch] > 0)
    rec.delivered = deliveredShare(plan, p, rec, ray.sample.local.z,
                                   std::abs(glm::dot(ray.dir, scene_.triangleNormal(hit.triangle))),
                                   hit.distance);
}

// The density of patch j's rays back along a line of direction `dir` that
// reached j's `triangle` (RayRecord::reverseDensity): its sampler's, in the
// triangle's frame, the side it was met from mirrored onto the normal.
double BatchRunner::reverseDensity(const IterationPlan& plan, uint32_t j, uint32_t triangle,
                                   const glm::dvec3& dir) const {
  // Read only for lines both ends of which are two-way (and for next-event
  // emitters, which are): nothing to look up otherwise.
  if (plan.counts[j] == 0 || !twoWay_[j] || sampler_.cosineDistributed(j)) return 1.0;
  const Frame frame = scene_.patch(j).planar
                          ? frames_[j]
                          : turnedFrame(frames_[j], scene_.triangleNormal(triangle));
  const glm::dvec3 back = -dir;
  return sampler_.relativeDensity(j, glm::dvec3(glm::dot(back, frame.t), glm::dot(back, frame.b),
                                                std::abs(glm::dot(back, frame.n))));
}

// Records of rays [begin, end) to deposits, serially and in ray order, one
// estimator call per run of a patch's rays: the sums do not depend on the
// thread count.
void BatchRunner::estimate(State& s, uint64_t begin, uint64_t end, BatchOutput& out) const {
  const auto& offsets = s.plan.offsets;
  auto p = static_cast<uint32_t>(std::upper_bound(offsets.begin(), offsets.end(), begin) -
                                 offsets.begin() - 1);
  for (uint64_t a = begin; a < end;) {
    while (offsets[p + 1] <= a) ++p;
    const uint64_t segEnd = std::min<uint64_t>(end, offsets[p + 1]);
    const RayRecord* first = s.records.data() + (a - begin);
    estimator_.deposit(s.view, p, first, segEnd - a, s.deposits);
    gatherField(s, p, first, segEnd - a);
    out.rays[p] += segEnd - a;
    if (sampler_.observes())
      for (uint64_t q = a; q < segEnd; ++q) {
        const RayRecord& rec = first[q - a];
        s.regionLog[q] = rec.region;
        s.hitLog[q] = rec.outcome == RayOutcome::Front ? rec.hit : kNoPatch;
      }
    a = segEnd;
  }
}

// The control variate. An iteration shoots the unshot power U_i of every
// patch i (shooting area a_i). Take out of it a field: a radiosity c_i per
// patch, known before the iteration, here the patch's unshot radiosity
// U_i / a_i capped at a constant c (per channel). The rays shoot the
// residual U_i - c_i a_i (>= 0) as usual, and the field is gathered instead:
// it sends to the front of patch j the power sum_m c_m a_m F_mj =
// a_j sum_m c_m F_jm (reciprocity), which j's own rays estimate. Each of
// them holds back c_j a_j / N_j (times its weight) of j's field and, when it
// meets the front of patch m, brings j the power c_m a_j / N_j of m's field
// (the difference joins GatheringSurplusPower: zero in expectation, as for
// bidirectional transfers); when it meets no front face, what it held back
// escapes or is absorbed. Unbiased for any field fixed before the iteration;
// every deposit is >= 0, so is every estimate; nothing assumes the scene is
// closed (RenderPark's constant control variate does, and is biased in an
// open box); and in a closed enclosure of uniform radiosity the whole
// transfer is exact (no noise at all). The cap decides what is gathered:
// above it, the bright patches' excess is shot (gathering a small bright
// source is noisy); below it, dark patches are gathered at their own value,
// so a dark region sees no large shot and gathered terms that cancel. Every
// patch must gather, so every patch gets at least one ray in such an
// iteration; the rest follow the noise each patch's rays carry: the
// residual's magnitude |R_i| for what they shoot, and c a_i sqrt(1 - s_i)
// for what they gather (s_i the fraction of the patch's rays so far in the
// batch that met a front face: a Bernoulli variance s (1 - s) over a mean
// s), combined as sqrt(|R_i|^2 + (k c a_i)^2 (1 - s_i)) with k =
// kGatherNoise, plus kGatherShare c a_i, so that no patch gathers with a
// single ray. Not used when the iteration cannot pay a ray for every patch,
// nor with next-event rays.
// Measured at 4e5 and 1.6e6 rays on the bench scenes and on two squares
// under the sky (VarianceReduction.ControlVariateIsUnbiasedWhereTheSceneIsOpen):
// the cap at the area-weighted 75th percentile of the unshot radiosity beats
// the median and the 90th (by 5-30% in MSE) and the maximum (pure gathering,
// 1.3-2x); a constant field c for every patch (the residuals of darker
// patches then negative) was as good on closed scenes and 3x worse in MSE on
// room_opening, whose dim outside patches gathered c and shot back the
// deficit; kGatherShare 0.01-0.1 are within the noise of each other (0.25
// and above lose on room_opening); kGatherNoise 1 costs room_opening 15-20%
// in MSE, 0.25 lets the squares' gathering starve (1.25x the noise of
// shooting). Keeping the field (and the gathering) to the patches whose rays
// met surfaces at least half (or 80%) of the time, the others shooting all
// their power bidirectionally, lost 10-60% in MSE on the Cornell boxes and
// room_opening and gained nothing on the open scene.
constexpr double kGatherShare = 0.05;
constexpr double kGatherNoise = 0.5;
constexpr double kCapQuantile = 0.75;
constexpr size_t kCapSample = 4096;

// Per channel, the cap c: the area-weighted kCapQuantile of the unshot
// radiosity over at most kCapSample patches (every step-th). Any cap keeps
// the estimate unbiased, so a sample is as good and costs no sort of a large
// mesh every iteration.
glm::dvec3 BatchRunner::fieldCap(const State& s) const {
  const size_t n = scene_.patchCount();
  if (!fieldGathers_ || s.plan.rays < areaPatches_) return glm::dvec3(0.0);
  const size_t step = (n + kCapSample - 1) / kCapSample;
  std::vector<std::pair<double, double>> values;  // (radiosity, area)
  values.reserve(n / step + 1);
  glm::dvec3 c(0.0);
  for (int ch = 0; ch < 3; ++ch) {
    values.clear();
    double total = 0.0;
    for (size_t i = 0; i < n; i += step) {
      if (!hasArea_[i]) continue;
      values.emplace_back(s.unshot[i][ch] / shootingArea_[i], shootingArea_[i]);
      total += shootingArea_[i];
    }
    std::sort(values.begin(), values.end());
    double below = 0.0;
    for (const auto& [radiosity, area] : values) {
      below += area;
      if (below >= kCapQuantile * total) {
        c[ch] = std::max(0.0, radiosity);
        break;
      }
    }
  }
  return c;
}

// The iteration's rays per patch (plan): in proportion to the power shot (systematic sampling),
// after the next-event rays when the direct light takes part, or after one ray per patch when the
// control variate does.
void BatchRunner::planCounts(State& s, bool nextEvent) {
  const size_t n = scene_.patchCount();
  IterationPlan& p = s.plan;
  const double offset = points_.offset(p.stream, kNoPatch);
  p.nextEvent.clear();
  p.nextEventOffsets.assign(n + 1, 0);
  p.field.clear();
  p.cap = nextEvent ? glm::dvec3(0.0) : fieldCap(s);
  s.shot = s.unshot;
  if (nextEvent) {
    const uint64_t direct = planDirect(s, points_.offset(p.stream, kNoPatch - 1));
    p.counts = systematicCounts(s.weights, p.rays - direct, offset);
  } else if (sum3(p.cap) > 0.0) {
    planField(s);
  } else {
    p.counts = systematicCounts(s.weights, p.rays, offset);
  }
}

// The plan of an iteration with the control variate: each patch's field,
// what it shoots, and the rays (at least one each).
void BatchRunner::planField(State& s) {
  const size_t n = scene_.patchCount();
  IterationPlan& p = s.plan;
  p.field.assign(n, glm::dvec3(0.0));
  p.fieldRadiosity.assign(n, glm::dvec3(0.0));
  p.gatherArea.assign(n, 0.0);
  std::vector<double> weights(n, 0.0);
  const double cap = sum3(p.cap);
  for (size_t i = 0; i < n; ++i) {
    if (!hasArea_[i]) continue;
    // The field (W) and the residual, both >= 0 to the last bit: below the
    // cap the whole unshot power is field.
    for (int ch = 0; ch < 3; ++ch) {
      const double u = std::max(0.0, s.unshot[i][ch]);
      s.shot[i][ch] = u > p.cap[ch] * shootingArea_[i] ? u - p.cap[ch] * shootingArea_[i] : 0.0;
      p.field[i][ch] = u - s.shot[i][ch];
    }
    p.fieldRadiosity[i] = p.field[i] / shootingArea_[i];
    const double open = s.rayWeight[i] > 0.0 ? 1.0 - s.frontWeight[i] / s.rayWeight[i] : 1.0;
    const double gathered = cap * shootingArea_[i];
    weights[i] =
        std::hypot(sum3(s.shot[i]), kGatherNoise * gathered * std::sqrt(std::max(0.0, open))) +
        kGatherShare * gathered;
  }
  p.counts = systematicCounts(weights, p.rays - areaPatches_, points_.offset(p.stream, kNoPatch));
  for (size_t i = 0; i < n; ++i)
    if (hasArea_[i]) {
      const double rays = static_cast<double>(++p.counts[i]);
      p.field[i] /= rays;
      p.gatherArea[i] = shootingArea_[i] / rays;
    }
}

// Records of `count` rays of patch p: the weight of those that met a front
// face (the plan's closed fraction) and, with the control variate, the
// patch's field gathered (Deposits::gather).
void BatchRunner::gatherField(State& s, uint32_t p, const RayRecord* records, size_t count) const {
  // The tally also names the patches that lose their light (geometry_checks.h);
  // the field is gathered only in iterations that have one (planField).
  const IterationPlan& plan = s.plan;
  const bool field = !plan.field.empty();
  double& front = s.deposits.frontWeight[p];
  for (size_t r = 0; r < count; ++r) {
    const RayRecord& rec = records[r];
    const bool met = rec.outcome == RayOutcome::Front;
    if (met) front += rec.weight;
    if (field)
      s.deposits.gather(
          rec, p, plan.field[p] * rec.weight,
          met ? plan.fieldRadiosity[rec.hit] * (plan.gatherArea[p] * rec.weight) : glm::dvec3(0.0));
  }
}

// Direct light (direct_light.h): half of the first iteration's rays become
// next-event rays, spread over the receivers by area (systematically); like
// the shooting rays they are the plan's, the same on every process. Returns
// how many.
uint64_t BatchRunner::planDirect(State& s, double offset) {
  IterationPlan& p = s.plan;
  const uint64_t total = p.rays / 2;
  p.nextEvent = systematicCounts(direct_->receiverWeights(), total, offset);
  for (size_t i = 0; i < scene_.patchCount(); ++i) {
    const bool mine = !opt_.distribution.active() || opt_.distribution.owned[i];
    p.nextEventOffsets[i + 1] = p.nextEventOffsets[i] + (mine ? p.nextEvent[i] : 0);
  }
  return total;
}

// The balance heuristic's share of a first-shot ray that reached a receiver
// with next-event rays: p_L / (p_L + p_N) (direct_light.h).
double BatchRunner::deliveredShare(const IterationPlan& plan, uint32_t shooter,
                                   const RayRecord& rec, double cosShooter, double cosHit,
                                   double distance) const {
  const double pN = static_cast<double>(plan.nextEvent[rec.hit]) / scene_.patch(rec.hit).area *
                    direct_->pick(shooter);
  if (!(pN > 0.0)) return 1.0;
  const double pL = static_cast<double>(plan.counts[shooter]) * cosShooter * cosHit /
                    (kPi * distance * distance * shootingArea_[shooter] * rec.weight);
  return pL / (pL + pN);
}

// Next-event ray k of receiver j: a point on j, a point on the emitters; the
// power it brings to j (RGB, W), 0 when they do not see each other.
glm::dvec3 BatchRunner::nextEventRay(const IterationPlan& plan, uint32_t j, const double* u) const {
  const SurfacePoint from = scene_.samplePoint(j, u[kOriginTriangle], u[kOriginU], u[kOriginV]);
  const DirectLight::Target y = direct_->sample(u[kSide], u[kDirectionU], u[kDirectionV]);
  glm::dvec3 dir = y.position - from.position;
  const double r2 = glm::dot(dir, dir);
  if (!(r2 > 0.0)) return glm::dvec3(0.0);
  const double r = std::sqrt(r2);
  dir /= r;
  const glm::dvec3& nj = scene_.triangleNormal(from.triangle);
  double cosJ = glm::dot(nj, dir), cosL = -glm::dot(scene_.triangleNormal(y.triangle), dir);
  const bool twoSided = scene_.options().twoSided;
  const double side = twoSided && cosJ < 0.0 ? -1.0 : 1.0;
  if (twoSided) {
    cosJ = std::abs(cosJ);
    cosL = std::abs(cosL);
  }
  if (!(cosJ > 0.0 && cosL > 0.0)) return glm::dvec3(0.0);
  const glm::dvec3 origin = from.position + (side * scene_.triangleOffset(from.triangle)) * nj;
  // A shadow ray that stops short of y by what float rounding can move y's
  // plane along the ray. Asking the ray to meet y's triangle instead lost
  // the rays aimed near its edges (float directions miss a small triangle):
  // 38% of the direct light of an emitter 1e-6 of the scene wide.
  const double margin = 4.0 * scene_.triangleOffset(y.triangle) / cosL;
  if (scene_.occludedFrom(j, from, origin, dir, glm::length(y.position - origin) - margin))
    return glm::dvec3(0.0);
  const double g = cosJ * cosL / (kPi * r2);
  const double pL = static_cast<double>(plan.counts[y.patch]) * g / shootingArea_[y.patch] *
                    reverseDensity(plan, y.patch, y.triangle, dir);
  const double pN =
      static_cast<double>(plan.nextEvent[j]) / scene_.patch(j).area * direct_->pick(y.patch);
  return scene_.patch(y.patch).emission * (g / (pL + pN));
}

// This process's next-event rays, block by block: traced in parallel, their
// power added serially in ray order (received and gathered), with a
// progress poll after each block; true when the poll said stop.
bool BatchRunner::shootDirect(State& s, const Progress& progress, BatchOutput& out) {
  const IterationPlan& p = s.plan;
  const auto& offsets = p.nextEventOffsets;
  const uint64_t local = offsets.back();
  std::vector<glm::dvec3> brought;
  auto receiverOf = [&](uint64_t a) {
    return static_cast<uint32_t>(std::upper_bound(offsets.begin(), offsets.end(), a) -
                                 offsets.begin() - 1);
  };
  for (uint64_t begin = 0; begin < local; begin += kBlockRays) {
    const uint64_t end = std::min(local, begin + kBlockRays);
    brought.assign(end - begin, glm::dvec3(0.0));
    tbb::parallel_for(
        tbb::blocked_range<uint64_t>(begin, end, 256), [&](const tbb::blocked_range<uint64_t>& r) {
          std::vector<double> u;
          uint32_t j = receiverOf(r.begin());
          for (uint64_t a = r.begin(); a < r.end();) {
            while (offsets[j + 1] <= a) ++j;
            const uint64_t segEnd = std::min<uint64_t>(r.end(), offsets[j + 1]);
            u.resize(kRayDimensions * (segEnd - a));
            points_.getRun({p.stream, j, kNextEventIndex | (a - offsets[j])}, segEnd - a, 0,
                           kRayDimensions, u.data());
            for (uint64_t q = a; q < segEnd; ++q)
              brought[q - begin] = nextEventRay(p, j, u.data() + kRayDimensions * (q - a));
            a = segEnd;
          }
        });
    uint32_t j = receiverOf(begin);
    for (uint64_t a = begin; a < end; ++a) {
      while (offsets[j + 1] <= a) ++j;
      s.deposits.received[j] += brought[a - begin];
      s.deposits.gatheringSurplus += brought[a - begin];
      ++out.rays[j];
    }
    s.done += end - begin;
    if (progress && !progress(opt_.distribution.active() ? s.globalBefore : s.done, p.iteration))
      return true;
  }
  return false;
}

// After the exchange every process holds the same deposits: move the power
// (shot out of the shooters, received, absorbed, reflected into the next
// unshot power), let adaptive samplers observe, record the history.
void BatchRunner::bookkeeping(State& s, BatchOutput& out) {
  const IterationPlan& p = s.plan;
  out.energy.escaped += s.deposits.escaped;
  out.energy.absorbed += s.deposits.backFace;
  out.energy.backFace += s.deposits.backFace;
  out.energy.gatheringSurplus += s.deposits.gatheringSurplus;
  const double nextSum = moveShotPower(s, out);
  if (sampler_.observes() && !out.aborted) {
    IterationRays view;
    view.rayOffset = p.offsets.data();
    view.region = s.regionLog.data();
    view.hitPatch = s.hitLog.data();
    view.patchCount = scene_.patchCount();
    sampler_.observe(view);
  }
  s.remaining -= p.rays;
  s.globalBefore += p.rays;
  out.iterations = p.iteration + 1;
  if (out.steps.size() < kMaxHistory)
    out.steps.push_back({p.iteration + 1, s.globalBefore, std::chrono::steady_clock::now(),
                         nextSum / s.emittedSum});
  // The observed decay, power kept by patches without rays included: the
  // plan then sees how fast the unshot power really falls.
  s.ratio = std::clamp(nextSum / p.unshotSum, 0.0, 0.9999);
}

// What each shooter sent is share * (sum of its weights), which is what
// leaves its unshot power: the balance holds by construction. A complete
// iteration sends all of it (the weights sum to the count, to rounding); an
// aborted one keeps what it did not send. Returns the next unshot power (W).
double BatchRunner::moveShotPower(State& s, BatchOutput& out) const {
  const IterationPlan& p = s.plan;
  const auto& patches = scene_.patches();
  Deposits& d = s.deposits;
  double nextSum = 0.0;
  for (uint32_t i = 0; i < scene_.patchCount(); ++i) {
    if (p.counts[i] > 0) {
      if (!out.aborted && std::abs(d.weightSum[i] - p.counts[i]) > 1e-6 * p.counts[i])
        throw std::logic_error(std::string("sampler ") + strategySpec(sampler_.strategy()).name +
                               " broke the weight contract on " + scene_.describePatch(i) +
                               ": weights sum to " + std::to_string(d.weightSum[i]) + " for " +
                               std::to_string(p.counts[i]) + " rays");
      const glm::dvec3 before = s.unshot[i];
      s.unshot[i] -= p.share[i] * d.weightSum[i];
      // The control variate's field leaves too (it is gathered).
      const glm::dvec3 gathered = p.field.empty() ? glm::dvec3(0.0) : p.field[i] * d.weightSum[i];
      s.unshot[i] -= gathered;
      // What is left of a fully shot patch is rounding (1e-16 of what it
      // had), of either sign: count it as absorbed, so that no patch holds a
      // sliver of power and the balance stays exact.
      for (int c = 0; c < 3; ++c)
        if (std::abs(s.unshot[i][c]) <= 1e-9 * (std::abs(before[c]) + std::abs(gathered[c]))) {
          out.energy.absorbed[c] += s.unshot[i][c];
          s.unshot[i][c] = 0.0;
        }
    }
    const glm::dvec3 rho = patches[i].reflectance;
    s.unshot[i] += rho * d.received[i];
    nextSum += sum3(s.unshot[i]);
    out.energy.absorbed += (1.0 - rho) * d.received[i];
    out.received[i] += d.received[i];
    s.rayWeight[i] += d.weightSum[i];
    s.frontWeight[i] += d.frontWeight[i];
  }
  return nextSum;
}

void BatchRunner::finish(State& s, BatchOutput& out) const {
  double unshotSum = 0.0;
  for (const auto& u : s.unshot) unshotSum += sum3(u);
  out.unshotFraction = unshotSum / s.emittedSum;
  if (!out.converged && !out.aborted) {
    out.converged = unshotSum <= opt_.convergenceThreshold * s.emittedSum;
    // The loop ran through MaxIterations without a break: whatever is left of
    // the budget, the iteration bound stopped it (the plan gives the last
    // allowed iteration every remaining ray, so `remaining` is 0 then).
    if (!out.converged && !out.budgetSpent) out.iterationsReached = true;
  }
  for (const auto& u : s.unshot) out.energy.unshot += u;
  out.rayWeight = s.rayWeight;
  out.frontWeight = s.frontWeight;
  out.spent = s.globalBefore;
  if (opt_.distribution.active()) sumRaysOverProcesses(opt_.distribution, out.rays);
}

}  // namespace hemirad::detail
