#include "hemirad/spherical_triangle.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "hemirad/sampling.h"

namespace hemirad {
namespace {

double angleBetween(const glm::dvec3& u, const glm::dvec3& v) {
  return std::atan2(glm::length(glm::cross(u, v)), glm::dot(u, v));
}

// The component of v orthogonal to the unit vector a, normalised.
glm::dvec3 tangentTowards(const glm::dvec3& a, const glm::dvec3& v) {
  return glm::normalize(v - glm::dot(v, a) * a);
}

// Largest dot(axis, d) over a spherical triangle, for many axes: per edge
// (u, v) the unit normal n of its great circle and the two tangent planes
// that bound the arc, computed once. For a unit axis the circle's highest
// point along it is p = (axis - (axis.n) n) / sqrt(1 - (axis.n)^2), at height
// sqrt(1 - (axis.n)^2); it lies on the arc when it is on the inner side of
// u and of v, i.e. (u x p).n >= 0 and (p x v).n >= 0, which are
// axis.(n x u) >= 0 and axis.(v x n) >= 0 (the n-component drops out).
// Otherwise the edge's highest point is an end.
class Extent {
 public:
  explicit Extent(const SphericalTriangle& t) : t_(t) {
    const glm::dvec3 v[3] = {t.a, t.b, t.c};
    for (int e = 0; e < 3; ++e) {
      const glm::dvec3& p = v[e];
      const glm::dvec3& q = v[(e + 1) % 3];
      const glm::dvec3 m = glm::cross(p, q);
      const double len = glm::length(m);
      arc_[e] = len >= 1e-300;
      if (!arc_[e]) continue;
      n_[e] = m / len;
      fromStart_[e] = glm::cross(n_[e], p);
      toEnd_[e] = glm::cross(q, n_[e]);
    }
  }
  double max(const glm::dvec3& axis) const {
    if (t_.contains(axis)) return 1.0;
    double best = std::max({glm::dot(t_.a, axis), glm::dot(t_.b, axis), glm::dot(t_.c, axis)});
    for (int e = 0; e < 3; ++e) {
      if (!arc_[e] || glm::dot(axis, fromStart_[e]) < 0.0 || glm::dot(axis, toEnd_[e]) < 0.0)
        continue;
      const double s = glm::dot(axis, n_[e]);
      best = std::max(best, std::sqrt(std::max(0.0, 1.0 - s * s)));
    }
    // A bound, so a rounding below the true extent must not cut a sliver.
    return std::min(1.0, best + 1e-12);
  }

 private:
  const SphericalTriangle& t_;
  glm::dvec3 n_[3], fromStart_[3], toEnd_[3];
  bool arc_[3];
};

// theta_pq (g_pq . z), one edge's term of Lambert's formula (twice it).
double lambertTerm(const glm::dvec3& p, const glm::dvec3& q) {
  const glm::dvec3 g = glm::cross(p, q);
  const double len = glm::length(g);
  return len < 1e-300 ? 0.0 : angleBetween(p, q) * (g.z / len);
}

const glm::dvec3& vertex(const SphericalTriangle& t, int i) {
  return i % 3 == 0 ? t.a : i % 3 == 1 ? t.b : t.c;
}

// Where the meridian (half-plane from the pole) of x meets the great circle
// of unit normal g: y = (z x x) x g towards x's azimuth, unnormalised; linear
// in x, |g.z| c for a point c of the circle. y's squared horizontal radius
// over x's is g.z^2 / |y|^2; |y|^2 - g.z^2 = (g . x) (g . x - 2 g.z x.z).
glm::dvec3 crossingOf(const glm::dvec3& x, const glm::dvec3& g) {
  const double gz = std::abs(g.z);
  return {gz * x.x, gz * x.y, (g.z < 0.0 ? 1.0 : -1.0) * (g.x * x.x + g.y * x.y)};
}

// The root in [lo, hi] of an increasing function, from the guess x: Halley
// steps (cubic convergence) inside the bracket, else bisection. Done when a
// step is below 1e-5 of the distance to the nearer of end0, end1 (the error
// is then ~1e-15 of it, also where f is quadratic at an end), or the
// bracket below 1e-15 of end1 - end0.
template <class Eval>
double solveIncreasing(const Eval& eval, double x, double lo, double hi, double end0, double end1) {
  const double floor = 1e-15 * (end1 - end0);
  if (!(x >= lo && x <= hi)) x = 0.5 * (lo + hi);  // also a NaN guess
  for (int it = 0; it < 100; ++it) {
    const auto [f, d1, d2] = eval(x);  // f(x) - target, f', f''
    if (f == 0.0) return x;
    (f < 0.0 ? lo : hi) = x;
    const double den = 2.0 * d1 * d1 - f * d2;
    const double next = den > 0.0 ? x - 2.0 * f * d1 / den : lo - 1.0;
    if (next >= lo && next <= hi) {
      const double tol = std::max(1e-5 * std::min(next - end0, end1 - next), floor);
      if (std::abs(next - x) <= tol) return next;
      x = next;
    } else {
      x = 0.5 * (lo + hi);
      if (hi - lo <= floor) return x;
    }
  }
  return x;
}

// Starting guess on a piece of the fan, v in [0, 1] with the mass `before`
// before it and `after` after it, for the density taken quadratic with the
// exact end values a, b and mass (linear from 0 at a flat triangle's corner;
// the quadratic term follows the disk's rim under horizon triangles): its
// cubic CDF solved to ~1e-3, as good as the model.
double pieceGuess(double before, double after, double a, double b) {
  const double m = before + after;
  if (!(m > 0.0)) return 0.0;
  if (after < before) return 1.0 - pieceGuess(after, before, b, a);
  // From the nearer end: the linear density's inverse, then one Halley step.
  const double c = 6.0 * (m - 0.5 * (a + b)), u = before / m;
  const double den = a + std::sqrt(a * a + (b * b - a * a) * u);
  const double v = den > 0.0 ? u * (a + b) / den : u;
  const double f = v * (a + v * (0.5 * (b - a + c) - c * v / 3.0)) - before;
  const double d1 = a + (b - a) * v + c * v * (1.0 - v), d2 = (b - a) + c * (1.0 - 2.0 * v);
  const double h = 2.0 * d1 * d1 - f * d2;
  return h > 0.0 ? std::clamp(v - 2.0 * f * d1 / h, 0.0, 1.0) : v;
}

}  // namespace

double SphericalTriangle::solidAngle() const {
  const double det = std::abs(glm::dot(a, glm::cross(b, c)));
  const double den = 1.0 + glm::dot(a, b) + glm::dot(b, c) + glm::dot(c, a);
  return 2.0 * std::atan2(det, den);
}

double SphericalTriangle::projectedSolidAngle() const {
  // Lambert: Int cos dOmega = (1/2) sum_e theta_e (n . g_e); with the
  // vertices counter-clockwise from outside, g_e = normalize(v_i x v_i+1).
  const glm::dvec3 v[3] = {a, b, c};
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) sum += lambertTerm(v[i], v[(i + 1) % 3]);
  return std::max(0.0, 0.5 * sum);
}

bool SphericalTriangle::contains(const glm::dvec3& d) const {
  // Inside: on the inner side of the three great circles; a tiny negative
  // tolerance keeps directions on a shared edge inside both triangles.
  const double eps = -1e-12;
  return glm::dot(d, glm::cross(a, b)) >= eps && glm::dot(d, glm::cross(b, c)) >= eps &&
         glm::dot(d, glm::cross(c, a)) >= eps;
}

double SphericalTriangle::maxCosine() const { return Extent(*this).max(glm::dvec3(0, 0, 1)); }

glm::dvec3 SphericalTriangle::sampleUniform(double u1, double u2) const {
  return TriangleSampler(*this).sampleUniform(u1, u2);
}

TriangleSampler::TriangleSampler(const SphericalTriangle& t)
    : t_(t),
      towardsC_(tangentTowards(t.a, t.c)),
      area_(t.solidAngle()),
      alpha_(angleBetween(tangentTowards(t.a, t.b), towardsC_)),
      cosAlpha_(std::cos(alpha_)),
      sinAlpha_(std::sin(alpha_)),
      cosAB_(glm::dot(t.a, t.b)) {
  setUpFan();
}

glm::dvec3 TriangleSampler::sampleUniform(double u1, double u2) const {
  // Arvo 1995. alpha is the internal angle at a; the sub-triangle (a, b, c')
  // of area u1 * Omega fixes c' on the arc a-c, then z along b-c' gives
  // uniform area.
  const double areaHat = u1 * area_;
  const double s = std::sin(areaHat - alpha_), t = std::cos(areaHat - alpha_);
  const double u = t - cosAlpha_;
  const double v = s + sinAlpha_ * cosAB_;
  double q = ((v * t - u * s) * cosAlpha_ - v) / ((v * s + u * t) * sinAlpha_);
  q = std::clamp(q, -1.0, 1.0);
  const glm::dvec3 cHat = q * t_.a + std::sqrt(std::max(0.0, 1.0 - q * q)) * towardsC_;
  const double z = 1.0 - u2 * (1.0 - glm::dot(cHat, t_.b));
  const glm::dvec3 dir =
      z * t_.b + std::sqrt(std::max(0.0, 1.0 - z * z)) * tangentTowards(t_.b, cHat);
  return glm::normalize(dir);
}

// The meridian fan. In Malley's picture (the triangle projected on the unit
// disk, where cos / Phi is uniform) great circles are ellipses about the
// centre, meridians rays from it, and the sector from the centre to an arc
// has area |g.z| theta / 2, linear in its length (Lambert's term). Along a
// ray the area is r dr dphi: r^2 is uniform between the ray's crossings.
// The ray, by the area before it: closed-form when the pole is inside
// (rays from the centre, the three edges' sectors), else a Halley solve.
TriangleSampler::FanEdge TriangleSampler::fanEdge(const glm::dvec3& from, const glm::dvec3& to) {
  // From to - from (exact for nearby points): tiny edges keep their precision.
  const glm::dvec3 d = to - from, tangent = glm::normalize(d - glm::dot(d, from) * from);
  const double length = std::atan2(glm::length(glm::cross(from, d)), glm::dot(from, to));
  return {tangent, length, 0.5 * std::abs(glm::cross(from, tangent).z)};
}

void TriangleSampler::setUpFan() {
  // g.z > 0: far edges (the pole on their inner side), < 0: near ones.
  double gz[3];
  int far = 0, near = 0;
  for (int e = 0; e < 3; ++e) {
    const glm::dvec3 g = glm::cross(vertex(t_, e), vertex(t_, e + 1) - vertex(t_, e));
    gz[e] = glm::length(g) > 0.0 ? g.z / glm::length(g) : 0.0;
    far += gz[e] > 0.0;
    near += gz[e] < 0.0;
  }
  poleInside_ = near == 0;
  if (!(std::max({t_.a.z, t_.b.z, t_.c.z}) > 0.0)) return;  // on the horizon: Phi = 0
  if (poleInside_) {
    for (int e = 0; e < 3; ++e) fan_[e] = fanEdge(vertex(t_, e), vertex(t_, e + 1));
    for (const FanEdge& f : fan_) fanPhi_ += f.rate * f.length;
    return;
  }
  if (far == 0) return;  // Phi <= 0
  // Pole outside: p -> q, alone on its side, spans the azimuths; the other
  // side is p -> r -> q (meridian edges span none).
  while (far == 1 ? !(gz[first_] > 0.0) : !(gz[first_] < 0.0)) ++first_;
  const glm::dvec3 &p = vertex(t_, first_), &q = vertex(t_, first_ + 1),
                   &r = vertex(t_, first_ + 2);
  fan_[0] = fanEdge(p, q), fan_[1] = fanEdge(p, r), fan_[2] = fanEdge(q, r);
  spanBack_ = fanEdge(q, p).tangent;
  spanIsFar_ = gz[first_] > 0.0;
  // The kink (r's meridian on p -> q), Phi and dPhi/dtheta there; a piece
  // under 1e-9 of p -> q (a meridian edge) is dropped: ill-conditioned.
  const double length = fan_[0].length, sign = spanIsFar_ ? 1.0 : -1.0;
  const glm::dvec3 g = glm::cross(p, fan_[0].tangent), y = crossingOf(r, g);
  kink_ = std::clamp(std::atan2(glm::dot(y, fan_[0].tangent), glm::dot(y, p)), 0.0, length);
  kink_ = kink_ < 1e-9 * length ? 0.0 : kink_ > (1.0 - 1e-9) * length ? length : kink_;
  kinkPhi_ = sign * (fan_[0].rate * kink_ - fan_[1].rate * fan_[1].length);
  fanPhi_ = kinkPhi_ + sign * (fan_[0].rate * (length - kink_) - fan_[2].rate * fan_[2].length);
  const double gr = glm::dot(g, r);
  kinkSlope_ = fan_[0].rate * std::abs(gr * (gr - 2.0 * g.z * r.z)) / (g.z * g.z);
}

// The ray at arc length theta on p -> q, from the corner p (before the kink)
// or q (after): x - corner formed directly (cos - 1 = -sin^2 / (1 + cos)),
// so the crossing's offset from |g.z| corner and g . x stay exact near it.
TriangleSampler::Ray TriangleSampler::ray(double theta, bool fromQ) const {
  const glm::dvec3& corner = vertex(t_, first_ + (fromQ ? 1 : 0));
  const glm::dvec3& along = fromQ ? spanBack_ : fan_[0].tangent;
  const double phi = fromQ ? fan_[0].length - theta : theta;
  const double sn = std::sin(phi), cs = std::cos(phi);
  const glm::dvec3 d = (-sn * sn / (1.0 + cs)) * corner + sn * along, dx = cs * along - sn * corner;
  const glm::dvec3 g = glm::cross(corner, fan_[fromQ ? 2 : 1].tangent);
  return {corner + d, fromQ ? -dx : dx, g, crossingOf(d, g), glm::dot(g, d), phi};
}

// F(theta) - target, F the Phi before the ray: the spanning edge's sector
// minus (if it is the near side: from) the other side's; after the kink
// target - (Phi - F), the same sums from q, so neither cancels at its corner.
// F' is the ray's (r_far^2 - r_near^2) / 2 times dphi/dtheta = 2 rate / r_x^2.
TriangleSampler::Residual TriangleSampler::sideResidual(double theta, double target,
                                                        bool fromQ) const {
  const Ray r = ray(theta, fromQ);
  const glm::dvec3& corner = vertex(t_, first_ + (fromQ ? 1 : 0));
  const FanEdge& e = fan_[fromQ ? 2 : 1];
  const double gz = std::abs(r.g.z);
  const double angle =
      std::clamp(std::atan2(glm::dot(r.dy, e.tangent), gz + glm::dot(r.dy, corner)), 0.0, e.length);
  const double side = fan_[0].rate * r.phi - e.rate * angle;
  const double mass = spanIsFar_ ? side : -side;
  const double f = fromQ ? target - mass : mass - target;
  const glm::dvec3 y = gz * corner + r.dy;
  const double n2 = glm::dot(y, y);
  if (!(n2 > 0.0)) return {f, 0.0, 0.0};
  // F' = rate |h| / n2, h = gx (gx - 2 g.z x.z); F'' by the quotient rule.
  const glm::dvec3 &x = r.x, &dx = r.dx, &g = r.g;
  const double m = r.gx - 2.0 * g.z * x.z, h = r.gx * m, w = r.gx - g.z * x.z;
  const double dgx = glm::dot(g, dx), dh = dgx * m + r.gx * (dgx - 2.0 * g.z * dx.z);
  const double dn2 = 2.0 * g.z * g.z * (x.x * dx.x + x.y * dx.y) + 2.0 * w * (dgx - g.z * dx.z);
  const double rate = h < 0.0 ? -fan_[0].rate : fan_[0].rate;
  return {f, rate * h / n2, rate * (dh * n2 - h * dn2) / (n2 * n2)};
}

double TriangleSampler::sideAngle(double u1) const {
  // The Phi before and after the ray, u1 in increasing azimuth: from p when
  // p -> q is the far side, from q when it is the near one.
  const double length = fan_[0].length, u = std::clamp(u1, 0.0, 1.0);
  double target = u * fanPhi_, rest = (1.0 - u) * fanPhi_;
  if (!spanIsFar_) std::swap(target, rest);
  if (!(target > 0.0)) return 0.0;
  if (!(rest > 0.0)) return length;
  // The piece before or after the kink: dPhi/dtheta is 0 at p and q (but
  // for a dropped meridian edge), kinkSlope_ at the kink.
  const bool before = target < kinkPhi_;
  if (before ? !(kink_ > 0.0) : !(kink_ < length)) return before ? 0.0 : length;
  const double lo = before ? 0.0 : kink_, hi = before ? kink_ : length,
               slope = kinkSlope_ * (hi - lo);
  const double v = before ? pieceGuess(target, kinkPhi_ - target, 0.0, slope)
                          : pieceGuess(fanPhi_ - kinkPhi_ - rest, rest, slope, 0.0);
  auto eval = [&](double theta) { return sideResidual(theta, before ? target : rest, !before); };
  return solveIncreasing(eval, lo + v * (hi - lo), lo, hi, 0.0, length);
}

glm::dvec3 TriangleSampler::poleFan(double u1, double u2) const {
  // The edge whose sector holds u1 Phi, then the arc length in it.
  const double target = u1 * fanPhi_;
  int e = -1;
  double start = 0.0, sum = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double w = fan_[k].rate * fan_[k].length;
    if (w > 0.0 && (e < 0 || sum <= target)) e = k, start = sum;
    sum += w;
  }
  const FanEdge& f = fan_[e];
  const double theta = f.length * std::clamp((target - start) / (f.rate * f.length), 0.0, 1.0);
  const glm::dvec3 x = std::cos(theta) * vertex(t_, e) + std::sin(theta) * f.tangent;
  // r^2 = u2 r_x^2, so z^2 = (1 - u2) + u2 x.z^2.
  const double s = std::sqrt(std::clamp(u2, 0.0, 1.0));
  const double z = std::sqrt(std::max(0.0, (1.0 - s * s) + s * s * x.z * x.z));
  return glm::normalize(glm::dvec3(s * x.x, s * x.y, z));
}

glm::dvec3 TriangleSampler::sideFan(double u1, double u2) const {
  const double theta = sideAngle(u1);
  const bool fromQ = afterKink(theta);
  const Ray r = ray(theta, fromQ);
  glm::dvec3 y = crossingOf(r.x, r.g);
  double n2 = glm::dot(y, y);
  const double rx2 = r.x.x * r.x.x + r.x.y * r.x.y;
  if (!(n2 > 0.0) || !(rx2 > 0.0)) return r.x;
  // gap = r_far^2 - r_near^2 = z_near^2 - z_far^2. Off the other edge (an
  // ill-conditioned crossing of a near-meridian edge): its nearer end.
  double gap = rx2 * std::abs(r.gx * (r.gx - 2.0 * r.g.z * r.x.z)) / n2;
  const glm::dvec3 &corner = vertex(t_, first_ + (fromQ ? 1 : 0)), &end = vertex(t_, first_ + 2);
  const double off = 1e-9 * std::sqrt(n2);  // well beyond rounding
  const bool early = glm::dot(y, fan_[fromQ ? 2 : 1].tangent) < -off;
  if (early || glm::dot(y, glm::cross(r.g, end)) > off) {
    y = early ? corner : end, n2 = 1.0;
    gap = std::abs(rx2 - y.x * y.x - y.y * y.y);
  }
  // r^2 uniform from the near to the far crossing (x or y), from the nearer
  // end so that it does not cancel (z = 0 stays 0 at a horizon edge).
  const double ry2 = (y.x * y.x + y.y * y.y) / n2, zy2 = y.z * y.z / n2, zx2 = r.x.z * r.x.z;
  const double v = std::clamp(u2, 0.0, 1.0), w = v <= 0.5 ? v : v - 1.0;
  const bool xIsEnd = spanIsFar_ == (v > 0.5);
  const double r2 = (xIsEnd ? rx2 : ry2) + w * gap, z2 = (xIsEnd ? zx2 : zy2) - w * gap;
  const double s = std::sqrt(std::max(0.0, r2) / rx2);
  return glm::normalize(glm::dvec3(s * r.x.x, s * r.x.y, std::sqrt(std::max(0.0, z2))));
}

glm::dvec3 TriangleSampler::sampleCosine(double u1, double u2) const {
  if (!(fanPhi_ > 0.0)) return t_.centroidDirection();
  return poleInside_ ? poleFan(u1, u2) : sideFan(u1, u2);
}

std::array<SphericalTriangle, 4> SphericalTriangle::children() const {
  const glm::dvec3 ab = glm::normalize(a + b), bc = glm::normalize(b + c),
                   ca = glm::normalize(c + a);
  return {SphericalTriangle{a, ab, ca}, SphericalTriangle{ab, b, bc}, SphericalTriangle{ca, bc, c},
          SphericalTriangle{ab, bc, ca}};
}

glm::dvec3 SphericalTriangle::centroidDirection() const { return glm::normalize(a + b + c); }

std::array<SphericalTriangle, 4> initialHemisphere() {
  const glm::dvec3 pole(0, 0, 1);
  const glm::dvec3 e[4] = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  return {SphericalTriangle{pole, e[0], e[1]}, SphericalTriangle{pole, e[1], e[2]},
          SphericalTriangle{pole, e[2], e[3]}, SphericalTriangle{pole, e[3], e[0]}};
}

}  // namespace hemirad
