#include "hemirad/hemisphere_neighbours.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <map>

namespace hemirad {
namespace {

struct EdgeOnCircle {
  glm::dvec3 u, w;    // endpoints
  glm::dvec3 circle;  // unit normal of the great circle, canonical sign
  double lo, hi;      // angular interval along the circle
  uint32_t tri;
};

}  // namespace

std::vector<std::vector<Neighbour>> findEdgeNeighbours(const std::vector<SphericalTriangle>& tris) {
  std::vector<EdgeOnCircle> edges;
  edges.reserve(3 * tris.size());
  for (uint32_t t = 0; t < tris.size(); ++t) {
    const glm::dvec3 v[3] = {tris[t].a, tris[t].b, tris[t].c};
    for (int e = 0; e < 3; ++e) {
      const glm::dvec3& u = v[e];
      const glm::dvec3& w = v[(e + 1) % 3];
      if (std::abs(u.z) < 1e-12 && std::abs(w.z) < 1e-12) continue;  // the horizon
      glm::dvec3 m = glm::normalize(glm::cross(u, w));
      // One sign per circle: the first clearly non-zero component positive.
      const double lead = std::abs(m.x) > 1e-9 ? m.x : (std::abs(m.y) > 1e-9 ? m.y : m.z);
      if (lead < 0) m = -m;
      // Angles measured from the circle's highest point, so that arcs of the
      // upper hemisphere never wrap (|theta| <= pi / 2).
      const glm::dvec3 top = glm::normalize(glm::dvec3(0, 0, 1) - m.z * m);
      const glm::dvec3 side = glm::cross(m, top);
      const double tu = std::atan2(glm::dot(u, side), glm::dot(u, top));
      const double tw = std::atan2(glm::dot(w, side), glm::dot(w, top));
      edges.push_back({u, w, m, std::min(tu, tw), std::max(tu, tw), t});
    }
  }
  // Group by circle: the normals, rounded to 1e-7, are the key. Edges of one
  // circle differ by rounding (1e-16) only; a rounding boundary falls between
  // two of them with probability ~1e-9 per edge.
  std::map<std::array<int64_t, 3>, std::vector<size_t>> circles;
  for (size_t i = 0; i < edges.size(); ++i) {
    const glm::dvec3& m = edges[i].circle;
    circles[{std::llround(m.x * 1e7), std::llround(m.y * 1e7), std::llround(m.z * 1e7)}].push_back(
        i);
  }
  std::vector<std::vector<Neighbour>> out(tris.size());
  for (auto& [key, group] : circles) {
    (void)key;
    // Sweep by start angle: an edge overlaps the ones that start before it ends.
    std::sort(group.begin(), group.end(),
              [&](size_t a, size_t b) { return edges[a].lo < edges[b].lo; });
    for (size_t x = 0; x < group.size(); ++x) {
      const EdgeOnCircle& ei = edges[group[x]];
      for (size_t y = x + 1; y < group.size() && edges[group[y]].lo < ei.hi - 1e-12; ++y) {
        const EdgeOnCircle& ej = edges[group[y]];
        if (ei.tri == ej.tri) continue;
        // The key only says "nearly the same circle": two circles crossing
        // at a shared vertex at a tiny angle can share it. Truly shared
        // edges have each endpoint on the other's circle.
        auto onCircle = [](const glm::dvec3& v, const glm::dvec3& m) {
          return std::abs(glm::dot(v, m)) < 1e-12;
        };
        if (!onCircle(ei.u, ej.circle) || !onCircle(ei.w, ej.circle) ||
            !onCircle(ej.u, ei.circle) || !onCircle(ej.w, ei.circle))
          continue;
        const double overlap = std::min(ei.hi, ej.hi) - ej.lo;
        if (overlap <= 1e-12) continue;
        out[ei.tri].push_back({ej.tri, overlap});
        out[ej.tri].push_back({ei.tri, overlap});
      }
    }
  }
  return out;
}

}  // namespace hemirad
