// libFuzzer harness: arbitrary bytes -> a small scene (points, triangles,
// patches, materials, options) -> Scene and a tiny solve with a strategy the
// bytes choose. Bad input must be rejected with hemirad::InputError or
// std::invalid_argument; anything else (a crash, a sanitizer report, NaN or
// Inf in a result, a negative radiosity, energy not conserved) is a finding.
//   scripts/fuzz.sh [--seconds N]      (builds build-fuzz/ with clang)
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "hemirad/criteria.h"
#include "hemirad/scene.h"
#include "hemirad/solver.h"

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

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Bytes in(data, size);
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
  hemirad::SceneOptions so;
  so.twoSided = in.byte() & 1;
  const char* strategies[] = {"Uniform",
                              "LocalDensity",
                              "GlobalDensity",
                              "GlobalDensityDynamic",
                              "VisibleSurface",
                              "VisibleSurfaceNeighbours",
                              "VisibleSurfaceDynamic",
                              "Auto"};
  hemirad::CriterionOptions co;
  co.maxLevel = static_cast<int>(in.small(2));
  co.subdivision = in.byte() & 1 ? hemirad::Subdivision::Regular : hemirad::Subdivision::Adaptive;
  hemirad::HemisphereOptions ho;
  ho.uniformFraction = in.unit();
  hemirad::SolverOptions o;
  o.rays = in.small(3000);
  o.batches = 2 + in.small(4);
  o.convergenceThreshold = in.byte() < 240 ? in.unit() * 0.1 : in.number();
  o.maxIterations = 1 + in.small(40);
  o.seed = in.byte();
  o.threads = 1;
  o.controlVariate = in.byte() & 1;
  const char* strategy = strategies[in.small(7)];
  try {
    hemirad::Scene scene(d, so);
    auto sampler = hemirad::makeSampler(hemirad::strategyNamed(strategy), co, ho);
    const hemirad::SolverResult r = hemirad::solve(scene, *sampler, o);
    for (size_t i = 0; i < r.radiosity.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        CHECK(std::isfinite(r.radiosity[i][c]) && r.radiosity[i][c] >= 0.0);
        CHECK(std::isfinite(r.irradiance[i][c]) && std::isfinite(r.radiosityStdError[i][c]));
      }
    CHECK(std::isfinite(r.energy.balanceError()) && r.energy.balanceError() < 1e-9);
  } catch (const hemirad::InputError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
