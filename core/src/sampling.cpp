#include "hemirad/sampling.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <stdexcept>
#include <string>

namespace hemirad {

Frame::Frame(const glm::dvec3& unitNormal) : n(unitNormal) {
  const double sign = std::copysign(1.0, n.z);
  const double a = -1.0 / (sign + n.z);
  const double c = n.x * n.y * a;
  t = glm::dvec3(1.0 + sign * n.x * n.x * a, sign * c, -sign * n.x);
  b = glm::dvec3(c, sign + n.y * n.y * a, -n.y);
}

glm::dvec3 Frame::toLocal(const glm::dvec3& w) const {
  return {glm::dot(w, t), glm::dot(w, b), glm::dot(w, n)};
}

Frame turnedFrame(const Frame& f, const glm::dvec3& n) {
  const double c = glm::dot(f.n, n);
  if (c <= -1.0 + 1e-12) return Frame(n);
  const glm::dvec3 k = glm::cross(f.n, n);  // |k| = sin(angle)
  auto turn = [&](const glm::dvec3& v) {
    return v * c + glm::cross(k, v) + k * (glm::dot(k, v) / (1.0 + c));
  };
  Frame out(n);
  out.t = glm::normalize(turn(f.t));
  out.b = glm::cross(n, out.t);
  return out;
}

glm::dvec3 sampleCosineHemisphere(double u1, double u2) {
  // Concentric map of [0,1)^2 to the unit disk.
  const double a = 2.0 * u1 - 1.0;
  const double b = 2.0 * u2 - 1.0;
  double r = 0.0;
  double phi = 0.0;
  if (a != 0.0 || b != 0.0) {
    if (std::abs(a) > std::abs(b)) {
      r = a;
      phi = (kPi / 4.0) * (b / a);
    } else {
      r = b;
      phi = (kPi / 2.0) - (kPi / 4.0) * (a / b);
    }
  }
  const double x = r * std::cos(phi);
  const double y = r * std::sin(phi);
  const double z = std::sqrt(std::max(0.0, 1.0 - x * x - y * y));
  return {x, y, z};
}

double cosineHemispherePdf(const glm::dvec3& localDir) {
  return localDir.z > 0.0 ? localDir.z / kPi : 0.0;
}

glm::dvec2 invertCosineHemisphere(const glm::dvec3& d) {
  // Project to the disk, then invert the concentric map.
  const double r = std::sqrt(d.x * d.x + d.y * d.y);
  if (r == 0.0) return {0.5, 0.5};
  double phi = std::atan2(d.y, d.x);       // (-pi, pi]
  if (phi < -kPi / 4.0) phi += 2.0 * kPi;  // [-pi/4, 7pi/4)
  double a, b;
  if (phi < kPi / 4.0) {  // right wedge: r = a > 0
    a = r;
    b = phi * a / (kPi / 4.0);
  } else if (phi < 3.0 * kPi / 4.0) {  // top wedge: r = b > 0
    b = r;
    a = -(phi - kPi / 2.0) * b / (kPi / 4.0);
  } else if (phi < 5.0 * kPi / 4.0) {  // left wedge: r = a < 0, phi - pi in [-pi/4, pi/4)
    a = -r;
    b = (phi - kPi) * a / (kPi / 4.0);
  } else {  // bottom wedge: r = b < 0
    b = -r;
    a = -(phi - 3.0 * kPi / 2.0) * b / (kPi / 4.0);
  }
  return {(a + 1.0) / 2.0, (b + 1.0) / 2.0};
}

glm::dvec3 sampleTriangleBarycentric(double u1, double u2) {
  const double s = std::sqrt(u1);
  return {1.0 - s, s * (1.0 - u2), s * u2};
}

namespace {

// The weights times 2^-e, where 2^(e-1) <= max w < 2^e: they lie in [0, 1),
// so their sum cannot overflow and total/sum cannot either, however small or
// large the weights are (subnormal powers, say). A power of two scales without
// rounding, so weights in the normal range give the very counts they gave
// unscaled.
std::vector<double> inUnitRange(const std::vector<double>& weights) {
  double largest = 0.0;
  for (size_t i = 0; i < weights.size(); ++i) {
    if (!std::isfinite(weights[i]))
      throw std::invalid_argument("systematicCounts: weight " + std::to_string(i) + " is " +
                                  std::to_string(weights[i]));
    largest = std::max(largest, weights[i]);
  }
  int e = 0;
  std::frexp(largest, &e);
  std::vector<double> scaled(weights.size());
  for (size_t i = 0; i < weights.size(); ++i) scaled[i] = std::ldexp(weights[i], -e);
  return scaled;
}

}  // namespace

std::vector<uint64_t> systematicCounts(const std::vector<double>& rawWeights, uint64_t total,
                                       double offset) {
  const std::vector<double> weights = inUnitRange(rawWeights);
  std::vector<uint64_t> counts(weights.size(), 0);
  double sum = 0.0;
  size_t last = weights.size();
  for (size_t i = 0; i < weights.size(); ++i) {
    if (weights[i] > 0.0) {
      sum += weights[i];
      last = i;
    }
  }
  if (total == 0 || last == weights.size()) return counts;
  // Item k sits at (k + offset) in units of sum/total; the items at or below a
  // cumulative weight c number ceil(c * total / sum - offset). The last
  // positive weight takes every remaining item (its cumulative is `sum` up to
  // rounding), so the total is exact.
  const double scale = static_cast<double>(total) / sum;
  double cumulative = 0.0;
  uint64_t before = 0;
  for (size_t i = 0; i <= last; ++i) {
    if (!(weights[i] > 0.0)) continue;
    cumulative += weights[i];
    uint64_t upto = total;
    if (i != last) {
      const double x = std::ceil(cumulative * scale - offset);
      upto = x <= 0.0 ? 0 : std::min<uint64_t>(total, static_cast<uint64_t>(x));
      upto = std::max(upto, before);
    }
    counts[i] = upto - before;
    before = upto;
  }
  return counts;
}

}  // namespace hemirad
