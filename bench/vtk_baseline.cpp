// What a VTK user would write without HemiRad: stochastic Jacobi shooting
// (the same uniform estimator as the engine's Uniform strategy) whose first
// hits come from a VTK cell locator's IntersectWithLine (vtkStaticCellLocator,
// vtkCellLocator, vtkOBBTree, vtkModifiedBSPTree), against the HemiRad engine
// on the same triangles and the same number of transport rays. Both run in
// this process, one after the other, so the ratio of their rates is
// meaningful on a shared machine; absolute rates are not.
//
// The baseline is single-threaded: a user would write a serial loop, and the
// engine is compared with it at 1 thread and at 2. (The generic-cell
// IntersectWithLine overload used here is the thread-safe one, so a user
// could parallelise it; at best that divides its time by the core count.)
//
// To make it the same estimator, the baseline takes the engine's plan of rays
// per iteration (raysThisIteration) and its systematic counts per patch
// (systematicCounts), in one batch with the whole budget; everything per ray
// (triangle by area, uniform point, cosine direction, first hit, front-face
// test, deposit) is plain C++ and VTK. On the furnace (every patch E, rho:
// B = E / (1 - rho) everywhere) both relative RMSEs are printed, to show they
// compute the same answer to within their noise; missed_fraction is the share
// of the baseline's rays the locator reported as hitting nothing (0 in a
// closed furnace unless the locator is wrong).
//
//   hemirad_bench_vtk_baseline [rays] [repeats] [scene.vtp]   (CSV on stdout)
//
// rays: the engine's Rays (default 400000); repeats: runs of each baseline
// (default 1; the engine runs at least 3 times), medians reported.
#include <vtkCellArray.h>
#include <vtkCellLocator.h>
#include <vtkGenericCell.h>
#include <vtkModifiedBSPTree.h>
#include <vtkNew.h>
#include <vtkOBBTree.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStaticCellLocator.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <glm/geometric.hpp>
#include <random>
#include <string>
#include <vector>

#include "../tests/core/scenes.h"
#include "HemiRadSceneBuilder.h"
#include "hemirad/ray_plan.h"
#include "hemirad/sampler.h"
#include "hemirad/sampling.h"
#include "hemirad/scene.h"
#include "hemirad/solver.h"

using namespace hemirad;

namespace {

double seconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}
double sum3(const glm::dvec3& v) { return v.x + v.y + v.z; }

// The scene as a VTK user holds it: one vtkPolyData of triangles, a cell ->
// patch map, per-patch materials and areas.
struct VtkScene {
  vtkSmartPointer<vtkPolyData> poly;
  std::vector<uint32_t> cellPatch;
  std::vector<glm::dvec3> cellNormal;
  std::vector<std::array<glm::dvec3, 3>> cellVerts;
  std::vector<std::vector<uint32_t>> patchCells;
  std::vector<std::vector<double>> patchCdf;  // cumulative area of the patch's cells
  std::vector<double> area;
  std::vector<glm::dvec3> rho, emission;
  double diagonal = 1.0;
};

VtkScene toVtk(const SceneDescription& d) {
  VtkScene s;
  const size_t np = d.reflectance.size();
  s.patchCells.resize(np);
  s.patchCdf.resize(np);
  s.area.assign(np, 0.0);
  s.rho = d.reflectance;
  s.emission = d.emission;
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  for (const auto& p : d.points) pts->InsertNextPoint(p.x, p.y, p.z);
  vtkNew<vtkCellArray> cells;
  for (size_t t = 0; t < d.triangles.size(); ++t) {
    const auto& tri = d.triangles[t];
    const glm::dvec3 a = d.points[tri[0]], b = d.points[tri[1]], c = d.points[tri[2]];
    const glm::dvec3 cr = glm::cross(b - a, c - a);
    const double ar = 0.5 * glm::length(cr);
    if (!(ar > 0.0)) continue;  // as the engine: zero-area triangles take no part
    const vtkIdType ids[3] = {tri[0], tri[1], tri[2]};
    const auto cell = static_cast<uint32_t>(cells->InsertNextCell(3, ids));
    const uint32_t p = d.trianglePatch[t];
    s.cellPatch.push_back(p);
    s.cellNormal.push_back(cr / (2.0 * ar));
    s.cellVerts.push_back({a, b, c});
    s.area[p] += ar;
    s.patchCells[p].push_back(cell);
    s.patchCdf[p].push_back(s.area[p]);
  }
  s.poly = vtkSmartPointer<vtkPolyData>::New();
  s.poly->SetPoints(pts);
  s.poly->SetPolys(cells);
  double bounds[6];
  s.poly->GetBounds(bounds);
  s.diagonal = std::sqrt(std::pow(bounds[1] - bounds[0], 2) + std::pow(bounds[3] - bounds[2], 2) +
                         std::pow(bounds[5] - bounds[4], 2));
  return s;
}

// IntersectWithLine's tolerance (parametric, of the cell's own intersection test).
constexpr double kTolerance = 1e-9;

struct BaselineResult {
  std::vector<glm::dvec3> radiosity;
  uint64_t rays = 0;
  uint64_t misses = 0, backHits = 0;
  double seconds = 0.0;
};

// Stochastic Jacobi shooting with first hits from `locator`, serial.
BaselineResult shoot(const VtkScene& s, vtkAbstractCellLocator* locator, uint64_t budget,
                     double threshold, uint64_t seed) {
  const size_t n = s.area.size();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<glm::dvec3> unshot(n), received(n, glm::dvec3(0.0)), fresh(n, glm::dvec3(0.0));
  glm::dvec3 emitted(0.0);
  double areaSum = 0.0, rhoArea = 0.0;
  for (size_t i = 0; i < n; ++i) {
    unshot[i] = s.emission[i] * s.area[i];
    emitted += unshot[i];
    areaSum += s.area[i];
    rhoArea += s.area[i] * sum3(s.rho[i]) / 3.0;
  }
  const double emittedSum = sum3(emitted);
  double ratio = rhoArea / areaSum;
  vtkNew<vtkGenericCell> cell;
  const double reach = 2.0 * s.diagonal;
  const double offset = 1e-7 * s.diagonal;  // off the source plane, as a user would
  BaselineResult out;
  std::vector<double> weights(n);
  uint64_t remaining = budget;
  const auto start = std::chrono::steady_clock::now();
  for (uint32_t it = 0; it < 1000 && remaining > 0; ++it) {
    double unshotSum = 0.0;
    uint64_t holders = 0;
    for (size_t i = 0; i < n; ++i) unshotSum += (weights[i] = sum3(unshot[i]));
    for (size_t i = 0; i < n; ++i) holders += weights[i] > 1e-12 * unshotSum;
    if (unshotSum <= threshold * emittedSum) break;
    const uint64_t rays =
        raysThisIteration(remaining, ratio, unshotSum / emittedSum, threshold, 1000 - it, holders);
    const std::vector<uint64_t> counts = systematicCounts(weights, rays, uni(rng));
    for (uint32_t i = 0; i < n; ++i) {
      if (counts[i] == 0) continue;
      const glm::dvec3 share = unshot[i] / static_cast<double>(counts[i]);
      unshot[i] = glm::dvec3(0.0);
      const auto& cdf = s.patchCdf[i];
      for (uint64_t k = 0; k < counts[i]; ++k) {
        // A triangle by area, a uniform point on it, a cosine direction.
        const double pick = uni(rng) * cdf.back();
        const size_t j = std::min<size_t>(
            cdf.size() - 1, std::upper_bound(cdf.begin(), cdf.end(), pick) - cdf.begin());
        const uint32_t c = s.patchCells[i][j];
        const auto& v = s.cellVerts[c];
        const double r1 = std::sqrt(uni(rng)), r2 = uni(rng);
        const glm::dvec3 nrm = s.cellNormal[c];
        const glm::dvec3 o = (1 - r1) * v[0] + r1 * (1 - r2) * v[1] + r1 * r2 * v[2] + offset * nrm;
        const glm::dvec3 tx = glm::normalize(
            glm::cross(std::abs(nrm.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0), nrm));
        const glm::dvec3 ty = glm::cross(nrm, tx);
        const double rr = std::sqrt(uni(rng)), phi = 2 * kPi * uni(rng);
        const glm::dvec3 dir = rr * std::cos(phi) * tx + rr * std::sin(phi) * ty +
                               std::sqrt(std::max(0.0, 1 - rr * rr)) * nrm;
        const double p1[3] = {o.x, o.y, o.z};
        const double p2[3] = {o.x + reach * dir.x, o.y + reach * dir.y, o.z + reach * dir.z};
        double t = 0.0, x[3], pc[3];
        int subId = 0;
        vtkIdType hit = -1;
        if (!locator->IntersectWithLine(p1, p2, kTolerance, t, x, pc, subId, hit, cell) || hit < 0)
          ++out.misses;
        else if (glm::dot(dir, s.cellNormal[hit]) < 0.0)
          fresh[s.cellPatch[hit]] += share;  // front face: received
        else
          ++out.backHits;  // back face: absorbed
      }
      out.rays += counts[i];
    }
    double nextSum = 0.0;
    for (size_t i = 0; i < n; ++i) {
      unshot[i] += s.rho[i] * fresh[i];
      received[i] += fresh[i];
      fresh[i] = glm::dvec3(0.0);
      nextSum += sum3(unshot[i]);
    }
    remaining -= rays;
    ratio = std::clamp(nextSum / unshotSum, 0.0, 0.9999);
  }
  out.seconds = seconds(start);
  out.radiosity.resize(n);
  for (size_t i = 0; i < n; ++i)
    out.radiosity[i] = s.emission[i] + s.rho[i] * received[i] / std::max(s.area[i], 1e-300);
  return out;
}

// Area-weighted relative RMSE (mean of RGB) against B = E / (1 - rho); only
// for the furnace, where every patch has the same E and rho.
double furnaceRmse(const std::vector<glm::dvec3>& B, const std::vector<double>& area,
                   double exact) {
  double e2 = 0.0, a = 0.0;
  for (size_t i = 0; i < B.size(); ++i) {
    e2 += area[i] * std::pow((sum3(B[i]) / 3.0 - exact) / exact, 2);
    a += area[i];
  }
  return std::sqrt(e2 / a);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The locators a VTK user can pick for IntersectWithLine, and the scene
// sizes each is run on in this VTK (ParaView 5.11's, 9.2.20230111).
struct Locator {
  const char* name;
  vtkSmartPointer<vtkAbstractCellLocator> (*make)();
  size_t maxTriangles;
  const char* why;
  bool reliable;  ///< finds every first hit; a miss in the closed furnace fails the run
};
template <class T>
vtkSmartPointer<vtkAbstractCellLocator> makeLocator() {
  return vtkSmartPointer<T>::New();
}
const Locator kLocators[] = {
    {"vtkStaticCellLocator", makeLocator<vtkStaticCellLocator>, SIZE_MAX, "", true},
    {"vtkCellLocator", makeLocator<vtkCellLocator>, SIZE_MAX, "", true},
    // Its first-hit query costs ~0.4 ms a ray at 3k triangles and ~2 ms at
    // 49k: the full run's rays would take many minutes there.
    {"vtkOBBTree", makeLocator<vtkOBBTree>, 1000, "0.4 ms a ray at 3k triangles, 2 ms at 49k",
     true},
    // Misses ~10% of the first hits inside the 192-triangle furnace (every
    // ray must hit) and crashes inside IntersectWithLine from 384 triangles
    // on: only the smallest scene, with its misses shown.
    {"vtkModifiedBSPTree", makeLocator<vtkModifiedBSPTree>, 256,
     "it crashes inside IntersectWithLine from 384 triangles in this VTK", false},
};

struct Case {
  std::string name;
  SceneDescription d;
  double exact;  // furnace B; 0: no analytic answer
};

}  // namespace

int main(int argc, char** argv) {
  const uint64_t rays = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 400000;
  const int repeats = std::max(1, argc > 2 ? std::atoi(argv[2]) : 1);
  const double rho = 0.5, E = 1.0;
  std::vector<Case> cases;
  for (int m : {4, 16, 64})
    cases.push_back({"furnace_" + std::to_string(m), test::furnace(m, rho, E), E / (1 - rho)});
  if (argc > 3) {
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName(argv[3]);
    reader->Update();
    vtkPolyData* pd = reader->GetOutput();
    if (!pd || pd->GetNumberOfCells() == 0) {
      std::fprintf(stderr, "cannot read polygons from %s\n", argv[3]);
      return 1;
    }
    std::string name = argv[3];
    name = name.substr(name.find_last_of('/') + 1);
    name = name.substr(0, name.find('.'));
    cases.push_back({name, adapter::buildScene(pd, adapter::MaterialArrays{}).description, 0.0});
  }

  bool failed = false;
  std::printf(
      "scene,triangles,patches,locator,rays,locator_build_s,baseline_mrays_s,engine_1t_mrays_s,"
      "engine_2t_mrays_s,ratio_1t,ratio_2t,missed_fraction,baseline_rmse,engine_rmse\n");
  for (const Case& c : cases) {
    const Scene scene(c.d);
    const VtkScene vs = toVtk(c.d);
    std::vector<double> area;
    for (const auto& p : scene.patches()) area.push_back(p.area);
    struct Run {
      const Locator* kind;
      vtkSmartPointer<vtkAbstractCellLocator> locator;
      double build = 0.0;
      uint64_t rays = 0, missed = 0;
      std::vector<double> rate, rmse;
    };
    std::vector<Run> runs;
    for (const Locator& l : kLocators) {
      if (vs.cellPatch.size() > l.maxTriangles) {
        std::fprintf(stderr, "%s: %s skipped above %zu triangles (%s)\n", c.name.c_str(), l.name,
                     l.maxTriangles, l.why);
        continue;
      }
      Run r{&l, l.make()};
      r.locator->SetDataSet(vs.poly);
      const auto t0 = std::chrono::steady_clock::now();
      r.locator->BuildLocator();
      r.build = seconds(t0);
      runs.push_back(std::move(r));
    }
    // Interleaved repeats (each sees the same machine load): the engine, fast,
    // at least three times for a median; the baselines `repeats` times, with
    // the engine's transport ray count as their budget.
    std::vector<double> eng1, eng2, rmseE;
    for (int k = 0; k < std::max(3, repeats); ++k) {
      SolverResult r1, r2;
      for (int threads : {1, 2}) {
        UniformSampler sampler;
        SolverOptions o;
        o.rays = rays;
        o.seed = static_cast<uint64_t>(k);
        o.threads = threads;  // default threshold and batches: a typical solve
        (threads == 1 ? r1 : r2) = solve(scene, sampler, o);
      }
      eng1.push_back(r1.transportRayCount / r1.seconds);
      eng2.push_back(r2.transportRayCount / r2.seconds);
      if (c.exact > 0.0 && k < repeats) rmseE.push_back(furnaceRmse(r1.radiosity, area, c.exact));
      for (Run& run : runs) {
        if (k >= repeats) break;
        const BaselineResult b = shoot(vs, run.locator, r1.transportRayCount,
                                       SolverOptions{}.convergenceThreshold, 1000 + k);
        run.rays = b.rays;
        run.missed = b.misses;
        run.rate.push_back(b.rays / b.seconds);
        if (c.exact > 0.0) run.rmse.push_back(furnaceRmse(b.radiosity, vs.area, c.exact));
      }
    }
    const double e1 = median(eng1), e2 = median(eng2);
    for (const Run& run : runs) {
      if (run.kind->reliable && c.exact > 0.0 && run.missed > 0) {
        std::fprintf(stderr, "%s: %s missed %llu rays inside the closed furnace\n", c.name.c_str(),
                     run.kind->name, static_cast<unsigned long long>(run.missed));
        failed = true;
      }
      const double b = median(run.rate);
      std::printf("%s,%zu,%zu,%s,%llu,%.3f,%.4f,%.2f,%.2f,%.0f,%.0f,%.4f,", c.name.c_str(),
                  vs.cellPatch.size(), vs.area.size(), run.kind->name,
                  static_cast<unsigned long long>(run.rays), run.build, b / 1e6, e1 / 1e6, e2 / 1e6,
                  e1 / b, e2 / b, double(run.missed) / std::max<uint64_t>(run.rays, 1));
      if (c.exact > 0.0)
        std::printf("%.4f,%.4f\n", median(run.rmse), median(rmseE));
      else
        std::printf(",\n");
    }
    std::fflush(stdout);
  }
  return failed ? 1 : 0;
}
