// Distributed solves (SolverOptions::distribution) simulated in one process:
// each "rank" is a thread with its own Scene and sampler, and the sum over
// ranks is an all-gather summed in rank order, as the VTK layer does over
// MPI. A distributed solve must equal the serial one to 1e-12 relative,
// whatever the partition, including a rank that owns no patch; every rank
// must hold the same result; disagreements must fail on every rank alike.
// Also: 1 and 2 threads give bitwise-identical results for every strategy.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "hemirad/criteria.h"
#include "hemirad/hemisphere_sampler.h"
#include "hemirad/solver.h"
#include "hemirad/view_factors.h"
#include "scenes.h"

using namespace hemirad;

namespace {

std::unique_ptr<Sampler> makeSampler(const std::string& strategy) {
  CriterionOptions co;
  co.maxLevel = 2;
  return hemirad::makeSampler(strategyNamed(strategy), co, HemisphereOptions{});
}

// The point set and estimator of every solve below (a test may change them).
PointSetKind gPoints = PointSetKind::PseudoRandom;
EstimatorKind gEstimator = EstimatorKind::Shooting;
bool gDirect = false;
bool gControl = false;

SolverOptions baseOptions() {
  SolverOptions o;
  o.points = gPoints;
  o.estimator = gEstimator;
  o.directLight = gDirect;
  o.controlVariate = gControl;
  o.rays = 200000;
  o.batches = 4;
  o.seed = 11;
  o.convergenceThreshold = 1e-3;
  o.threads = 1;
  return o;
}

/// K ranks meeting in sum(): every rank deposits its values, then each sums
/// all deposits in rank order (so every rank gets the same bits). A rank that
/// does not arrive within a minute makes the others throw instead of hang.
class FakeWorld {
 public:
  explicit FakeWorld(int size) : size_(size), slots_(size) {}

  void sum(int rank, double* values, size_t count) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      slots_[rank].assign(values, values + count);
    }
    barrier();
    for (int r = 0; r < size_; ++r)
      if (slots_[r].size() != count) {
        barrier();
        throw std::runtime_error("fake world: ranks summed different counts");
      }
    for (size_t k = 0; k < count; ++k) {
      double s = slots_[0][k];
      for (int r = 1; r < size_; ++r) s += slots_[r][k];
      values[k] = s;
    }
    barrier();  // every rank has read before any deposits again
  }

  /// Every rank's values, concatenated in rank order.
  std::vector<double> concatenate(int rank, const std::vector<double>& values) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      slots_[rank] = values;
    }
    barrier();
    std::vector<double> all;
    for (int r = 0; r < size_; ++r) all.insert(all.end(), slots_[r].begin(), slots_[r].end());
    barrier();
    return all;
  }

 private:
  void barrier() {
    std::unique_lock<std::mutex> lock(mutex_);
    const uint64_t generation = generation_;
    if (++arrived_ == size_) {
      arrived_ = 0;
      ++generation_;
      cv_.notify_all();
      return;
    }
    if (!cv_.wait_for(lock, std::chrono::seconds(60), [&] { return generation != generation_; }))
      throw std::runtime_error("fake world: a rank did not arrive");
  }

  const int size_;
  std::vector<std::vector<double>> slots_;
  std::mutex mutex_;
  std::condition_variable cv_;
  int arrived_ = 0;
  uint64_t generation_ = 0;
};

struct RankRun {
  SolverResult result;
  std::string error;  ///< what() of an exception, empty if none
};

/// Runs `ranks` threads, rank r owning the patches with owner(i) == r, each
/// with its own Scene (from the same description) and sampler. `tweak` may
/// change a rank's description or options (for the disagreement tests).
std::vector<RankRun> runRanks(
    int ranks, const SceneDescription& d, const std::string& strategy,
    const std::function<int(uint32_t)>& owner,
    const std::function<void(int, SceneDescription&, SolverOptions&)>& tweak = {}) {
  FakeWorld world(ranks);
  std::vector<RankRun> runs(ranks);
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r)
    threads.emplace_back([&, r] {
      try {
        SceneDescription mine = d;
        SolverOptions o = baseOptions();
        o.distribution.owned.assign(d.reflectance.size(), 0);
        for (uint32_t i = 0; i < d.reflectance.size(); ++i)
          o.distribution.owned[i] = owner(i) == r ? 1 : 0;
        if (tweak) tweak(r, mine, o);
        Scene scene(mine);
        auto sampler = makeSampler(strategy);
        o.distribution.sumOverProcesses = [&world, r](double* v, size_t n) { world.sum(r, v, n); };
        runs[r].result = solve(scene, *sampler, o);
      } catch (const std::exception& e) {
        runs[r].error = e.what();
      }
    });
  for (auto& t : threads) t.join();
  return runs;
}

SolverResult runSerial(const SceneDescription& d, const std::string& strategy, int threads = 1) {
  Scene scene(d);
  auto sampler = makeSampler(strategy);
  SolverOptions o = baseOptions();
  o.threads = threads;
  return solve(scene, *sampler, o);
}

double sum3(const glm::dvec3& v) { return v.x + v.y + v.z; }

// |a - b| relative to `scale` (the larger magnitude when not given).
double relDiff(double a, double b, double scale = 0.0) {
  const double s = std::max({std::abs(a), std::abs(b), scale});
  return s > 0.0 ? std::abs(a - b) / s : 0.0;
}

double worstVec(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b,
                const std::vector<glm::dvec3>* scale = nullptr) {
  double worst = 0.0;
  for (size_t i = 0; i < a.size(); ++i)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, relDiff(a[i][c], b[i][c], scale ? (*scale)[i][c] : 0.0));
  return worst;
}

void expectEqualsSerial(const SolverResult& serial, const SolverResult& r) {
  ASSERT_EQ(serial.radiosity.size(), r.radiosity.size());
  EXPECT_LT(worstVec(serial.radiosity, r.radiosity), 1e-12);
  EXPECT_LT(worstVec(serial.irradiance, r.irradiance), 1e-12);
  // The standard error is a difference of batch values: relative to B.
  EXPECT_LT(worstVec(serial.radiosityStdError, r.radiosityStdError, &serial.radiosity), 1e-12);
  EXPECT_EQ(serial.transportRays, r.transportRays);
  EXPECT_EQ(serial.iterations, r.iterations);
  EXPECT_EQ(serial.transportRayCount, r.transportRayCount);
  EXPECT_EQ(serial.subdivisionRayCount, r.subdivisionRayCount);
  EXPECT_EQ(serial.converged, r.converged);
  EXPECT_EQ(serial.complexity, r.complexity);
  const double e = sum3(serial.energy.emitted);
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(relDiff(serial.energy.emitted[c], r.energy.emitted[c]), 1e-12);
    EXPECT_LT(relDiff(serial.energy.absorbed[c], r.energy.absorbed[c]), 1e-12);
    // Escaped, back-face and unshot power relative to the emitted power.
    EXPECT_LT(relDiff(serial.energy.escaped[c], r.energy.escaped[c], e), 1e-12);
    EXPECT_LT(relDiff(serial.energy.backFace[c], r.energy.backFace[c], e), 1e-12);
    EXPECT_LT(relDiff(serial.energy.unshot[c], r.energy.unshot[c], e), 1e-12);
    EXPECT_LT(relDiff(serial.energy.gatheringSurplus[c], r.energy.gatheringSurplus[c], e), 1e-12);
  }
  EXPECT_LT(r.energy.balanceError(), 1e-9);
}

void expectRanksIdentical(const std::vector<RankRun>& runs) {
  for (size_t r = 1; r < runs.size(); ++r) {
    const SolverResult &a = runs[0].result, &b = runs[r].result;
    ASSERT_EQ(a.radiosity.size(), b.radiosity.size());
    EXPECT_EQ(0, std::memcmp(a.radiosity.data(), b.radiosity.data(),
                             a.radiosity.size() * sizeof(glm::dvec3)))
        << "rank " << r;
    EXPECT_EQ(0, std::memcmp(a.radiosityStdError.data(), b.radiosityStdError.data(),
                             a.radiosity.size() * sizeof(glm::dvec3)))
        << "rank " << r;
    EXPECT_EQ(a.transportRays, b.transportRays);
    EXPECT_EQ(0, std::memcmp(&a.energy, &b.energy, sizeof a.energy)) << "rank " << r;
  }
}

uint32_t scramble(uint32_t i) { return (i * 2654435761u) >> 7; }

}  // namespace

TEST(Distributed, TwoAndThreeRanksEqualTheSerialSolve) {
  const SceneDescription d = test::openBox();
  const SolverResult serial = runSerial(d, "Uniform");
  ASSERT_GT(serial.energy.escaped.x, 0.0);
  ASSERT_GT(serial.energy.backFace.x, 0.0);
  const std::vector<std::pair<int, std::function<int(uint32_t)>>> partitions = {
      {2, [](uint32_t i) { return static_cast<int>(i % 2); }},
      {2, [&](uint32_t i) { return i < d.reflectance.size() / 3 ? 0 : 1; }},
      // Rank 2 owns nothing; rank 1 owns the emitters.
      {3, [](uint32_t i) { return (i >= 27 && i < 36) ? 1 : 0; }},
      {3, [](uint32_t i) { return static_cast<int>(scramble(i) % 3); }},
  };
  for (const auto& [ranks, owner] : partitions) {
    SCOPED_TRACE(std::to_string(ranks) + " ranks");
    const auto runs = runRanks(ranks, d, "Uniform", owner);
    for (const auto& run : runs) {
      ASSERT_EQ(run.error, "");
      expectEqualsSerial(serial, run.result);
    }
    expectRanksIdentical(runs);
  }
}

TEST(Distributed, HemisphereStrategiesEqualTheSerialSolve) {
  // The dynamic strategies learn from the rays of each iteration: a rank
  // sees only its own patches' rays, which is all its patches need.
  const SceneDescription d = test::openBox();
  for (const char* strategy : {"VisibleSurface", "GlobalDensityDynamic", "VisibleSurfaceDynamic"}) {
    SCOPED_TRACE(strategy);
    const SolverResult serial = runSerial(d, strategy);
    ASSERT_GT(serial.subdivisionRayCount + (std::string(strategy) == "GlobalDensityDynamic"), 0u);
    const auto runs = runRanks(3, d, strategy, [](uint32_t i) {
      return i == 0 ? 2 : static_cast<int>(scramble(i) % 2);  // rank 2 owns one patch
    });
    for (const auto& run : runs) {
      ASSERT_EQ(run.error, "");
      expectEqualsSerial(serial, run.result);
    }
    expectRanksIdentical(runs);
  }
}

TEST(Distributed, OneRankOwningEverythingIsTheSerialSolveBitForBit) {
  // With one process the sum is the identity: nothing may change a bit.
  const SceneDescription d = test::openBox();
  const SolverResult serial = runSerial(d, "VisibleSurfaceDynamic");
  const auto runs = runRanks(1, d, "VisibleSurfaceDynamic", [](uint32_t) { return 0; });
  ASSERT_EQ(runs[0].error, "");
  const SolverResult& r = runs[0].result;
  EXPECT_EQ(0, std::memcmp(serial.radiosity.data(), r.radiosity.data(),
                           r.radiosity.size() * sizeof(glm::dvec3)));
  EXPECT_EQ(0, std::memcmp(&serial.energy, &r.energy, sizeof r.energy));
}

TEST(Distributed, DisagreementsFailOnEveryRank) {
  const SceneDescription d = test::openBox();
  auto expectAllThrow = [](const std::vector<RankRun>& runs, const std::string& part) {
    for (size_t r = 0; r < runs.size(); ++r)
      EXPECT_NE(runs[r].error.find(part), std::string::npos)
          << "rank " << r << ": '" << runs[r].error << "'";
  };
  // A patch owned by nobody, one owned twice, an ownership of another size.
  expectAllThrow(runRanks(2, d, "Uniform", [](uint32_t i) { return i == 5 ? 7 : 0; }),
                 "patch 5 is owned by 0 processes");
  expectAllThrow(runRanks(
                     2, d, "Uniform", [](uint32_t) { return 0; },
                     [](int r, SceneDescription&, SolverOptions& o) {
                       if (r == 1) o.distribution.owned[3] = 1;
                     }),
                 "patch 3 is owned by 2 processes");
  expectAllThrow(runRanks(
                     2, d, "Uniform", [](uint32_t) { return 0; },
                     [](int r, SceneDescription&, SolverOptions& o) {
                       if (r == 1) o.distribution.owned.clear();
                     }),
                 "one entry per patch");
  // A rank whose scene has another order (two patches swapped) or seed.
  expectAllThrow(runRanks(
                     2, d, "Uniform", [](uint32_t i) { return static_cast<int>(i % 2); },
                     [](int r, SceneDescription& s, SolverOptions&) {
                       if (r == 1) std::swap(s.reflectance[0], s.reflectance[20]);
                     }),
                 "differ in their scene");
  expectAllThrow(runRanks(
                     3, d, "Uniform", [](uint32_t i) { return static_cast<int>(i % 3); },
                     [](int r, SceneDescription&, SolverOptions& o) {
                       if (r == 2) o.seed = 12;
                     }),
                 "differ in their scene");
  // A rank with another patch count.
  expectAllThrow(runRanks(
                     3, d, "Uniform", [](uint32_t i) { return static_cast<int>(i % 3); },
                     [](int r, SceneDescription& s, SolverOptions&) {
                       if (r == 1) {
                         test::addQuad(s, {2, 0, 0}, {3, 0, 0}, {3, 1, 0}, {2, 1, 0}, 1,
                                       glm::dvec3(0.5), glm::dvec3(0), 9);
                       }
                     }),
                 "patch counts differ");
}

TEST(Distributed, AnAbortOnOneRankStopsEveryRank) {
  const SceneDescription d = test::openBox();
  const auto runs = runRanks(
      3, d, "Uniform", [](uint32_t i) { return static_cast<int>(i % 3); },
      [](int r, SceneDescription&, SolverOptions& o) {
        if (r != 1) return;
        auto calls = std::make_shared<int>(0);
        o.progress = [calls](double, const std::string&) {
          return ++*calls < 4;  // stops during the first batch
        };
      });
  for (const auto& run : runs) {
    ASSERT_EQ(run.error, "");
    EXPECT_TRUE(run.result.aborted);
    EXPECT_LT(run.result.energy.balanceError(), 1e-9);
    EXPECT_LT(run.result.transportRayCount, baseOptions().rays / 2);
  }
  expectRanksIdentical(runs);
}

TEST(Determinism, EveryStrategyIsBitwiseIdenticalOnOneAndTwoThreads) {
  const SceneDescription d = test::openBox();
  for (const char* strategy : kStrategyNames) {
    SCOPED_TRACE(strategy);
    const SolverResult one = runSerial(d, strategy, 1);
    const SolverResult two = runSerial(d, strategy, 2);
    ASSERT_EQ(one.radiosity.size(), two.radiosity.size());
    EXPECT_EQ(0, std::memcmp(one.radiosity.data(), two.radiosity.data(),
                             one.radiosity.size() * sizeof(glm::dvec3)));
    EXPECT_EQ(0, std::memcmp(one.radiosityStdError.data(), two.radiosityStdError.data(),
                             one.radiosity.size() * sizeof(glm::dvec3)));
    EXPECT_EQ(0, std::memcmp(&one.energy, &two.energy, sizeof one.energy));
    EXPECT_EQ(one.transportRays, two.transportRays);
    EXPECT_EQ(one.complexity, two.complexity);
    EXPECT_EQ(one.subdivisionRayCount, two.subdivisionRayCount);
    EXPECT_EQ(one.iterations, two.iterations);
  }
}

TEST(Distributed, EveryPointSetAndEstimatorEqualsTheSerialSolve) {
  const SceneDescription d = test::openBox();
  for (const auto& points : kPointSets)
    for (const auto& estimator : kEstimators) {
      gPoints = points.id;
      gEstimator = estimator.id;
      gDirect = points.id == PointSetKind::Sobol;  // direct light with both estimators
      // The control variate with both estimators, with and without direct light.
      gControl = points.id != PointSetKind::Sobol || estimator.id != EstimatorKind::Shooting;
      SCOPED_TRACE(std::string(points.name) + "/" + estimator.name + (gDirect ? "/direct" : "") +
                   (gControl ? "/control" : ""));
      for (const char* strategy : {"Uniform", "Auto", "VisibleSurface", "VisibleSurfaceDynamic"}) {
        SCOPED_TRACE(strategy);
        const SolverResult serial = runSerial(d, strategy);
        const auto runs =
            runRanks(3, d, strategy, [](uint32_t i) { return static_cast<int>(scramble(i) % 3); });
        for (const auto& run : runs) {
          ASSERT_EQ(run.error, "");
          expectEqualsSerial(serial, run.result);
        }
        expectRanksIdentical(runs);
        const SolverResult two = runSerial(d, strategy, 2);
        EXPECT_EQ(0, std::memcmp(serial.radiosity.data(), two.radiosity.data(),
                                 serial.radiosity.size() * sizeof(glm::dvec3)));
        EXPECT_EQ(0, std::memcmp(&serial.energy, &two.energy, sizeof serial.energy));
      }
    }
  gPoints = PointSetKind::PseudoRandom;
  gEstimator = EstimatorKind::Shooting;
  gDirect = false;
  gControl = false;
}

TEST(Distributed, TargetErrorEqualsTheSerialSolve) {
  // The decisions (batches added, a larger series) come from the merged
  // estimate, the same on every process: the same result as serial.
  const SceneDescription d = test::openBox();
  Scene scene(d);
  auto sampler = makeSampler("Uniform");
  SolverOptions o = baseOptions();
  o.targetError = 0.004;
  o.rays = 20000000;
  const SolverResult serial = solve(scene, *sampler, o);
  ASSERT_TRUE(serial.targetReached);
  ASSERT_GT(serial.batchHistory.size(), 8u);
  const auto runs = runRanks(
      3, d, "Uniform", [](uint32_t i) { return static_cast<int>(scramble(i) % 3); },
      [](int, SceneDescription&, SolverOptions& ro) {
        ro.targetError = 0.004;
        ro.rays = 20000000;
      });
  for (const auto& run : runs) {
    ASSERT_EQ(run.error, "");
    expectEqualsSerial(serial, run.result);
    EXPECT_NEAR(serial.estimatedError, run.result.estimatedError, 1e-12 * serial.estimatedError);
    EXPECT_EQ(serial.batchHistory.size(), run.result.batchHistory.size());
  }
  expectRanksIdentical(runs);
}

// View factors with their rows split over ranks (ViewFactorDistribution):
// each rank traces the rows it owns, the batches' rows are exchanged, and
// every rank holds the serial matrix to the bit, reciprocal combination and
// closure included, whatever the partition (a rank owning nothing too).
namespace {

struct ViewFactorRank {
  ViewFactorResult result;
  std::string error;
};

ViewFactorOptions viewFactorOptions(EstimatorKind estimator, bool closure) {
  ViewFactorOptions o;
  o.raysPerPatch = 512;
  o.batches = 4;
  o.seed = 5;
  o.threads = 1;
  o.estimator = estimator;
  o.closure = closure;
  return o;
}

std::vector<ViewFactorRank> viewFactorRanks(
    int ranks, const SceneDescription& d, const std::string& strategy,
    const ViewFactorOptions& base, const std::function<int(uint32_t)>& owner,
    const std::function<void(int, ViewFactorOptions&)>& tweak = {}) {
  FakeWorld world(ranks);
  std::vector<ViewFactorRank> runs(ranks);
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r)
    threads.emplace_back([&, r] {
      try {
        ViewFactorOptions o = base;
        o.distribution.owned.assign(d.reflectance.size(), 0);
        for (uint32_t i = 0; i < d.reflectance.size(); ++i)
          o.distribution.owned[i] = owner(i) == r ? 1 : 0;
        o.distribution.concatenate = [&world, r](const std::vector<double>& v) {
          return world.concatenate(r, v);
        };
        if (tweak) tweak(r, o);
        Scene scene(d);
        auto sampler = makeSampler(strategy);
        runs[r].result = computeViewFactors(scene, *sampler, o);
      } catch (const std::exception& e) {
        runs[r].error = e.what();
      }
    });
  for (auto& t : threads) t.join();
  return runs;
}

template <class T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void expectSameMatrix(const ViewFactorResult& serial, const ViewFactorResult& r) {
  EXPECT_TRUE(sameBits(serial.rowOffsets, r.rowOffsets));
  EXPECT_TRUE(sameBits(serial.columns, r.columns));
  EXPECT_TRUE(sameBits(serial.factor, r.factor));
  EXPECT_TRUE(sameBits(serial.stdError, r.stdError));
  EXPECT_TRUE(sameBits(serial.rowSum, r.rowSum));
  EXPECT_TRUE(sameBits(serial.sky, r.sky));
  EXPECT_TRUE(sameBits(serial.backFace, r.backFace));
  EXPECT_TRUE(sameBits(serial.computed, r.computed));
  EXPECT_EQ(serial.reciprocal, r.reciprocal);
  EXPECT_EQ(serial.largestCorrection, r.largestCorrection);
  EXPECT_EQ(serial.transportRays, r.transportRays);
  EXPECT_EQ(serial.subdivisionRays, r.subdivisionRays);
}

}  // namespace

TEST(Distributed, ViewFactorRowsSplitOverRanksAreTheSerialMatrixBitForBit) {
  const SceneDescription d = test::openBox();
  const uint32_t n = static_cast<uint32_t>(d.reflectance.size());
  struct Case {
    const char* strategy;
    EstimatorKind estimator;
    bool closure;
  };
  for (const Case& c : {Case{"Uniform", EstimatorKind::Bidirectional, false},
                        Case{"Uniform", EstimatorKind::Shooting, true},
                        Case{"VisibleSurface", EstimatorKind::Bidirectional, true},
                        Case{"VisibleSurfaceDynamic", EstimatorKind::Bidirectional, false}}) {
    SCOPED_TRACE(std::string(c.strategy) + (c.closure ? " closed" : ""));
    const ViewFactorOptions o = viewFactorOptions(c.estimator, c.closure);
    Scene scene(d);
    auto sampler = makeSampler(c.strategy);
    const ViewFactorResult serial = computeViewFactors(scene, *sampler, o);
    ASSERT_GT(serial.entries(), 0u);
    // Interleaved over three ranks; in two blocks with rank 1 owning nothing.
    for (const auto& owner :
         {std::function<int(uint32_t)>([](uint32_t i) { return i % 3; }),
          std::function<int(uint32_t)>([n](uint32_t i) { return i < n / 3 ? 0 : 2; })}) {
      const auto runs = viewFactorRanks(3, d, c.strategy, o, owner);
      for (const auto& run : runs) {
        ASSERT_EQ(run.error, "");
        expectSameMatrix(serial, run.result);
      }
    }
  }
}

TEST(Distributed, ViewFactorOwnershipAndAbortsAgreeOnEveryRank) {
  const SceneDescription d = test::openBox();
  const ViewFactorOptions o = viewFactorOptions(EstimatorKind::Bidirectional, false);
  // Patch 0 owned twice: every rank refuses, naming it.
  auto twice = viewFactorRanks(
      2, d, "Uniform", o, [](uint32_t i) { return i % 2; },
      [](int, ViewFactorOptions& mine) { mine.distribution.owned[0] = 1; });
  for (const auto& run : twice)
    EXPECT_EQ(run.error,
              "the view-factor row of patch 0 was traced by 2 processes; every patch must be "
              "owned by exactly one");
  // A stop on rank 1 only: every rank ends the run, none with factors, none hangs.
  auto stopped = viewFactorRanks(
      2, d, "Uniform", o, [](uint32_t i) { return i % 2; },
      [](int r, ViewFactorOptions& mine) {
        if (r == 1)
          mine.progress = [](double fraction, const std::string&) { return fraction < 0.3; };
      });
  for (const auto& run : stopped) {
    ASSERT_EQ(run.error, "");
    EXPECT_TRUE(run.result.aborted);
    EXPECT_EQ(run.result.entries(), 0u);
  }
}

// A stop while the hemispheres are being subdivided, on one rank only: the
// others were left waiting in the first exchange (a hang). Each rank now
// subdivides only its own rows; what they traced adds up to the serial run.
TEST(Distributed, ViewFactorStopInTheSubdivisionEndsEveryRank) {
  const SceneDescription d = test::openBox();
  const ViewFactorOptions o = viewFactorOptions(EstimatorKind::Bidirectional, false);
  auto stopped = viewFactorRanks(
      2, d, "VisibleSurface", o, [](uint32_t i) { return i % 2; },
      [](int r, ViewFactorOptions& mine) {
        if (r == 1)
          mine.progress = [](double, const std::string& phase) {
            return phase.find("Subdividing") == std::string::npos;
          };
      });
  for (const auto& run : stopped) {
    ASSERT_EQ(run.error, "");
    EXPECT_TRUE(run.result.aborted);
  }
  Scene scene(d);
  auto sampler = makeSampler("VisibleSurface");
  const ViewFactorResult serial = computeViewFactors(scene, *sampler, o);
  ASSERT_GT(serial.subdivisionRays, 0u);
  for (const auto& run :
       viewFactorRanks(2, d, "VisibleSurface", o, [](uint32_t i) { return i % 2; })) {
    ASSERT_EQ(run.error, "");
    expectSameMatrix(serial, run.result);  // subdivisionRays included
  }
}
