// libFuzzer harness: arbitrary bytes -> a small scene (points, triangles,
// patches, materials, options) -> Scene and a tiny solve with a strategy,
// estimator and point set the bytes choose, then (if the bytes say so) the
// view factors. Bad input must be rejected with hemirad::InputError or
// std::invalid_argument; anything else (a crash, a sanitizer report, NaN or
// Inf in a result, a negative radiosity or factor, energy not conserved, a
// cosine-sampled row that does not close) is a finding. The bytes are read
// in a fixed order and the later choices come last, so the corpus's older
// inputs (tests/fuzz/corpus) still make the scenes they were kept for. The
// last byte also sets the length unit, a power of two (2^-96 to 2^95): the
// Scene's results do not change with it, bitwise, unless it is refused.
//   scripts/fuzz.sh [--seconds N]      (builds build-fuzz/ with clang)
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "hemirad/criteria.h"
#include "hemirad/scene.h"
#include "hemirad/solver.h"
#include "hemirad/view_factors.h"

namespace {

class Bytes {
 public:
  Bytes(const uint8_t* d, size_t n) : d_(d), n_(n) {}
  uint8_t byte() { return i_ < n_ ? d_[i_++] : 0; }
  uint32_t small(uint32_t max) { return max == 0 ? 0 : byte() % (max + 1); }
  // Mostly ordinary values, sometimes extreme or non-finite ones.
  double number() {
    const uint8_t kind = byte();
    if (kind < 200) return (static_cast<int>(byte()) - 128) / 16.0;
    if (kind < 240) {
      double v;
      uint64_t bits = 0;
      for (int k = 0; k < 8; ++k) bits = bits << 8 | byte();
      std::memcpy(&v, &bits, sizeof v);
      return v;  // any double, NaN and Inf included
    }
    const double special[] = {0.0, -0.0, 1.0, 0.999999, 1e-300, 1e300, 1e6, -1e6};
    return special[kind % 8];
  }
  double unit() { return byte() / 256.0; }
  // The last byte, whatever has been read (0 for no bytes).
  uint8_t lastByte() const { return n_ > 0 ? d_[n_ - 1] : 0; }

 private:
  const uint8_t* d_;
  size_t n_;
  size_t i_ = 0;
};

}  // namespace

// A failed invariant is a finding: say which, then stop like a crash.
#define CHECK(x)                                                              \
  do {                                                                        \
    if (!(x)) {                                                               \
      std::fprintf(stderr, "invariant failed: %s (line %d)\n", #x, __LINE__); \
      __builtin_trap();                                                       \
    }                                                                         \
  } while (0)

namespace {

hemirad::SceneDescription readScene(Bytes& in) {
  hemirad::SceneDescription d;
  const uint32_t points = in.small(24), patches = 1 + in.small(8), tris = in.small(24);
  for (uint32_t i = 0; i < points; ++i) d.points.push_back({in.number(), in.number(), in.number()});
  for (uint32_t t = 0; t < tris; ++t) {
    d.triangles.push_back({in.small(points + 1), in.small(points + 1), in.small(points + 1)});
    d.trianglePatch.push_back(in.small(patches));  // may point past the last patch
  }
  for (uint32_t p = 0; p < patches; ++p) {
    d.reflectance.push_back({in.unit(), in.unit(), in.byte() < 250 ? in.unit() : in.number()});
    d.emission.push_back({in.byte() < 128 ? 0.0 : in.unit() * 4, in.unit(),
                          in.byte() < 250 ? in.unit() : in.number()});
  }
  if (in.byte() & 1) d.surfaceId.assign(patches, 0);
  return d;
}

// HEMIRAD_FUZZ_VERBOSE=1 bin/hemirad_fuzz_solve crash-...: the scene a
// finding made, to turn it into a test.
void describe(const hemirad::SceneDescription& d) {
  if (!std::getenv("HEMIRAD_FUZZ_VERBOSE")) return;
  for (size_t i = 0; i < d.points.size(); ++i)
    std::fprintf(stderr, "point %zu: %.17g %.17g %.17g\n", i, d.points[i].x, d.points[i].y,
                 d.points[i].z);
  for (size_t t = 0; t < d.triangles.size(); ++t)
    std::fprintf(stderr, "triangle %zu: %u %u %u patch %u\n", t, d.triangles[t][0],
                 d.triangles[t][1], d.triangles[t][2], d.trianglePatch[t]);
  for (size_t p = 0; p < d.reflectance.size(); ++p)
    std::fprintf(stderr, "patch %zu: rho %g %g %g E %g %g %g\n", p, d.reflectance[p].x,
                 d.reflectance[p].y, d.reflectance[p].z, d.emission[p].x, d.emission[p].y,
                 d.emission[p].z);
}

struct Choices {
  hemirad::SceneOptions scene;
  hemirad::CriterionOptions criterion;
  hemirad::HemisphereOptions hemisphere;
  hemirad::SolverOptions solver;
  const char* strategy = "Uniform";
};

Choices readChoices(Bytes& in) {
  Choices c;
  c.scene.twoSided = in.byte() & 1;
  const char* strategies[] = {"Uniform",
                              "LocalDensity",
                              "GlobalDensity",
                              "GlobalDensityDynamic",
                              "VisibleSurface",
                              "VisibleSurfaceNeighbours",
                              "VisibleSurfaceDynamic",
                              "Auto"};
  c.criterion.maxLevel = static_cast<int>(in.small(2));
  c.criterion.subdivision =
      in.byte() & 1 ? hemirad::Subdivision::Regular : hemirad::Subdivision::Adaptive;
  c.hemisphere.uniformFraction = in.unit();
  hemirad::SolverOptions& o = c.solver;
  o.rays = in.small(3000);
  o.batches = 2 + in.small(4);
  o.convergenceThreshold = in.byte() < 240 ? in.unit() * 0.1 : in.number();
  o.maxIterations = 1 + in.small(40);
  o.seed = in.byte();
  o.threads = 1;
  o.controlVariate = in.byte() & 1;
  c.strategy = strategies[in.small(7)];
  // Read last: 0 (the bytes ran out) keeps the settings' defaults.
  if (const uint8_t b = in.byte()) {
    o.estimator = b & 1 ? hemirad::EstimatorKind::Bidirectional : hemirad::EstimatorKind::Shooting;
    o.directLight = b & 2;
    o.points = b & 4 ? hemirad::PointSetKind::Sobol : hemirad::PointSetKind::PseudoRandom;
  }
  return c;
}

void checkSolve(const hemirad::SolverResult& r) {
  for (size_t i = 0; i < r.radiosity.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      CHECK(std::isfinite(r.radiosity[i][c]) && r.radiosity[i][c] >= 0.0);
      CHECK(std::isfinite(r.irradiance[i][c]) && std::isfinite(r.radiosityStdError[i][c]));
    }
  CHECK(std::isfinite(r.energy.balanceError()) && r.energy.balanceError() < 1e-9);
}

// The view factors with options the bytes choose (none when the byte is 0).
// Every factor and error is finite and >= 0; without closure, a row of
// Uniform's cosine rays sums with its sky and back-face factors to 1.
void checkViewFactors(Bytes& in, const hemirad::Scene& scene, const Choices& c) {
  const uint8_t b = in.byte();
  if (b == 0) return;
  hemirad::ViewFactorOptions v;
  v.raysPerPatch = in.small(200);
  v.batches = 2 + in.small(3);
  v.seed = in.byte();
  v.threads = 1;
  v.estimator = b & 1 ? hemirad::EstimatorKind::Bidirectional : hemirad::EstimatorKind::Shooting;
  v.points = b & 2 ? hemirad::PointSetKind::Sobol : hemirad::PointSetKind::PseudoRandom;
  v.closure = b & 4;
  if (b & 8) v.rows.push_back(in.small(9));  // may be out of range
  auto sampler =
      hemirad::makeSampler(hemirad::strategyNamed(c.strategy), c.criterion, c.hemisphere);
  const hemirad::ViewFactorResult f = hemirad::computeViewFactors(scene, *sampler, v);
  for (size_t k = 0; k < f.entries(); ++k) {
    CHECK(std::isfinite(f.factor[k]) && f.factor[k] >= 0.0);
    CHECK(std::isfinite(f.stdError[k]) && f.stdError[k] >= 0.0);
  }
  const bool cosine = std::string(c.strategy) == "Uniform";
  for (size_t i = 0; i < f.computed.size(); ++i) {
    CHECK(std::isfinite(f.rowSum[i]) && std::isfinite(f.sky[i]) && std::isfinite(f.backFace[i]));
    if (f.computed[i] && cosine && !f.closed && !f.reciprocal)
      CHECK(std::fabs(f.rowSum[i] + f.sky[i] + f.backFace[i] - 1.0) < 1e-9);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Bytes in(data, size);
  try {
    hemirad::SceneDescription d = readScene(in);
    // The length unit, a power of two from the last byte (0: none): results
    // must not depend on it (the Scene scales for its ray tracer).
    const uint8_t unit = in.lastByte();
    if (unit != 0)
      for (auto& p : d.points) p *= std::ldexp(1.0, (static_cast<int>(unit) - 128) * 3 / 4);
    describe(d);
    const Choices c = readChoices(in);
    hemirad::Scene scene(d, c.scene);
    auto sampler =
        hemirad::makeSampler(hemirad::strategyNamed(c.strategy), c.criterion, c.hemisphere);
    checkSolve(hemirad::solve(scene, *sampler, c.solver));
    checkViewFactors(in, scene, c);
  } catch (const hemirad::InputError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
