#include "hemirad/centroid_tree.h"

#include <algorithm>
#include <glm/geometric.hpp>
#include <numeric>

namespace hemirad {
namespace {
constexpr uint32_t kLeafSize = 8;
}

CentroidTree::CentroidTree(std::vector<glm::dvec3> points, std::vector<uint32_t> ids)
    : points_(std::move(points)), ids_(std::move(ids)) {
  if (!points_.empty()) build(0, static_cast<uint32_t>(points_.size()), 0);
}

int32_t CentroidTree::build(uint32_t begin, uint32_t end, int depth) {
  Node node;
  node.begin = begin;
  node.end = end;
  node.lo = node.hi = points_[begin];
  for (uint32_t i = begin; i < end; ++i) {
    node.lo = glm::min(node.lo, points_[i]);
    node.hi = glm::max(node.hi, points_[i]);
  }
  const auto index = static_cast<int32_t>(nodes_.size());
  nodes_.push_back(node);
  if (end - begin <= kLeafSize) return index;
  // Split at the median of the longest axis (ties broken by id: deterministic).
  const glm::dvec3 extent = node.hi - node.lo;
  const int axis =
      extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
  std::vector<uint32_t> order(end - begin);
  std::iota(order.begin(), order.end(), begin);
  const uint32_t mid = (end - begin) / 2;
  std::nth_element(order.begin(), order.begin() + mid, order.end(), [&](uint32_t x, uint32_t y) {
    return points_[x][axis] != points_[y][axis] ? points_[x][axis] < points_[y][axis]
                                                : ids_[x] < ids_[y];
  });
  std::vector<glm::dvec3> p(order.size());
  std::vector<uint32_t> id(order.size());
  for (size_t k = 0; k < order.size(); ++k) {
    p[k] = points_[order[k]];
    id[k] = ids_[order[k]];
  }
  std::copy(p.begin(), p.end(), points_.begin() + begin);
  std::copy(id.begin(), id.end(), ids_.begin() + begin);
  (void)depth;
  const int32_t left = build(begin, begin + mid, depth + 1);
  const int32_t right = build(begin + mid, end, depth + 1);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

uint32_t CentroidTree::countInPyramid(const glm::dvec3& apex, const glm::dvec3& a,
                                      const glm::dvec3& b, const glm::dvec3& c,
                                      uint32_t excludedId) const {
  if (nodes_.empty()) return 0;
  const glm::dvec3 normals[3] = {glm::cross(a, b), glm::cross(b, c), glm::cross(c, a)};
  return count(0, apex, normals, excludedId);
}

uint32_t CentroidTree::count(int32_t index, const glm::dvec3& apex, const glm::dvec3 (&normals)[3],
                             uint32_t excludedId) const {
  const Node& node = nodes_[index];
  bool inside = true;
  for (const auto& n : normals) {
    // Extremes of n . (x - apex) over the box.
    const glm::dvec3 lo = node.lo - apex, hi = node.hi - apex;
    double mn = 0.0, mx = 0.0;
    for (int k = 0; k < 3; ++k) {
      mn += n[k] * (n[k] >= 0 ? lo[k] : hi[k]);
      mx += n[k] * (n[k] >= 0 ? hi[k] : lo[k]);
    }
    if (mx < 0.0) return 0;
    inside = inside && mn >= 0.0;
  }
  // A box wholly inside holds no excluded point: the querying patch's own
  // centroid lies just behind the apex, outside every pyramid of its
  // hemisphere (those have n . d >= 0).
  if (inside) return node.end - node.begin;
  if (node.left < 0) {
    uint32_t n = 0;
    for (uint32_t i = node.begin; i < node.end; ++i) {
      if (ids_[i] == excludedId) continue;
      const glm::dvec3 d = points_[i] - apex;
      n += glm::dot(d, normals[0]) >= 0.0 && glm::dot(d, normals[1]) >= 0.0 &&
           glm::dot(d, normals[2]) >= 0.0;
    }
    return n;
  }
  return count(node.left, apex, normals, excludedId) + count(node.right, apex, normals, excludedId);
}

}  // namespace hemirad
