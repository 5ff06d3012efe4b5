// A k-d tree over patch centroids with subtree counts, answering "how many
// centroids lie inside a triangular pyramid (apex o, edges along three unit
// directions)" for the GlobalDensity criterion without visiting every patch.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

namespace hemirad {

class CentroidTree {
 public:
  /// Builds over the given points (O(N log^2 N)); `ids` are reported back
  /// for exclusion (e.g. the querying patch itself).
  CentroidTree(std::vector<glm::dvec3> points, std::vector<uint32_t> ids);

  /// Number of points p != excluded id with (p - apex) inside the infinite
  /// pyramid (the excluded point must lie outside it, as a patch's own
  /// centroid does for the pyramids of its hemisphere; it is only skipped
  /// when tested one by one)
  /// spanned by a, b, c (counter-clockwise seen from outside: the
  /// inside is where (p - apex) . (a x b), (b x c), (c x a) are all >= 0).
  /// A subtree whose box is inside all three half-spaces adds its count in
  /// O(1), one outside any is skipped: the cost is O(log N) plus the nodes
  /// the three bounding planes cut, about O(N^(2/3)) in the worst case and
  /// far less for the narrow pyramids of a subdivided hemisphere.
  uint32_t countInPyramid(const glm::dvec3& apex, const glm::dvec3& a, const glm::dvec3& b,
                          const glm::dvec3& c, uint32_t excludedId) const;

  size_t size() const { return points_.size(); }

 private:
  struct Node {
    glm::dvec3 lo, hi;
    uint32_t begin, end;  // range in points_
    int32_t left = -1, right = -1;
  };
  int32_t build(uint32_t begin, uint32_t end, int depth);
  uint32_t count(int32_t node, const glm::dvec3& apex, const glm::dvec3 (&normals)[3],
                 uint32_t excludedId) const;

  std::vector<glm::dvec3> points_;
  std::vector<uint32_t> ids_;
  std::vector<Node> nodes_;
};

}  // namespace hemirad
