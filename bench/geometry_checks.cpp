// What the suspicious-geometry warnings (issue 15, item 3;
// core/src/geometry_checks.h) cost, as a share of the solve that makes
// them, measured in this one process (a ratio: the machine is shared).
//
// - checks: detail::geometryWarnings, the call solve() makes at its end:
//   the tallies' verdicts over the patches and, when more than half of the
//   emitted power escaped, at most 256 x 16 back-side probe rays. It is a
//   deterministic function of the scene, the energy totals and the tallies,
//   timed here on its own right after each solve with that solve's energy
//   totals (the tallies: the solve's rays per patch, all meeting a front
//   face, none in the inside-out box; their values change no step but which
//   patches are named, and the warnings must be the solve's own).
// - tally: what the checks keep during every solve. Per ray, in the serial
//   estimate step (BatchRunner::gatherField): a ray that met a front face
//   adds its weight to its shooter's sum; per batch, the two per-patch sums
//   copied out and added up (BatchRunner::finish, Solve::merge). The same
//   statements run here over records of real rays of the scene
//   (Scene::traceFrom), from cache as in the solve (the estimator has just
//   read them) and streamed from memory. With ControlVariate on (the
//   default) the per-ray sum predates the checks (the control variate's
//   plan reads it); the checks made it unconditional.
// share = seconds / SolverResult::seconds of the solve (which includes one
// call of the checks). Scenes: the closed furnace (nothing escapes: no
// probe), the furnace turned inside out (every ray escapes: probes and
// its warnings) and a lit ground open to the sky (most light escapes:
// probes, no warning), at three sizes; 1 and 2 threads.
//
//   hemirad_bench_geometry_checks [rays[,rays...]] [repeats]   (CSV on stdout)
#include "../core/src/geometry_checks.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "../tests/core/scenes.h"
#include "hemirad/rng.h"
#include "hemirad/sampler.h"
#include "hemirad/sampling.h"
#include "hemirad/solver.h"

using namespace hemirad;

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a) {
  return std::chrono::duration<double>(Clock::now() - a).count();
}

struct BenchScene {
  std::string name;
  SceneDescription d;
};

// A lit ground open to the sky: m x m patches on a 4 x 4 square, a light
// panel above it facing down (tests/core/test_solver.cpp's sound ground).
SceneDescription ground(int m) {
  using V = glm::dvec3;
  SceneDescription d;
  test::addQuad(d, V(0, 0, 0), V(4, 0, 0), V(4, 4, 0), V(0, 4, 0), m, V(0.5), V(0), 0);
  test::addQuad(d, V(1.5, 1.5, 1), V(1.5, 2.5, 1), V(2.5, 2.5, 1), V(2.5, 1.5, 1), 1, V(0), V(10),
                1);
  return d;
}

std::vector<BenchScene> scenes() {
  std::vector<BenchScene> out;
  for (int m : {2, 16, 64})
    out.push_back({"furnace_" + std::to_string(m), test::furnace(m, 0.5, 1)});
  for (int m : {2, 16, 64}) {
    SceneDescription d = test::furnace(m, 0.5, 1.0);
    for (auto& t : d.triangles) std::swap(t[1], t[2]);  // every normal outward
    out.push_back({"inside_out_" + std::to_string(m), d});
  }
  for (int m : {5, 40, 160}) out.push_back({"ground_" + std::to_string(m), ground(m)});
  return out;
}

bool isGeometryWarning(const std::string& w) {
  return w.find("normals facing") != std::string::npos;
}

// The tallies a solve passes to geometryWarnings (see the top of the file).
detail::LightTallies talliesOf(const SolverResult& r, bool insideOut) {
  detail::LightTallies t;
  for (const uint64_t rays : r.transportRays) {
    t.rayWeight.push_back(static_cast<double>(rays));
    t.frontWeight.push_back(insideOut ? 0.0 : static_cast<double>(rays));
  }
  return t;
}

// Seconds per call of the checks on `threads` threads, as solve() makes it
// (mean over calls of at least 0.2 s in all); `warnings` gets what they said.
double timeChecks(const Scene& scene, const SolverResult& r, const detail::LightTallies& t,
                  int threads, std::vector<std::string>& warnings) {
  tbb::task_arena arena(threads);
  const auto start = Clock::now();
  int calls = 0;
  do {
    arena.execute(
        [&] { warnings = detail::geometryWarnings(scene, r.energy, t, r.transportRayCount); });
    ++calls;
  } while (seconds(start) < 0.2 || calls < 3);
  return seconds(start) / calls;
}

// Records of `count` real rays of the scene in runs of one shooter's rays
// (patches in turn, as the estimate step sees them): patch p's are
// records[offsets[p], offsets[p + 1]).
struct Records {
  std::vector<RayRecord> records;
  std::vector<size_t> offsets;
};

Records traceRecords(const Scene& scene, size_t count) {
  Records out;
  const Philox4x32 gen(7);
  const size_t n = scene.patchCount();
  for (uint32_t p = 0; p < n; ++p) {
    out.offsets.push_back(out.records.size());
    for (size_t i = p * count / n; i < (p + 1) * count / n; ++i) {
      const RayRandom random(gen, {0, p, i});
      const auto u = random.uniforms(0), w = random.uniforms(1);
      const SurfacePoint at = scene.samplePoint(p, u[0], u[1], u[2]);
      const glm::dvec3 normal = scene.triangleNormal(at.triangle);
      const glm::dvec3 dir = Frame(normal).toWorld(sampleCosineHemisphere(w[0], w[1]));
      const Hit hit = scene.traceFrom(p, at, at.position + 1e-6 * normal, dir);
      RayRecord rec{};
      rec.weight = 1.0;
      rec.hit = hit.patch;
      rec.outcome = hit.patch == kNoPatch ? RayOutcome::Miss
                                          : (hit.frontFace ? RayOutcome::Front : RayOutcome::Back);
      out.records.push_back(rec);
    }
  }
  out.offsets.push_back(out.records.size());
  return out;
}

// Seconds per ray of the per-ray tally, walked as BatchRunner::estimate
// walks an iteration's records (runs of a patch's rays, found by the
// offsets), in windows of `window` records gone over `passes` times each:
// one pass over the whole array streams them from memory; many passes over
// a small window find them in cache, as the solve does (the estimator has
// just read them).
double timeTallyPerRay(const Records& rs, size_t window, int passes) {
  const std::vector<size_t>& offsets = rs.offsets;
  std::vector<double> front(offsets.size() - 1, 0.0);
  const size_t count = rs.records.size();
  const auto start = Clock::now();
  uint64_t visited = 0;
  do {
    for (size_t begin = 0; begin < count; begin += window) {
      const size_t end = std::min(count, begin + window);
      for (int k = 0; k < passes; ++k) {
        auto p = static_cast<uint32_t>(std::upper_bound(offsets.begin(), offsets.end(), begin) -
                                       offsets.begin() - 1);
        for (size_t a = begin; a < end;) {
          while (offsets[p + 1] <= a) ++p;
          const size_t segEnd = std::min(end, offsets[p + 1]);
          double& sum = front[p];
          for (size_t r = a; r < segEnd; ++r)
            if (rs.records[r].outcome == RayOutcome::Front) sum += rs.records[r].weight;
          a = segEnd;
        }
      }
      visited += (end - begin) * passes;
    }
  } while (seconds(start) < 0.2);
  if (front[0] < 0.0) std::fprintf(stderr, "impossible\n");  // keeps the loop
  return seconds(start) / static_cast<double>(visited);
}

// Seconds per batch of the per-patch sums copied out and added up.
double timeTallyPerBatch(size_t patches) {
  std::vector<double> ray(patches, 1.0), front(patches, 0.5), totalRay(patches, 0.0),
      totalFront(patches, 0.0);
  const auto start = Clock::now();
  int batches = 0;
  do {
    const std::vector<double> outRay = ray, outFront = front;
    for (size_t i = 0; i < patches; ++i) {
      totalRay[i] += outRay[i];
      totalFront[i] += outFront[i];
    }
    ++batches;
  } while (seconds(start) < 0.05);
  if (totalRay[0] < 0.0) std::fprintf(stderr, "impossible\n");
  return seconds(start) / batches;
}

struct Tally {
  double hotPerRay, coldPerRay, perBatch;  // seconds
};

struct Row {
  double solve = 0.0, checks = 0.0, tally = 0.0, tallyCold = 0.0;
  uint64_t rays = 0;
  size_t warnings = 0;
  bool probes = false;  // more than half of the power escaped: the probes ran
  bool sameWarnings = true;
};

double sum3(const glm::dvec3& v) { return v.x + v.y + v.z; }

Row measure(const Scene& scene, bool insideOut, uint64_t rays, int threads, const Tally& tally) {
  UniformSampler sampler;
  SolverOptions o;
  o.rays = rays;
  o.threads = threads;  // every other option its default
  const SolverResult r = solve(scene, sampler, o);
  std::vector<std::string> said, solved;
  for (const auto& w : r.warnings)
    if (isGeometryWarning(w)) solved.push_back(w);
  Row row;
  row.solve = r.seconds;
  row.rays = r.transportRayCount;
  row.checks = timeChecks(scene, r, talliesOf(r, insideOut), threads, said);
  said.erase(
      std::remove_if(said.begin(), said.end(), [](auto& w) { return !isGeometryWarning(w); }),
      said.end());
  row.warnings = said.size();
  row.probes = !scene.options().twoSided &&
               sum3(r.energy.escaped) > detail::kEscapedShare * sum3(r.energy.emitted);
  row.sameWarnings = said == solved;
  const double batches = static_cast<double>(r.batchHistory.size());
  const double traced = static_cast<double>(r.transportRayCount);
  row.tally = tally.hotPerRay * traced + tally.perBatch * batches;
  row.tallyCold = tally.coldPerRay * traced + tally.perBatch * batches;
  return row;
}

std::vector<uint64_t> budgets(const char* arg) {
  std::vector<uint64_t> out;
  std::stringstream s(arg);
  for (std::string item; std::getline(s, item, ',');)
    out.push_back(static_cast<uint64_t>(std::strtod(item.c_str(), nullptr)));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<uint64_t> rayBudgets = budgets(argc > 1 ? argv[1] : "1e5,1e6");
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  std::printf(
      "scene,triangles,patches,threads,rays,transport_rays,solve_s,probes,warnings,checks_ms,"
      "checks_share_pct,tally_ms,tally_share_pct,tally_cold_share_pct\n");
  int mismatches = 0;
  for (const BenchScene& b : scenes()) {
    const Scene scene(b.d);
    const bool insideOut = b.name.rfind("inside_out", 0) == 0;
    const Records records = traceRecords(scene, 1 << 20);
    const Tally tally{timeTallyPerRay(records, 4096, 64),
                      timeTallyPerRay(records, records.records.size(), 1),
                      timeTallyPerBatch(scene.patchCount())};
    for (const uint64_t rays : rayBudgets)
      for (int threads : {1, 2}) {
        // Medians of the repeats' shares: each share is one solve's.
        std::vector<Row> rows;
        std::vector<double> checkShare, tallyShare, coldShare;
        for (int k = 0; k < repeats; ++k) {
          rows.push_back(measure(scene, insideOut, rays, threads, tally));
          checkShare.push_back(rows.back().checks / rows.back().solve);
          tallyShare.push_back(rows.back().tally / rows.back().solve);
          coldShare.push_back(rows.back().tallyCold / rows.back().solve);
          mismatches += rows.back().sameWarnings ? 0 : 1;
        }
        std::sort(checkShare.begin(), checkShare.end());
        std::sort(tallyShare.begin(), tallyShare.end());
        std::sort(coldShare.begin(), coldShare.end());
        std::sort(rows.begin(), rows.end(), [](auto& x, auto& y) { return x.solve < y.solve; });
        const Row& mid = rows[rows.size() / 2];
        const size_t m = rows.size() / 2;
        std::printf("%s,%zu,%zu,%d,%llu,%llu,%.3f,%s,%zu,%.3f,%.2f,%.3f,%.2f,%.2f\n",
                    b.name.c_str(), b.d.triangles.size(), scene.patchCount(), threads,
                    static_cast<unsigned long long>(rays),
                    static_cast<unsigned long long>(mid.rays), mid.solve, mid.probes ? "yes" : "no",
                    mid.warnings, 1e3 * mid.checks, 100 * checkShare[m], 1e3 * mid.tally,
                    100 * tallyShare[m], 100 * coldShare[m]);
        std::fflush(stdout);
      }
  }
  if (mismatches > 0) {
    std::fprintf(stderr, "%d runs: the timed checks' warnings differ from the solve's\n",
                 mismatches);
    return 1;
  }
}
