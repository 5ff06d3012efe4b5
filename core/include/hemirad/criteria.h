// The visual-complexity criteria of the paper, each deciding how a patch's
// hemisphere is subdivided and how its leaves share the rays. Probe rays
// start at the patch centroid (Scene::probeOrigin) towards the vertices of
// the spherical triangles; a probe seen by several triangles is traced once.
#pragma once

#include <memory>

#include "hemirad/hemisphere_sampler.h"
#include "hemirad/settings.h"
#include "hemirad/strategy.h"

namespace hemirad {

/// Values are the Subdivision setting's choices (settings.h).
enum class Subdivision {
  Regular = 0,  ///< every triangle down to maxLevel; rays in proportion to the score
  Adaptive = 1  ///< only triangles that meet the criterion; equal rays per leaf
};

struct CriterionOptions {
  Subdivision subdivision = settingDefault<Subdivision>(Setting::Subdivision);
  int maxLevel = settingDefault<int>(Setting::MaxLevel);  ///< 0: the four initial triangles only
  /// LocalDensity, adaptive: split a triangle whose mean density exceeds this.
  double densityThreshold = settingDefault<double>(Setting::DensityThreshold);
};

/// Section 2.2: the local density of a direction is the number of distinct
/// patches the probe ray crosses (every hit, not only the first); a
/// triangle's density is the mean over its three vertices. Adaptive: equal
/// rays per leaf, but a leaf whose probes crossed nothing (sky) keeps only
/// the UniformFraction share.
std::unique_ptr<Criterion> makeLocalDensityCriterion(const CriterionOptions& options);

/// Section 2.3: the global density of a spherical triangle is the number of
/// patches inside its pyramid: patches whose centroid c satisfies
/// c - o = l1 a + l2 b + l3 c with l >= 0 (o the probe origin, a, b, c the
/// triangle's vertex directions in world space). Counted with a k-d tree of
/// centroids (CentroidTree); no rays are traced. Regular: rays in proportion
/// to the count; adaptive: split where the count exceeds DensityThreshold.
std::unique_ptr<Criterion> makeGlobalDensityCriterion(const CriterionOptions& options);

/// Section 3.2: split a triangle while its three vertex probes see different
/// first-hit surfaces (SurfaceId; the sky is a surface of its own), down to
/// maxLevel; equal rays per leaf, except that a leaf whose three probes all
/// escaped keeps only the UniformFraction share (rays into the sky inform no
/// estimate). Its density is the number of distinct surfaces at its
/// vertices (0 for sky only).
std::unique_ptr<Criterion> makeVisibleSurfaceCriterion(const CriterionOptions& options);

/// Section 3.1 in 3D: a probe ray to the centre of every zone (spherical
/// triangle); a zone whose visible surface differs from that of an edge
/// neighbour (findEdgeNeighbours: across levels and across the four initial
/// triangles) is split, level by level, down to maxLevel; equal rays per
/// leaf. Its density is the number of distinct surfaces among the leaf and
/// its neighbours (0 when all of them are the sky, which then keeps only the
/// UniformFraction share).
std::unique_ptr<Criterion> makeVisibleSurfaceNeighboursCriterion(const CriterionOptions& options);

/// Auto: HemiRad's own choice, per patch. A pilot of five probe rays (the
/// pole and the centres of the four initial triangles) decides whether
/// subdividing can repay its cost: when the patches they reach differ in
/// area by 16x or more (a pilot that mostly escapes is measured not to
/// repay it, criteria.cpp). Otherwise the patch keeps plain cosine sampling with no
/// further probes, so a closed scene of like patches costs Uniform plus five
/// rays a patch (in such scenes the benchmarks, bench/RESULTS.md, find no
/// allocation that beats cosine sampling by more than it costs). A
/// subdivided patch is split as by VisibleSurface, and its rays are spread by
/// importance: the ray density, relative to cosine sampling, of a leaf is
/// the mean of 1 / sqrt(A) over the patches its vertex probes meet (0 for
/// the sky and back faces). For the area-weighted relative error of the
/// radiosity the best density towards patch j is proportional to
/// 1 / (B_j sqrt(A_j)) (derived in criteria.cpp); B is unknown before the
/// solve.
std::unique_ptr<Criterion> makeAutoCriterion(const CriterionOptions& options);

}  // namespace hemirad
