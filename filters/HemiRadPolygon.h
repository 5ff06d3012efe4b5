// Triangulation of one polygon cell: ear clipping in the polygon's plane,
// correct for weakly simple polygons (a hole joined to the outline by a
// bridge edge drawn twice, zero-width spikes and slits, repeated and
// collinear vertices), whose triangles then cover the polygon exactly once:
// their areas sum to its shoelace area. A private header of HemiRad::Filters,
// exported for its tests.
#ifndef HemiRadPolygon_h
#define HemiRadPolygon_h

#include <array>
#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "HemiRadFiltersModule.h"

namespace hemirad {
namespace adapter {

class HEMIRADFILTERS_EXPORT PolygonTriangulator {
 public:
  using Triangle = std::array<uint32_t, 3>;

  /// The triangles of the polygon with corners p[0..n-1], as corner indices,
  /// each turning like the polygon's Newell normal (valid until the next
  /// call). A polygon whose corners all lie on a line (zero area) gets its
  /// fan, of zero-area triangles; one of zero area otherwise (a tree of
  /// zero-width slits) gets none. Throws hemirad::InputError naming `cell`
  /// when two of the polygon's edges cross (a bowtie), or when no ear can be
  /// cut (it loops the wrong way round somewhere).
  const std::vector<Triangle>& triangulate(const glm::dvec3* p, uint32_t n, int64_t cell);

 private:
  bool project(const glm::dvec3* p, uint32_t n, double noArea, glm::dvec3 fallback);
  void checkCrossings(int64_t cell);
  void quad(const glm::dvec3* p, int64_t cell);
  void clipEars(int64_t cell);
  bool isEar(uint32_t a, uint32_t b, uint32_t c) const;
  bool edgeMeetsInterior(uint32_t a, uint32_t b, uint32_t c, uint32_t e) const;
  void remove(uint32_t v);

  std::vector<glm::dvec2> q_;  ///< corners projected on the polygon's plane
  std::vector<uint32_t> prev_, next_;
  std::vector<uint32_t> order_;  ///< edges by their lowest x (crossing search)
  std::vector<Triangle> out_;
  uint32_t alive_ = 0;
};

}  // namespace adapter
}  // namespace hemirad

#endif
