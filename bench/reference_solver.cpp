// The reference answer for the benchmarks: a form-factor matrix estimated
// with many stratified rays per patch, then B = E + rho F B solved by
// Gauss-Seidel to 1e-12. It shares no sampling code with the strategies
// (its own random numbers, point and direction stratification); it uses the
// engine's Scene only for geometry and visibility (Embree).
//
//   hemirad_reference SCENE.vtp OUT.csv [rays_per_patch] [seed]
//
// Two independent halves of the rays give two solutions; their difference
// estimates the reference's own standard error, reported per patch and as
// an area-weighted relative RMS in the CSV header.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <glm/geometric.hpp>
#include <random>
#include <string>
#include <vector>

#include "HemiRadSceneBuilder.h"
#include "hemirad/scene.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkXMLPolyDataReader.h"

using namespace hemirad;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Stratified F for every patch: each triangle of patch i gets k x k jittered
// strata over its area and, independently shuffled, k x k jittered strata
// over the disk of the cosine map (r = sqrt(u), phi = 2 pi v). Row i is
//   F_ij = sum_t (A_t / A_i) * (hits of j from t) / n_t.
// Rows are independent (one generator per patch): computed in parallel.
std::vector<double> rowEstimates(const Scene& scene, uint64_t raysPerPatch, uint64_t seed) {
  const size_t n = scene.patchCount();
  std::vector<double> F(n * n, 0.0);
  tbb::parallel_for(uint32_t{0}, static_cast<uint32_t>(n), [&](uint32_t i) {
    std::mt19937_64 rng(seed * 1000003u + i);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    {
      const Patch& P = scene.patch(i);
      if (P.triangleCount == 0) return;
      for (uint32_t t = P.firstTriangle; t < P.firstTriangle + P.triangleCount; ++t) {
        const auto& v = scene.triangleVertices(t);
        const double area = 0.5 * glm::length(glm::cross(v[1] - v[0], v[2] - v[0]));
        const double share = area / P.area;
        const auto k = static_cast<uint32_t>(
            std::max(1.0, std::ceil(std::sqrt(share * static_cast<double>(raysPerPatch)))));
        const uint32_t m = k * k;
        std::vector<uint32_t> perm(m);
        for (uint32_t q = 0; q < m; ++q) perm[q] = q;
        std::shuffle(perm.begin(), perm.end(), rng);
        const glm::dvec3 nrm = scene.triangleNormal(t);
        const glm::dvec3 helper = std::abs(nrm.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
        const glm::dvec3 tx = glm::normalize(glm::cross(helper, nrm)), ty = glm::cross(nrm, tx);
        const double weight = share / m;
        for (uint32_t q = 0; q < m; ++q) {
          const double a = ((q % k) + uni(rng)) / k, b = ((q / k) + uni(rng)) / k;
          const uint32_t d = perm[q];
          const double c = ((d % k) + uni(rng)) / k, e = ((d / k) + uni(rng)) / k;
          const double s = std::sqrt(a);
          SurfacePoint from{(1 - s) * v[0] + s * (1 - b) * v[1] + s * b * v[2], t};
          const double r = std::sqrt(c), phi = 2 * kPi * e;
          const glm::dvec3 dir = glm::normalize(r * std::cos(phi) * tx + r * std::sin(phi) * ty +
                                                std::sqrt(std::max(0.0, 1 - c)) * nrm);
          const glm::dvec3 origin = from.position + scene.triangleOffset(t) * nrm;
          const Hit hit = scene.traceFrom(i, from, origin, dir);
          if (hit.patch != kNoPatch && hit.frontFace) F[i * n + hit.patch] += weight;
        }
      }
    }
  });
  return F;
}

// Reciprocity: G_ij = A_i F_ij = A_j F_ji is estimated from both ends. With
// the same rays per patch, the estimate from i has variance ~ A_i G / N and
// the one from j ~ A_j G / N, so the inverse-variance combination weighs
// them by 1/A_i and 1/A_j: a small emitter's own rays decide how much it
// lights a large wall, which gathering from the wall alone would see noisily.
std::vector<double> formFactors(const Scene& scene, uint64_t raysPerPatch, uint64_t seed) {
  const std::vector<double> R = rowEstimates(scene, raysPerPatch, seed);
  const size_t n = scene.patchCount();
  std::vector<double> F(n * n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const double ai = scene.patch(i).area;
    if (!(ai > 0.0)) continue;
    for (size_t j = 0; j < n; ++j) {
      const double aj = scene.patch(j).area;
      if (!(aj > 0.0)) continue;
      const double gi = ai * R[i * n + j], gj = aj * R[j * n + i];
      const double g = (gi / ai + gj / aj) / (1.0 / ai + 1.0 / aj);
      F[i * n + j] = g / ai;
    }
  }
  return F;
}

// B = E + rho F B, per channel, Gauss-Seidel until the largest change is
// below 1e-12 of the largest radiosity.
std::vector<glm::dvec3> solveRadiosity(const Scene& scene, const std::vector<double>& F) {
  const size_t n = scene.patchCount();
  std::vector<glm::dvec3> B(n);
  for (size_t i = 0; i < n; ++i) B[i] = scene.patch(i).emission;
  for (int sweep = 0; sweep < 100000; ++sweep) {
    double change = 0.0, top = 0.0;
    for (size_t i = 0; i < n; ++i) {
      glm::dvec3 gather(0.0);
      for (size_t j = 0; j < n; ++j)
        if (F[i * n + j] != 0.0) gather += F[i * n + j] * B[j];
      const glm::dvec3 next = scene.patch(i).emission + scene.patch(i).reflectance * gather;
      change = std::max(change, glm::length(next - B[i]));
      top = std::max(top, glm::length(next));
      B[i] = next;
    }
    if (change <= 1e-12 * std::max(top, 1e-300)) break;
  }
  return B;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s SCENE.vtp OUT.csv [rays_per_patch] [seed]\n", argv[0]);
    return 2;
  }
  const uint64_t rays = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 20000;
  const uint64_t seed = argc > 4 ? std::strtoull(argv[4], nullptr, 10) : 1;
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(argv[1]);
  reader->Update();
  vtkPolyData* pd = reader->GetOutput();
  if (!pd || pd->GetNumberOfCells() == 0) {
    std::fprintf(stderr, "cannot read polygons from %s\n", argv[1]);
    return 1;
  }
  const auto start = std::chrono::steady_clock::now();
  adapter::BuiltScene built = adapter::buildScene(pd, adapter::MaterialArrays{});
  Scene scene(built.description);
  const size_t n = scene.patchCount();
  // Two independent halves: their mean is the reference, their spread its error.
  const auto F1 = formFactors(scene, rays / 2, 2 * seed),
             F2 = formFactors(scene, rays / 2, 2 * seed + 1);
  std::vector<double> F(F1.size());
  for (size_t k = 0; k < F.size(); ++k) F[k] = 0.5 * (F1[k] + F2[k]);
  const auto B = solveRadiosity(scene, F), B1 = solveRadiosity(scene, F1),
             B2 = solveRadiosity(scene, F2);
  double e2 = 0.0, a = 0.0;
  std::vector<glm::dvec3> se(n);
  for (size_t i = 0; i < n; ++i) {
    se[i] = glm::abs(B1[i] - B2[i]) / 2.0;  // standard error of the mean of two
    const double lum = (B[i].x + B[i].y + B[i].z) / 3.0;
    if (lum > 0.0) {
      e2 += scene.patch(i).area * std::pow((se[i].x + se[i].y + se[i].z) / 3.0 / lum, 2);
      a += scene.patch(i).area;
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ofstream out(argv[2]);
  out << "# hemirad reference: " << rays << " stratified rays per patch, seed " << seed
      << ", relative_rms_se " << std::sqrt(e2 / std::max(a, 1e-300)) << ", seconds " << seconds
      << "\n";
  out << "cell,area,B_r,B_g,B_b,se_r,se_g,se_b\n";
  out.precision(17);
  for (size_t i = 0; i < n; ++i)
    out << built.patchCell[i] << "," << scene.patch(i).area << "," << B[i].x << "," << B[i].y << ","
        << B[i].z << "," << se[i].x << "," << se[i].y << "," << se[i].z << "\n";
  std::printf("%zu patches, relative RMS standard error %.3g, %.1f s\n", n,
              std::sqrt(e2 / std::max(a, 1e-300)), seconds);
  return 0;
}
