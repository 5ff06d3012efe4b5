// Transport rays per second of the whole solver against a raw Embree
// rtcIntersect1 loop over the same triangles, rays and threads: the ratio is
// the engine's overhead (sampling, power bookkeeping, deterministic
// accumulation). Both run in this process, one after the other, so the
// ratio is meaningful on a shared, noisy machine; absolute rates are not.
//
//   hemirad_bench_engine_overhead [rays] [repeats]     (CSV on stdout)
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <glm/geometric.hpp>
#include <vector>

#include "../tests/core/scenes.h"
#include "hemirad/rng.h"
#include "hemirad/sampler.h"
#include "hemirad/sampling.h"
#include "hemirad/solver.h"

using namespace hemirad;

namespace {

double seconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

// Diffuse rays from uniform points of random triangles, traced with
// rtcIntersect1 and nothing else, on a device made with `config`; returns
// rays per second.
double rawEmbree(const SceneDescription& d, uint64_t rays, int threads, const char* config) {
  RTCDevice dev = rtcNewDevice(config);
  RTCScene scene = rtcNewScene(dev);
  RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                        RTC_FORMAT_FLOAT3, 12, d.points.size()));
  for (size_t i = 0; i < d.points.size(); ++i)
    for (int c = 0; c < 3; ++c) v[3 * i + c] = static_cast<float>(d.points[i][c]);
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, d.triangles.size()));
  for (size_t t = 0; t < d.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) idx[3 * t + k] = d.triangles[t][k];
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(scene);

  const Philox4x32 gen(1);
  const size_t nt = d.triangles.size();
  tbb::task_arena arena(threads);
  const auto start = std::chrono::steady_clock::now();
  const uint64_t hits = arena.execute([&] {
    return tbb::parallel_reduce(
        tbb::blocked_range<uint64_t>(0, rays, 256), uint64_t{0},
        [&](const tbb::blocked_range<uint64_t>& r, uint64_t acc) {
          RTCIntersectContext ctx;
          rtcInitIntersectContext(&ctx);
          for (uint64_t i = r.begin(); i < r.end(); ++i) {
            const auto u = RayRandom(gen, {0, 0, i}).uniforms(0);
            const auto w = RayRandom(gen, {0, 0, i}).uniforms(1);
            const auto& tri = d.triangles[std::min<size_t>(nt - 1, size_t(u[0] * nt))];
            const glm::dvec3 a = d.points[tri[0]], b = d.points[tri[1]], c = d.points[tri[2]];
            const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
            const glm::dvec3 bc = sampleTriangleBarycentric(u[1], u[2]);
            const glm::dvec3 o = bc.x * a + bc.y * b + bc.z * c + 1e-6 * n;
            const glm::dvec3 dir = Frame(n).toWorld(sampleCosineHemisphere(w[0], w[1]));
            RTCRayHit rh{};
            rh.ray.org_x = float(o.x), rh.ray.org_y = float(o.y), rh.ray.org_z = float(o.z);
            rh.ray.dir_x = float(dir.x), rh.ray.dir_y = float(dir.y), rh.ray.dir_z = float(dir.z);
            rh.ray.tnear = 0.0f;
            rh.ray.tfar = 1e30f;
            rh.ray.mask = ~0u;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(scene, &ctx, &rh);
            acc += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
          }
          return acc;
        },
        [](uint64_t a, uint64_t b) { return a + b; });
  });
  const double rate = rays / seconds(start);
  if (hits == 0) std::fprintf(stderr, "raw loop hit nothing\n");
  rtcReleaseScene(scene);
  rtcReleaseDevice(dev);
  return rate;
}

double engine(const SceneDescription& d, uint64_t rays, int threads) {
  Scene scene(d);
  UniformSampler sampler;
  SolverOptions o;
  o.rays = rays;
  o.threads = threads;  // default threshold and iterations: a typical solve
  const SolverResult r = solve(scene, sampler, o);
  return r.transportRayCount / r.seconds;
}

}  // namespace

int main(int argc, char** argv) {
  const uint64_t rays = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 4000000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  // Raw Embree twice: with its own choice of kernels (AVX-512 where the CPU
  // has it) and held to AVX2 as the engine's Scene is (scene.cpp): what the
  // cap costs.
  std::printf(
      "scene,triangles,threads,rays,raw_embree_mrays_s,raw_embree_avx2_mrays_s,engine_mrays_s,"
      "overhead_ratio,avx2_cap_ratio\n");
  for (int m : {2, 16, 64}) {
    const SceneDescription d = hemirad::test::furnace(m, 0.5, 1.0);
    for (int threads : {1, 2}) {
      // Median of interleaved repeats: both see the same machine load.
      std::vector<double> raw, raw2, eng;
      for (int k = 0; k < repeats; ++k) {
        raw.push_back(rawEmbree(d, rays, threads, nullptr));
        raw2.push_back(rawEmbree(d, rays, threads, "max_isa=avx2"));
        eng.push_back(engine(d, rays, threads));
      }
      auto median = [](std::vector<double>& v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
      };
      const double r = median(raw), r2 = median(raw2), e = median(eng);
      std::printf("furnace_%d,%zu,%d,%llu,%.2f,%.2f,%.2f,%.2f,%.2f\n", m, d.triangles.size(),
                  threads, static_cast<unsigned long long>(rays), r / 1e6, r2 / 1e6, e / 1e6, r / e,
                  r / r2);
      std::fflush(stdout);
    }
  }
}
