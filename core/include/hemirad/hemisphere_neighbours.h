// Edge neighbours among the leaves of a subdivided hemisphere, across levels
// and across the four initial triangles: the "heavy organisation" the paper
// (section 3.1) says neighbour-based subdivision needs in 3D.
#pragma once

#include <cstdint>
#include <vector>

#include "hemirad/spherical_triangle.h"

namespace hemirad {

struct Neighbour {
  uint32_t leaf;
  double overlap;  ///< length (radians) of the shared part of the edges
};

/// For every triangle, the triangles sharing part of an edge with it. Two
/// edges are shared when they lie on the same great circle and their arcs
/// overlap over a positive length; a coarse triangle thus neighbours every
/// finer triangle along its edge. Edges on the horizon (both ends at z = 0)
/// have no neighbour. Edges are grouped by great circle and swept by angle
/// along it: O(E log E) for E edges, plus the overlapping pairs.
std::vector<std::vector<Neighbour>> findEdgeNeighbours(const std::vector<SphericalTriangle>& tris);

}  // namespace hemirad
