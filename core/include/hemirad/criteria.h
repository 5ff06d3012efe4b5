// The visual-complexity criteria of the paper, each deciding how a patch's
// hemisphere is subdivided and how its leaves share the rays. Probe rays
// start at the patch centroid (Scene::probeOrigin) towards the vertices of
// the spherical triangles; a probe seen by several triangles is traced once.
#pragma once

#include <memory>

#include "hemirad/hemisphere_sampler.h"

namespace hemirad {

enum class Subdivision {
  Regular,  ///< every triangle down to maxLevel; rays in proportion to the score
  Adaptive  ///< only triangles that meet the criterion; equal rays per leaf
};

struct CriterionOptions {
  Subdivision subdivision = Subdivision::Adaptive;
  int maxLevel = 3;  ///< 0: the four initial triangles only
  /// LocalDensity, adaptive: split a triangle whose mean density exceeds this.
  double densityThreshold = 1.0;
};

/// Section 2.2: the local density of a direction is the number of distinct
/// patches the probe ray crosses (every hit, not only the first); a
/// triangle's density is the mean over its three vertices.
std::unique_ptr<Criterion> makeLocalDensityCriterion(const CriterionOptions& options);

/// Section 3.2: split a triangle while its three vertex probes see different
/// first-hit surfaces (SurfaceId; the sky is a surface of its own), down to
/// maxLevel; equal rays per leaf. Its density is the number of distinct
/// surfaces at its vertices.
std::unique_ptr<Criterion> makeVisibleSurfaceCriterion(const CriterionOptions& options);

}  // namespace hemirad
