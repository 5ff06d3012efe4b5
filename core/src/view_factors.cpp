// computeViewFactors(): the view factors of view_factors.h, as steps:
//   prepare     the sampler (hemisphere subdivision), the plan of rows
//   trace       each batch's rows, in parallel (a row is its own rays alone)
//   combine     the batch's one-sided rows made reciprocal (Bidirectional)
//   accumulate  the batch's factors into the sums over batches
//   finish      means, standard errors, closure, the sparse rows
#include "hemirad/view_factors.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <stdexcept>

#include "batch.h"
#include "hemirad/sampler.h"
#include "hemirad/scene.h"
#include "ray_caster.h"

namespace hemirad {

namespace {

/// Passes per batch of a sampler that learns from its rays (observes()):
/// it sees each pass's rays before the next one (section 2.4's dynamic
/// strategies); the passes of a batch are one estimate.
constexpr uint32_t kObservedPasses = 4;
/// Rays cast per call (the scratch of one row at a time).
constexpr uint64_t kCastChunk = 1024;
/// Closure: the symmetric scaling stops when every row is within this of
/// its target, or after kClosureIterations.
constexpr double kClosureTolerance = 1e-12;
constexpr uint32_t kClosureIterations = 2000;

/// One factor of one batch, and its sums over the batches.
struct Entry {
  uint32_t column;
  double value;
};
struct Sums {
  uint32_t column;
  double sum;
  double sumSq;
};
/// Bytes a factor costs at its peak: the sums, and the batch's rows three
/// times over (one-sided, transposed, combined).
constexpr double kBytesPerSum = sizeof(Sums);
constexpr double kBytesPerBatchEntry = 3.0 * sizeof(Entry);

/// One batch's rows: per row the factors (sorted by column) and the weights
/// of its rays that left the scene or met a back face, over its ray count.
struct BatchRows {
  std::vector<std::vector<Entry>> rows;
  std::vector<double> sky, back;
  size_t entries() const {
    size_t e = 0;
    for (const auto& r : rows) e += r.size();
    return e;
  }
};

struct Moments {
  double sum = 0.0, sumSq = 0.0;
  void add(double v) {
    sum += v;
    sumSq += v * v;
  }
  double mean(double k) const { return sum / k; }
  /// The standard error of the mean of k values (0 below 2).
  double stdError(double k) const {
    if (k < 2.0) return 0.0;
    const double m = sum / k;
    return std::sqrt(std::max(0.0, sumSq - k * m * m) / (k * (k - 1.0)));
  }
};

// Adds the factors of `row` to those of `dst` (both sorted by column).
void addRow(std::vector<Entry>& dst, const std::vector<Entry>& row) {
  if (dst.empty()) {
    dst = row;
    return;
  }
  std::vector<Entry> merged;
  merged.reserve(dst.size() + row.size());
  size_t a = 0, c = 0;
  while (a < dst.size() || c < row.size()) {
    if (c == row.size() || (a < dst.size() && dst[a].column < row[c].column)) {
      merged.push_back(dst[a++]);
    } else if (a == dst.size() || row[c].column < dst[a].column) {
      merged.push_back(row[c++]);
    } else {
      merged.push_back({dst[a].column, dst[a].value + row[c].value});
      ++a;
      ++c;
    }
  }
  dst.swap(merged);
}

std::string mib(double bytes) {
  return std::to_string(static_cast<long long>(bytes / 1048576.0 + 0.5));
}

class ViewFactorRun {
 public:
  ViewFactorRun(const Scene& scene, Sampler& sampler, const ViewFactorOptions& opt);
  ViewFactorResult run();

 private:
  void checkOptions() const;
  bool prepare();
  bool prepareEverywhere();
  bool runBatch(uint32_t b);
  bool tracePass(uint32_t stream, uint64_t raysPerRow, BatchRows& out, double& doneRays);
  bool exchange(BatchRows& batch, bool stopped) const;
  /// One task's buffers for traceRow, reused from row to row.
  struct RowScratch {
    std::vector<DirectionSample> dirs;
    std::vector<double> numbers;
    std::vector<detail::CastRay> rays;
  };
  void traceRow(const detail::RayCaster& caster, RowScratch& scratch, uint32_t i, uint64_t count,
                uint32_t stream, std::vector<Entry>& row, double& sky, double& back,
                uint32_t* regions, uint32_t* hits) const;
  void combine(BatchRows& batch) const;
  void accumulate(const BatchRows& batch);
  void checkMemory(size_t batchEntries) const;
  std::vector<Entry> combineRow(uint32_t i, const std::vector<Entry>& own, const Entry* other,
                                const Entry* otherEnd) const;
  void finish();
  void close();
  void scaleSymmetric(const std::vector<double>& target, std::vector<double>& scale);
  bool report(double fraction, const std::string& phase) const {
    return !opt_.progress || opt_.progress(fraction, phase);
  }

  const Scene& scene_;
  Sampler& sampler_;
  const ViewFactorOptions& opt_;
  const std::unique_ptr<PointSet> points_;
  std::vector<Frame> frames_;
  std::vector<double> area_;        ///< shooting area (both faces when two-sided)
  std::vector<uint8_t> twoWay_;     ///< lines usable both ways at the patch
  std::vector<uint32_t> rowList_;   ///< the rows computed, increasing
  std::vector<uint32_t> traced_;    ///< of those, the rows this process traces
  std::vector<uint64_t> perBatch_;  ///< rays of each row in each batch (0: not computed)
  uint32_t batches_ = 0;
  double totalRays_ = 0.0;
  double tracedRays_ = 0.0;              ///< of those, this process's (all in a serial run)
  std::vector<std::vector<Sums>> sums_;  ///< per row, over the batches
  std::vector<Moments> rowSum_, sky_, back_;
  size_t lastBatchEntries_ = 0;
  size_t sumEntries_ = 0;  ///< entries of sums_
  ViewFactorResult res_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

ViewFactorRun::ViewFactorRun(const Scene& scene, Sampler& sampler, const ViewFactorOptions& opt)
    : scene_(scene), sampler_(sampler), opt_(opt), points_(makePointSet(opt.points, opt.seed)) {
  checkOptions();
  const size_t n = scene.patchCount();
  const double faces = scene.options().twoSided ? 2.0 : 1.0;
  std::vector<uint8_t> wanted(n, opt.rows.empty() ? 1 : 0);
  for (const uint32_t r : opt.rows) wanted[r] = 1;
  for (uint32_t i = 0; i < n; ++i) {
    const Patch& P = scene.patch(i);
    frames_.emplace_back(P.triangleCount > 0 ? P.normal : glm::dvec3(0.0, 0.0, 1.0));
    area_.push_back(faces * P.area);
    twoWay_.push_back(P.coincidentWith == kNoPatch && !sampler.observes());
    if (wanted[i] && P.triangleCount > 0 && P.area > 0.0) rowList_.push_back(i);
  }
  const ViewFactorDistribution& dist = opt.distribution;
  for (const uint32_t i : rowList_)
    if (!dist.active() || dist.owned[i]) traced_.push_back(i);
  batches_ = static_cast<uint32_t>(std::min<uint64_t>(opt.batches, opt.raysPerPatch));
  perBatch_.assign(n, 0);
  for (const uint32_t i : rowList_) perBatch_[i] = opt.raysPerPatch / batches_;
  totalRays_ = static_cast<double>(rowList_.size()) *
               static_cast<double>(opt.raysPerPatch / batches_ * batches_);
  tracedRays_ = static_cast<double>(traced_.size()) *
                static_cast<double>(opt.raysPerPatch / batches_ * batches_);
  sums_.resize(n);
  rowSum_.resize(n);
  sky_.resize(n);
  back_.resize(n);
}

void ViewFactorRun::checkOptions() const {
  std::string error =
      rangeError(Setting::ViewFactorRaysPerPatch, static_cast<double>(opt_.raysPerPatch));
  if (error.empty()) error = rangeError(Setting::Batches, opt_.batches);
  if (error.empty()) error = rangeError(Setting::NumberOfThreads, opt_.threads);
  for (const uint32_t r : opt_.rows)
    if (error.empty() && r >= scene_.patchCount())
      error = "ViewFactorPatchIds names patch " + std::to_string(r) + "; the scene has " +
              std::to_string(scene_.patchCount()) + " patches";
  if (error.empty() && opt_.distribution.active() &&
      opt_.distribution.owned.size() != scene_.patchCount())
    error = "the view factors' distribution owns " +
            std::to_string(opt_.distribution.owned.size()) + " patches; the scene has " +
            std::to_string(scene_.patchCount());
  if (!error.empty()) throw std::invalid_argument(error);
}

ViewFactorResult ViewFactorRun::run() {
  const int threads = opt_.threads > 0 ? opt_.threads : tbb::info::default_concurrency();
  tbb::task_arena arena(threads);
  bool complete = false;
  arena.execute([&] {
    if (!prepareEverywhere()) return;
    for (uint32_t b = 0; b < batches_; ++b)
      if (!runBatch(b)) return;
    complete = true;
  });
  res_.aborted = !complete;
  if (complete) finish();
  res_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return res_;
}

// The sampler's preparation (the hemisphere subdivision): its probes are
// not counted in the rows' rays, and may use as many again.
bool ViewFactorRun::prepare() {
  if (!report(0.0, "Preparing the view factors")) return false;
  sampler_.setProbeBudget(static_cast<uint64_t>(totalRays_));
  if (opt_.progress)
    sampler_.setPreparationProgress([&](double fraction) {
      return opt_.progress(
          0.0, "Subdividing hemispheres: " + std::to_string(static_cast<int>(100.0 * fraction)) +
                   "% of the patches");
    });
  try {
    res_.subdivisionRays = sampler_.prepare(scene_);
  } catch (const PreparationAborted&) {
    sampler_.setPreparationProgress(nullptr);
    return false;
  }
  sampler_.setPreparationProgress(nullptr);
  return true;
}

// prepare() for the rows this process traces only; then, in a distributed
// run, every process learns whether every other one finished (a stop or an
// error on one ends the run on all, rather than leaving them waiting in the
// first exchange) and what their subdivisions traced (their sum is the
// serial run's: a patch's probes do not depend on which others are built).
bool ViewFactorRun::prepareEverywhere() {
  std::vector<char> mine(scene_.patchCount(), 0);
  for (const uint32_t i : traced_) mine[i] = 1;
  sampler_.setPreparedPatches(std::move(mine));
  std::exception_ptr failure;
  bool prepared = false;
  try {
    prepared = prepare();
  } catch (...) {
    failure = std::current_exception();
  }
  sampler_.setPreparedPatches({});  // the sampler may serve a solve next
  if (!opt_.distribution.active()) {
    if (failure) std::rethrow_exception(failure);
    return prepared;
  }
  const double state = failure ? 2.0 : prepared ? 0.0 : 1.0;
  const std::vector<double> all =
      opt_.distribution.concatenate({state, static_cast<double>(res_.subdivisionRays)});
  double worst = 0.0, rays = 0.0;
  for (size_t k = 0; k + 1 < all.size(); k += 2) {
    worst = std::max(worst, all[k]);
    rays += all[k + 1];
  }
  if (failure) std::rethrow_exception(failure);
  if (worst == 2.0)
    throw std::runtime_error("the hemisphere subdivision failed on another process");
  res_.subdivisionRays = static_cast<uint64_t>(rays);
  return worst == 0.0;
}

// One batch: its rows traced (in passes for a sampler that observes), made
// reciprocal, added to the sums. False when the progress said stop.
bool ViewFactorRun::runBatch(uint32_t b) {
  checkMemory(sumEntries_);
  sampler_.beginBatch();
  const uint32_t passes = sampler_.observes() ? kObservedPasses : 1;
  BatchRows batch;
  const size_t n = scene_.patchCount();
  batch.rows.resize(n);
  batch.sky.assign(n, 0.0);
  batch.back.assign(n, 0.0);
  double done = static_cast<double>(b) * tracedRays_ / batches_;
  bool stopped = false;
  for (uint32_t pass = 0; pass < passes && !stopped; ++pass) {
    const uint64_t perRow = opt_.raysPerPatch / batches_ / passes +
                            (pass < opt_.raysPerPatch / batches_ % passes ? 1 : 0);
    stopped = !tracePass(detail::streamOf(b, pass), perRow, batch, done);
  }
  if (!exchange(batch, stopped)) return false;
  for (const uint32_t i : rowList_) {
    const double k = static_cast<double>(perBatch_[i]);
    for (Entry& e : batch.rows[i]) e.value /= k;
    batch.sky[i] /= k;
    batch.back[i] /= k;
  }
  if (opt_.estimator == EstimatorKind::Bidirectional && opt_.rows.empty()) combine(batch);
  accumulate(batch);
  res_.transportRays += static_cast<uint64_t>(totalRays_ / batches_);
  ++res_.batches;
  return true;
}

// Every row's rays of one pass, `raysPerRow` each, added to the batch's
// (unnormalised) sums; the sampler observes them when it wants to. Rows go
// in groups of about kBlockRays rays, with a progress poll after each.
bool ViewFactorRun::tracePass(uint32_t stream, uint64_t raysPerRow, BatchRows& out,
                              double& doneRays) {
  const size_t n = scene_.patchCount();
  std::vector<uint64_t> counts(n, 0);
  for (const uint32_t i : traced_) counts[i] = raysPerRow;
  sampler_.beginIteration(counts, stream, *points_);
  const bool observes = sampler_.observes();
  std::vector<uint64_t> offsets(n + 1, 0);
  for (size_t i = 0; i < n; ++i) offsets[i + 1] = offsets[i] + counts[i];
  std::vector<uint32_t> regions(observes ? offsets.back() : 0), hits(regions.size());
  const detail::RayCaster caster(scene_, sampler_, *points_, frames_);
  const size_t rowsPerGroup =
      std::max<size_t>(1, detail::kBlockRays / std::max<uint64_t>(1, raysPerRow));
  for (size_t g = 0; g < traced_.size(); g += rowsPerGroup) {
    const size_t gEnd = std::min(traced_.size(), g + rowsPerGroup);
    tbb::parallel_for(tbb::blocked_range<size_t>(g, gEnd, 1),
                      [&](const tbb::blocked_range<size_t>& r) {
                        std::vector<Entry> row;
                        RowScratch scratch;
                        for (size_t k = r.begin(); k < r.end(); ++k) {
                          const uint32_t i = traced_[k];
                          row.clear();
                          traceRow(caster, scratch, i, raysPerRow, stream, row, out.sky[i],
                                   out.back[i], observes ? regions.data() + offsets[i] : nullptr,
                                   observes ? hits.data() + offsets[i] : nullptr);
                          addRow(out.rows[i], row);
                        }
                      });
    doneRays += static_cast<double>(gEnd - g) * static_cast<double>(raysPerRow);
    // Progress over this process's rays.
    if (!report(tracedRays_ > 0 ? std::min(1.0, doneRays / tracedRays_) : 1.0,
                "View factors: batch " + std::to_string((stream >> 24) + 1) + " of " +
                    std::to_string(batches_)))
      return false;
  }
  if (observes) {
    IterationRays view;
    view.rayOffset = offsets.data();
    view.region = regions.data();
    view.hitPatch = hits.data();
    view.patchCount = n;
    sampler_.observe(view);
  }
  return true;
}

// A distributed run (ViewFactorDistribution): every process's traced rows of
// the batch, and whether it was stopped, to every process, which then holds
// the batch as a serial run does. A process's part is [stopped, rows], then
// per row [patch, entries, sky, back, (column, weight) x entries] (counts,
// patches and columns are exact in a double). False when any process was
// stopped (on every process alike); a serial run returns !stopped.
bool ViewFactorRun::exchange(BatchRows& batch, bool stopped) const {
  if (!opt_.distribution.active()) return !stopped;
  std::vector<double> mine{stopped ? 1.0 : 0.0, static_cast<double>(traced_.size())};
  for (const uint32_t i : traced_) {
    const std::vector<Entry>& row = batch.rows[i];
    mine.insert(mine.end(), {static_cast<double>(i), static_cast<double>(row.size()), batch.sky[i],
                             batch.back[i]});
    for (const Entry& e : row) mine.insert(mine.end(), {static_cast<double>(e.column), e.value});
  }
  const std::vector<double> all = opt_.distribution.concatenate(mine);
  const size_t n = scene_.patchCount();
  auto malformed = [] {
    throw std::runtime_error("the view factors' exchange between processes is malformed");
  };
  bool anyStopped = false;
  std::vector<uint32_t> senders(n, 0);
  size_t k = 0;
  while (k < all.size()) {
    if (k + 2 > all.size()) malformed();
    anyStopped = anyStopped || all[k] != 0.0;
    const auto rows = static_cast<size_t>(all[k + 1]);
    k += 2;
    for (size_t r = 0; r < rows; ++r) {
      if (k + 4 > all.size()) malformed();
      const auto i = static_cast<size_t>(all[k]);
      const auto entries = static_cast<size_t>(all[k + 1]);
      if (i >= n || k + 4 + 2 * entries > all.size()) malformed();
      ++senders[i];
      batch.sky[i] = all[k + 2];
      batch.back[i] = all[k + 3];
      k += 4;
      std::vector<Entry>& row = batch.rows[i];
      row.resize(entries);
      for (size_t e = 0; e < entries; ++e, k += 2)
        row[e] = {static_cast<uint32_t>(all[k]), all[k + 1]};
    }
  }
  // Every computed row from exactly one process (the same check on every one).
  for (const uint32_t i : rowList_)
    if (senders[i] != 1)
      throw std::invalid_argument("the view-factor row of patch " + std::to_string(i) +
                                  " was traced by " + std::to_string(senders[i]) +
                                  " processes; every patch must be owned by exactly one");
  return !anyStopped;
}

// Patch i's `count` rays of the stream: the weights of those that met each
// patch's front (row, sorted by column), left the scene (sky) or met a
// back face (back); what each ray met, for a sampler that observes.
void ViewFactorRun::traceRow(const detail::RayCaster& caster, RowScratch& scratch, uint32_t i,
                             uint64_t count, uint32_t stream, std::vector<Entry>& row, double& sky,
                             double& back, uint32_t* regions, uint32_t* hits) const {
  std::vector<detail::CastRay>& rays = scratch.rays;
  rays.resize(std::min(count, kCastChunk));
  for (uint64_t a = 0; a < count; a += kCastChunk) {
    const uint64_t m = std::min(kCastChunk, count - a);
    caster.castRun(i, count, a, m, stream, rays.data(), scratch.dirs, scratch.numbers);
    for (uint64_t q = 0; q < m; ++q) {
      const detail::CastRay& ray = rays[q];
      const double w = ray.sample.weight;
      const uint32_t j = ray.hit.patch;
      if (j == kNoPatch)
        sky += w;
      else if (ray.hit.frontFace)
        row.push_back({j, w});
      else
        back += w;
      if (regions) {
        regions[a + q] = ray.sample.region;
        hits[a + q] = j != kNoPatch && ray.hit.frontFace ? j : kNoPatch;
      }
    }
  }
  std::sort(row.begin(), row.end(),
            [](const Entry& x, const Entry& y) { return x.column < y.column; });
  size_t out = 0;
  for (size_t k = 0; k < row.size(); ++k) {
    if (out > 0 && row[out - 1].column == row[k].column)
      row[out - 1].value += row[k].value;
    else
      row[out++] = row[k];
  }
  row.resize(out);
}

// The batch's one-sided rows made reciprocal (view_factors.h): row i gets,
// for every j it shares a line with, G_ij / a_i where G_ij combines i's
// estimate of F_ij and j's of F_ji; G_ij is computed alike (to the bit) for
// both rows.
void ViewFactorRun::combine(BatchRows& batch) const {
  const size_t n = scene_.patchCount();
  // The transpose: for each patch j, the rows that met it and their factor.
  std::vector<uint64_t> start(n + 1, 0);
  for (const uint32_t i : rowList_)
    for (const Entry& e : batch.rows[i]) ++start[e.column + 1];
  for (size_t j = 0; j < n; ++j) start[j + 1] += start[j];
  std::vector<Entry> transposed(start.back());
  std::vector<uint64_t> fill(start.begin(), start.end() - 1);
  for (const uint32_t i : rowList_)
    for (const Entry& e : batch.rows[i]) transposed[fill[e.column]++] = {i, e.value};
  std::vector<std::vector<Entry>> combined(n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rowList_.size(), 16),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t k = r.begin(); k < r.end(); ++k) {
                        const uint32_t i = rowList_[k];
                        combined[i] = combineRow(i, batch.rows[i], transposed.data() + start[i],
                                                 transposed.data() + start[i + 1]);
                      }
                    });
  batch.rows.swap(combined);
}

// Row i of the combination: its own factors f_ij (sorted) and the others'
// f_ji (sorted by j), merged.
std::vector<Entry> ViewFactorRun::combineRow(uint32_t i, const std::vector<Entry>& own,
                                             const Entry* other, const Entry* otherEnd) const {
  const double ni = static_cast<double>(perBatch_[i]);
  const double di = ni / area_[i];
  std::vector<Entry> row;
  row.reserve(own.size() + static_cast<size_t>(otherEnd - other));
  size_t a = 0;
  while (a < own.size() || other != otherEnd) {
    uint32_t j;
    double fij = 0.0, fji = 0.0;
    if (other == otherEnd || (a < own.size() && own[a].column < other->column)) {
      j = own[a].column;
      fij = own[a++].value;
    } else if (a == own.size() || other->column < own[a].column) {
      j = other->column;
      fji = (other++)->value;
    } else {
      j = own[a].column;
      fij = own[a++].value;
      fji = (other++)->value;
    }
    const double nj = static_cast<double>(perBatch_[j]);
    double value = fij;
    if (twoWay_[i] && twoWay_[j] && nj > 0.0) {
      const double dj = nj / area_[j];
      value = (ni * fij + nj * fji) / (di + dj) / area_[i];
    }
    if (value > 0.0) row.push_back({j, value});
  }
  return row;
}

// The batch's factors, row sums, sky and back-face factors into the sums
// over batches.
void ViewFactorRun::accumulate(const BatchRows& batch) {
  lastBatchEntries_ = batch.entries();
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, rowList_.size(), 16), [&](const tbb::blocked_range<size_t>& r) {
        std::vector<Sums> merged;
        for (size_t k = r.begin(); k < r.end(); ++k) {
          const uint32_t i = rowList_[k];
          const std::vector<Entry>& add = batch.rows[i];
          std::vector<Sums>& dst = sums_[i];
          merged.clear();
          merged.reserve(dst.size() + add.size());
          double rowSum = 0.0;
          size_t a = 0, c = 0;
          while (a < dst.size() || c < add.size()) {
            if (c == add.size() || (a < dst.size() && dst[a].column < add[c].column)) {
              merged.push_back(dst[a++]);
              continue;
            }
            const double v = add[c].value;
            rowSum += v;
            if (a < dst.size() && dst[a].column == add[c].column) {
              merged.push_back({dst[a].column, dst[a].sum + v, dst[a].sumSq + v * v});
              ++a;
            } else {
              merged.push_back({add[c].column, v, v * v});
            }
            ++c;
          }
          dst.assign(merged.begin(), merged.end());
          rowSum_[i].add(rowSum);
          sky_[i].add(batch.sky[i]);
          back_[i].add(batch.back[i]);
        }
      });
  sumEntries_ = 0;
  for (const uint32_t i : rowList_) sumEntries_ += sums_[i].size();
}

// Refuses a batch whose factors would pass the memory limit: the sums so
// far, and this batch's rows at the size of the last one (the first at
// most one entry a ray).
void ViewFactorRun::checkMemory(size_t sumEntries) const {
  if (!(opt_.memoryLimitMiB > 0.0)) return;
  double batchEntries = static_cast<double>(lastBatchEntries_);
  if (lastBatchEntries_ == 0)
    for (const uint32_t i : rowList_)
      batchEntries += static_cast<double>(std::min<uint64_t>(perBatch_[i], scene_.patchCount()));
  const double bytes =
      static_cast<double>(sumEntries) * kBytesPerSum + batchEntries * kBytesPerBatchEntry;
  if (bytes <= opt_.memoryLimitMiB * 1048576.0) return;
  throw std::length_error(
      "the view factors would need about " + mib(bytes) + " MiB (" +
      std::to_string(sumEntries + static_cast<size_t>(batchEntries)) +
      " entries), above MemoryLimit (" + mib(opt_.memoryLimitMiB * 1048576.0) +
      " MiB): lower ViewFactorRaysPerPatch, compute fewer rows (ViewFactorPatchIds), or raise "
      "MemoryLimit");
}

// The means over the batches and their standard errors, as sparse rows;
// then the closure when asked for.
void ViewFactorRun::finish() {
  const size_t n = scene_.patchCount();
  const double k = res_.batches;
  res_.reciprocal = opt_.estimator == EstimatorKind::Bidirectional && opt_.rows.empty();
  res_.rowOffsets.assign(n + 1, 0);
  res_.computed.assign(n, 0);
  for (const uint32_t i : rowList_) res_.computed[i] = 1;
  for (size_t i = 0; i < n; ++i) res_.rowOffsets[i + 1] = res_.rowOffsets[i] + sums_[i].size();
  res_.columns.reserve(res_.rowOffsets.back());
  res_.factor.reserve(res_.rowOffsets.back());
  res_.stdError.reserve(res_.rowOffsets.back());
  for (size_t i = 0; i < n; ++i) {
    for (const Sums& s : sums_[i]) {
      const Moments m{s.sum, s.sumSq};
      res_.columns.push_back(s.column);
      res_.factor.push_back(m.mean(k));
      res_.stdError.push_back(m.stdError(k));
    }
    std::vector<Sums>().swap(sums_[i]);
  }
  auto fill = [&](const std::vector<Moments>& m, std::vector<double>& mean,
                  std::vector<double>& se) {
    mean.assign(n, 0.0);
    se.assign(n, 0.0);
    for (const uint32_t i : rowList_) {
      mean[i] = m[i].mean(k);
      se[i] = m[i].stdError(k);
    }
  };
  fill(rowSum_, res_.rowSum, res_.rowSumStdError);
  fill(sky_, res_.sky, res_.skyStdError);
  fill(back_, res_.backFace, res_.backFaceStdError);
  if (opt_.closure) close();
}

// Closure (view_factors.h): every computed row scaled to sum to its
// target 1 - sky - back; a reciprocal estimate symmetrically.
void ViewFactorRun::close() {
  const size_t n = scene_.patchCount();
  std::vector<double> target(n, 0.0), scale(n, 1.0);
  for (const uint32_t i : rowList_) target[i] = std::max(0.0, 1.0 - res_.sky[i] - res_.backFace[i]);
  if (res_.reciprocal)
    scaleSymmetric(target, scale);
  else
    for (const uint32_t i : rowList_)
      if (res_.rowSum[i] > 0.0) scale[i] = target[i] / res_.rowSum[i];
  uint32_t unreachable = 0, first = kNoPatch;
  for (size_t i = 0; i < n; ++i) {
    double sum = 0.0;
    for (uint64_t e = res_.rowOffsets[i]; e < res_.rowOffsets[i + 1]; ++e) {
      const double c = res_.reciprocal ? scale[i] * scale[res_.columns[e]] : scale[i];
      res_.factor[e] *= c;
      res_.stdError[e] *= c;
      sum += res_.factor[e];
      res_.largestCorrection = std::max(res_.largestCorrection, std::abs(c - 1.0));
    }
    if (res_.computed[i] && target[i] > 0.0 && !(sum > 0.0)) {
      if (first == kNoPatch) first = static_cast<uint32_t>(i);
      ++unreachable;
    }
    res_.rowSum[i] = sum;
  }
  res_.closed = true;
  if (unreachable > 0)
    res_.warnings.push_back(std::to_string(unreachable) +
                            " rows met no patch, so closure could not give them their target "
                            "sum (first: " +
                            scene_.describePatch(first) + ")");
}

// When no symmetric scaling meets the targets (patches that see only each
// other, e.g. two plates, and ask for a_1 t_1 != a_2 t_2), the factors
// s_i s_j converge while the scales drift apart, each step by the targets'
// ratio, until s_i overflows and inf * 0 gives NaN. The first patch whose
// scale left [2^-256, 2^256] (n if none): the iteration stops there.
size_t firstScaleOutOfRange(const std::vector<double>& s) {
  const double low = std::ldexp(1.0, -256), high = std::ldexp(1.0, 256);
  for (size_t i = 0; i < s.size(); ++i)
    if (!(s[i] >= low && s[i] <= high)) return i;
  return s.size();
}

// The symmetric scaling s_i <- sqrt(s_i t_i a_i / (G s)_i) of G_ij = a_i
// F_ij (Knight's symmetric Sinkhorn iteration), until every row sum s_i (G
// s)_i is within kClosureTolerance of t_i a_i.
void ViewFactorRun::scaleSymmetric(const std::vector<double>& target, std::vector<double>& s) {
  const size_t n = scene_.patchCount();
  std::vector<double> gs(n);
  double worst = 0.0;
  for (uint32_t it = 0; it < kClosureIterations; ++it) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256),
                      [&](const tbb::blocked_range<size_t>& r) {
                        for (size_t i = r.begin(); i < r.end(); ++i) {
                          double sum = 0.0;
                          for (uint64_t e = res_.rowOffsets[i]; e < res_.rowOffsets[i + 1]; ++e)
                            sum += area_[i] * res_.factor[e] * s[res_.columns[e]];
                          gs[i] = sum;
                        }
                      });
    worst = 0.0;
    for (size_t i = 0; i < n; ++i)
      if (gs[i] > 0.0 && target[i] > 0.0)
        worst = std::max(worst, std::abs(s[i] * gs[i] / (target[i] * area_[i]) - 1.0));
    res_.closureIterations = it;
    if (worst <= kClosureTolerance) return;
    std::vector<double> next = s;
    for (size_t i = 0; i < n; ++i)
      if (gs[i] > 0.0 && target[i] > 0.0) next[i] = std::sqrt(s[i] * target[i] * area_[i] / gs[i]);
    const size_t drifted = firstScaleOutOfRange(next);
    if (drifted < n) {
      res_.warnings.push_back(
          "closure stopped after " + std::to_string(it) + " iterations with a row sum " +
          std::to_string(worst) +
          " (relative) from its target: no reciprocal scaling meets every row's target (the "
          "rows of " +
          scene_.describePatch(static_cast<uint32_t>(drifted)) +
          " and the patches it sees ask for sums that reciprocity cannot give together)");
      return;
    }
    s.swap(next);
  }
  res_.closureIterations = kClosureIterations;
  res_.warnings.push_back("closure stopped after " + std::to_string(kClosureIterations) +
                          " iterations with a row sum " + std::to_string(worst) +
                          " (relative) from its target");
}

}  // namespace

ViewFactorResult computeViewFactors(const Scene& scene, Sampler& sampler,
                                    const ViewFactorOptions& options) {
  ViewFactorRun run(scene, sampler, options);
  return run.run();
}

}  // namespace hemirad
