#include "HemiRadPolygon.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <string>

#include "hemirad/scene.h"

namespace hemirad {
namespace adapter {
namespace {

// Corners closer to a line than this fraction of the edges that meet there
// are taken as collinear (sin of the angle at most 1e-12: a thousand times
// the rounding of the cross product of two differences of doubles).
constexpr double kCollinear = 1e-12;
// A polygon whose fan's absolute area, or whose signed (Newell) area, is below
// this fraction of its extent squared has no area, or a signed area of zero.
constexpr double kNoArea = 1e-12;

// A true Newell normal (sum over edges of the cross products about the first
// corner): twice the vector area, right for concave polygons.
glm::dvec3 newellNormal(const glm::dvec3* p, uint32_t n) {
  glm::dvec3 sum(0.0);
  for (uint32_t i = 0; i < n; ++i) sum += glm::cross(p[i] - p[0], p[(i + 1) % n] - p[0]);
  return sum;
}

double cross2(glm::dvec2 u, glm::dvec2 v) { return u.x * v.y - u.y * v.x; }

// +1 when c is to the left of the line from a to b, -1 to its right, 0 on it
// (within kCollinear; also when a == b or a == c).
int side(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  const double s = cross2(b - a, c - a);
  const double tol = kCollinear * glm::length(b - a) * glm::length(c - a);
  return s > tol ? 1 : (s < -tol ? -1 : 0);
}

std::string cellName(int64_t cell) { return "cell " + std::to_string(cell); }

[[noreturn]] void throwCrossing(int64_t cell, uint32_t n, uint32_t i, uint32_t j) {
  auto edge = [n](uint32_t e) { return std::to_string(e) + "-" + std::to_string((e + 1) % n); };
  throw InputError(cellName(cell) + " is a self-intersecting polygon: its edge between corners " +
                   edge(std::min(i, j)) + " crosses its edge " + edge(std::max(i, j)) +
                   " (corners in the cell's point order; a bowtie?), so it has no area of its "
                   "own; split it into simple polygons");
}

}  // namespace

const std::vector<PolygonTriangulator::Triangle>& PolygonTriangulator::triangulate(
    const glm::dvec3* p, uint32_t n, int64_t cell) {
  out_.clear();
  if (n < 3) return out_;
  if (n == 3) {
    out_.push_back({0, 1, 2});
    return out_;
  }
  // No area (all corners on a line or a point), or a non-finite corner: the
  // fan, for the scene to drop (zero area) or to refuse (non-finite).
  double extent = 0.0, fan = 0.0;
  glm::dvec3 widest(0.0);  // the fan's largest cross product
  for (uint32_t i = 1; i + 1 < n; ++i) {
    const glm::dvec3 cr = glm::cross(p[i] - p[0], p[i + 1] - p[0]);
    fan += glm::length(cr);
    if (glm::length(cr) > glm::length(widest)) widest = cr;
  }
  for (uint32_t i = 1; i < n; ++i) extent = std::max(extent, glm::length(p[i] - p[0]));
  if (!(fan > kNoArea * extent * extent)) {
    for (uint32_t k = 1; k + 1 < n; ++k) out_.push_back({0, k, k + 1});
    return out_;
  }
  if (project(p, n, kNoArea * extent * extent, widest) && n == 4) {
    quad(p, cell);
    return out_;
  }
  checkCrossings(cell);
  clipEars(cell);
  return out_;
}

// The corners in the plane of the Newell normal, by dropping its largest
// axis (coordinates stay exact), turning counter-clockwise. Where the
// polygon's signed area is zero (below `noArea`: a bowtie, or a zero-width
// tree of slits) the plane is that of `fallback` (the orientation does not
// matter: such a polygon is refused, or has no area), and the result is false.
bool PolygonTriangulator::project(const glm::dvec3* p, uint32_t n, double noArea,
                                  glm::dvec3 fallback) {
  const glm::dvec3 newell = newellNormal(p, n);
  const bool flat = glm::length(newell) > noArea;
  const glm::dvec3 nrm = flat ? newell : fallback;
  const glm::dvec3 a = glm::abs(nrm);
  const int k = a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
  int u = (k + 1) % 3, v = (k + 2) % 3;
  if (nrm[k] < 0.0) std::swap(u, v);
  q_.resize(n);
  for (uint32_t i = 0; i < n; ++i) q_[i] = {p[i][u], p[i][v]};
  return flat;
}

// Throws when two edges cross (each one's ends strictly on either side of
// the other): weakly simple polygons' edges only touch or overlap. A sweep
// along x: each edge against those whose x-range starts within its own.
void PolygonTriangulator::checkCrossings(int64_t cell) {
  const uint32_t n = static_cast<uint32_t>(q_.size());
  auto lo = [&](uint32_t e) { return std::min(q_[e].x, q_[(e + 1) % n].x); };
  auto hi = [&](uint32_t e) { return std::max(q_[e].x, q_[(e + 1) % n].x); };
  order_.resize(n);
  for (uint32_t e = 0; e < n; ++e) order_[e] = e;
  std::sort(order_.begin(), order_.end(), [&](uint32_t i, uint32_t j) { return lo(i) < lo(j); });
  for (uint32_t s = 0; s < n; ++s) {
    const uint32_t i = order_[s];
    const glm::dvec2 a = q_[i], b = q_[(i + 1) % n];
    for (uint32_t t = s + 1; t < n && lo(order_[t]) <= hi(i); ++t) {
      const uint32_t j = order_[t];
      const glm::dvec2 c = q_[j], d = q_[(j + 1) % n];
      if (side(a, b, c) * side(a, b, d) < 0 && side(c, d, a) * side(c, d, b) < 0)
        throwCrossing(cell, n, i, j);
    }
  }
}

// A quad keeps its split along the diagonal whose two triangles agree with
// the normal (the only valid one for a concave quad), the shorter one when
// both do (a non-planar quad); when neither does (a corner on a diagonal, a
// repeated corner), the one with no triangle turning against the normal; a
// quad whose splits both have one is a bowtie.
void PolygonTriangulator::quad(const glm::dvec3* p, int64_t cell) {
  const glm::dvec3 nrm = newellNormal(p, 4);
  auto turn = [&](int a, int b, int c) {
    return glm::dot(glm::cross(p[b] - p[a], p[c] - p[a]), nrm);
  };
  auto against = [&](int a, int b, int c) {
    return turn(a, b, c) <
           -kCollinear * glm::length(p[b] - p[a]) * glm::length(p[c] - p[a]) * glm::length(nrm);
  };
  const bool d02 = turn(0, 1, 2) > 0.0 && turn(0, 2, 3) > 0.0;
  const bool d13 = turn(1, 2, 3) > 0.0 && turn(1, 3, 0) > 0.0;
  bool use02 = d02 && (!d13 || glm::length(p[2] - p[0]) <= glm::length(p[3] - p[1]));
  if (!d02 && !d13) {
    const bool bad02 = against(0, 1, 2) || against(0, 2, 3);
    const bool bad13 = against(1, 2, 3) || against(1, 3, 0);
    if (bad02 && bad13) {
      checkCrossings(cell);  // names the crossing edges
      throw InputError(cellName(cell) +
                       " is a self-intersecting quad (a bowtie): both its diagonals split it "
                       "into triangles turning opposite ways; split it into simple polygons");
    }
    use02 = !bad02;
  }
  if (use02 || !d13) {
    out_.push_back({0, 1, 2});
    out_.push_back({0, 2, 3});
  } else {
    out_.push_back({1, 2, 3});
    out_.push_back({1, 3, 0});
  }
}

void PolygonTriangulator::remove(uint32_t v) {
  next_[prev_[v]] = next_[v];
  prev_[next_[v]] = prev_[v];
  --alive_;
}

// Ear clipping: a corner whose neighbours are collinear with it (a repeated
// corner, a straight corner, the tip of a zero-width spike) is dropped
// without a triangle; a convex corner whose triangle is an ear (isEar) is cut
// off. Every cut removes its triangle's signed area from the rest and lowers
// the winding number of what is left by 1 inside it, so the triangles cover
// each point as often as the polygon winds around it (once, for a weakly
// simple polygon), and their areas sum to the shoelace area.
void PolygonTriangulator::clipEars(int64_t cell) {
  const uint32_t n = static_cast<uint32_t>(q_.size());
  prev_.resize(n);
  next_.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    prev_[i] = (i + n - 1) % n;
    next_[i] = (i + 1) % n;
  }
  alive_ = n;
  uint32_t v = 0, tried = 0;
  while (alive_ > 3 && tried < alive_) {
    const uint32_t a = prev_[v], c = next_[v];
    const int turn = side(q_[a], q_[v], q_[c]);
    if (turn == 0 || (turn > 0 && isEar(a, v, c))) {
      if (turn > 0) out_.push_back({a, v, c});
      remove(v);
      v = c;
      tried = 0;
    } else {
      v = c;
      ++tried;
    }
  }
  const int last = alive_ == 3 ? side(q_[prev_[v]], q_[v], q_[next_[v]]) : -1;
  if (last > 0) out_.push_back({prev_[v], v, next_[v]});
  if (last < 0)
    throw InputError(cellName(cell) + " could not be triangulated: " + std::to_string(alive_) +
                     " of its " + std::to_string(n) +
                     " corners are left with no ear to cut, so it overlaps itself or turns "
                     "against its own normal (a loop the wrong way round); split it into simple "
                     "polygons");
}

// An ear: no edge of what is left enters the triangle (but its own two, (a,
// b) and (b, c)), and what is left winds around it, so it lies inside. The
// second test matters where edges overlap: a triangle against a zero-width
// spike or a bridge edge drawn twice meets no edge, yet can lie outside.
bool PolygonTriangulator::isEar(uint32_t a, uint32_t b, uint32_t c) const {
  const glm::dvec2 x = (q_[a] + q_[b] + q_[c]) / 3.0;
  int winding = 0;  // of what is left around the triangle's centroid
  for (uint32_t e = a;;) {
    const uint32_t f = next_[e];
    if (e != a && e != b && edgeMeetsInterior(a, b, c, e)) return false;
    const glm::dvec2 p = q_[e], r = q_[f];
    if (p.y <= x.y && r.y > x.y && cross2(r - p, x - p) > 0.0) ++winding;
    if (p.y > x.y && r.y <= x.y && cross2(r - p, x - p) < 0.0) --winding;
    e = f;
    if (e == a) break;
  }
  return winding > 0;
}

// Whether edge e (from corner e to its successor) meets the open interior of
// the counter-clockwise triangle a, b, c: not when a side of the triangle or
// the edge's own line separates them (touching allowed).
bool PolygonTriangulator::edgeMeetsInterior(uint32_t a, uint32_t b, uint32_t c, uint32_t e) const {
  const glm::dvec2 p = q_[e], r = q_[next_[e]];
  const glm::dvec2 t[3] = {q_[a], q_[b], q_[c]};
  if (std::max(p.x, r.x) <= std::min({t[0].x, t[1].x, t[2].x}) ||
      std::min(p.x, r.x) >= std::max({t[0].x, t[1].x, t[2].x}) ||
      std::max(p.y, r.y) <= std::min({t[0].y, t[1].y, t[2].y}) ||
      std::min(p.y, r.y) >= std::max({t[0].y, t[1].y, t[2].y}))
    return false;
  for (int k = 0; k < 3; ++k)
    if (side(t[k], t[(k + 1) % 3], p) <= 0 && side(t[k], t[(k + 1) % 3], r) <= 0) return false;
  if (p == r) return true;  // a point strictly inside
  const int s0 = side(p, r, t[0]), s1 = side(p, r, t[1]), s2 = side(p, r, t[2]);
  return !((s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0));
}

}  // namespace adapter
}  // namespace hemirad
