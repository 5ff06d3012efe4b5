// Bitwise checksums of solves recorded before the engine's front door was
// rebuilt (issue 12): refactoring must not change a bit of what a seed gives.
// Uniform must keep its checksums for good. The hemisphere strategies keep
// theirs except where a change of their sampling is intended and verified by
// the statistical tests (then the recorded value is updated, with the reason,
// in the same commit). Updated 2026-12-17 for every subdividing strategy:
// the strata of a hemisphere take their directions from point sequences of
// their own (hemisphere_sampler.cpp), unbiased as the strategy tests check.
//
// HEMIRAD_PRINT_CHECKSUMS=1 prints the current table instead of checking it.
#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hemirad/criteria.h"
#include "hemirad/hemisphere_sampler.h"
#include "hemirad/solver.h"
#include "scenes.h"

using namespace hemirad;

namespace {

struct Case {
  const char* name;
  const char* scene;  ///< furnace, openBox, openBoxTwoSided, sphere
  const char* strategy;
  Subdivision subdivision;
  Allocation allocation;
  uint64_t checksum;
};

uint64_t fnv(uint64_t h, const void* data, size_t size) {
  const auto* b = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) h = (h ^ b[i]) * 1099511628211ull;
  return h;
}

template <class T>
uint64_t fnvVector(uint64_t h, const std::vector<T>& v) {
  return fnv(h, v.data(), v.size() * sizeof(T));
}

SceneDescription sceneNamed(const std::string& name) {
  if (name == "furnace") return test::furnace(3, 0.5, 1.0);
  if (name == "sphere") return test::sphereInterior(6, 12, 0.6, 0.8, 1.0);
  return test::openBox();
}

uint64_t checksumOf(const Case& c) {
  SceneOptions so;
  so.twoSided = std::string(c.scene) == "openBoxTwoSided";
  const Scene scene(sceneNamed(c.scene), so);
  CriterionOptions co;
  co.subdivision = c.subdivision;
  co.maxLevel = 2;
  HemisphereOptions ho;
  ho.allocation = c.allocation;
  auto sampler = makeSampler(strategyNamed(c.strategy), co, ho);
  SolverOptions o = test::baselineOptions();
  o.rays = 120000;
  o.batches = 4;
  o.seed = 7;
  o.threads = 2;
  const SolverResult r = solve(scene, *sampler, o);
  uint64_t h = 1469598103934665603ull;
  h = fnvVector(h, r.radiosity);
  h = fnvVector(h, r.irradiance);
  h = fnvVector(h, r.radiosityStdError);
  h = fnvVector(h, r.transportRays);
  h = fnvVector(h, r.complexity);
  // The totals recorded then (gatheringSurplus came later: 0 when shooting).
  for (const glm::dvec3* e : {&r.energy.emitted, &r.energy.absorbed, &r.energy.backFace,
                              &r.energy.escaped, &r.energy.unshot})
    h = fnv(h, e, sizeof *e);
  EXPECT_EQ(r.energy.gatheringSurplus, glm::dvec3(0.0));
  h = fnv(h, &r.iterations, sizeof r.iterations);
  h = fnv(h, &r.subdivisionRayCount, sizeof r.subdivisionRayCount);
  h = fnv(h, &r.transportRayCount, sizeof r.transportRayCount);
  return h;
}

constexpr Subdivision kReg = Subdivision::Regular, kAda = Subdivision::Adaptive;
constexpr Allocation kProj = Allocation::Projected, kLeaf = Allocation::PerLeaf;

// Recorded at 6f4e88a (before issue 12), g++ 12.2, x86_64, Release. Uniform
// and Auto/furnace (whose pilot subdivides nothing) are still those values.
// The subdivided strategies changed once, on purpose: their directions now
// come from the point set through a direct map (the stratum's leaf and the
// point inside it from two numbers, TriangleSampler's inversion instead of
// rejection); test_strategies and test_spherical_inversion verify them.
// Auto on the open boxes changed once more when a pilot that mostly escapes
// stopped subdividing (measured to lose, criteria.cpp).
const Case kCases[] = {
    {"Uniform/furnace", "furnace", "Uniform", kAda, kProj, 0x972fe40e17b942b7ull},
    {"Uniform/openBox", "openBox", "Uniform", kAda, kProj, 0xc142f4356d46c23cull},
    {"Uniform/openBoxTwoSided", "openBoxTwoSided", "Uniform", kAda, kProj, 0x8efdd0bb17a4d039ull},
    {"Uniform/sphere", "sphere", "Uniform", kAda, kProj, 0x41923aa115965063ull},
    {"LocalDensity/Regular", "openBox", "LocalDensity", kReg, kProj, 0xe5defad68513ccbdull},
    {"LocalDensity/Adaptive", "openBox", "LocalDensity", kAda, kProj, 0x15f69ee9bd9b17e7ull},
    {"GlobalDensity/Regular", "openBox", "GlobalDensity", kReg, kProj, 0x632f43f99b50a682ull},
    {"GlobalDensity/Adaptive/PerLeaf", "openBox", "GlobalDensity", kAda, kLeaf,
     0xcd1cbf58cb2fa5aaull},
    {"GlobalDensityDynamic", "openBox", "GlobalDensityDynamic", kReg, kProj, 0x562d650a16a4e5dcull},
    {"VisibleSurface", "openBox", "VisibleSurface", kAda, kProj, 0xefa4eeaa8c084a94ull},
    {"VisibleSurface/PerLeaf", "openBox", "VisibleSurface", kAda, kLeaf, 0xdcba742efbc04946ull},
    {"VisibleSurfaceNeighbours", "openBox", "VisibleSurfaceNeighbours", kAda, kProj,
     0x638106b1c55665bcull},
    {"VisibleSurfaceDynamic", "openBox", "VisibleSurfaceDynamic", kAda, kProj,
     0xebc88b0e11140759ull},
    {"Auto/openBox", "openBox", "Auto", kAda, kProj, 0xc993663515e74a98ull},
    {"Auto/furnace", "furnace", "Auto", kAda, kProj, 0xee0e59aa6e246894ull},
    {"Auto/openBoxTwoSided", "openBoxTwoSided", "Auto", kAda, kProj, 0x53093155c6734356ull},
};

}  // namespace

TEST(Checksums, SolvesAreBitwiseWhatTheyWere) {
  const bool print = std::getenv("HEMIRAD_PRINT_CHECKSUMS") != nullptr;
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.name);
    const uint64_t h = checksumOf(c);
    if (print)
      std::printf("    {\"%s\", ..., 0x%016" PRIx64 "ull},\n", c.name, h);
    else
      EXPECT_EQ(h, c.checksum) << "0x" << std::hex << h;
  }
}
