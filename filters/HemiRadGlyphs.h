// Hemisphere glyphs for output port 1 of vtkHemisphereRadiosity. Private to
// HemiRad::Filters.
#ifndef HemiRadGlyphs_h
#define HemiRadGlyphs_h

#include <string>
#include <vector>

#include "vtkType.h"

class vtkPolyData;

namespace hemirad {
class HemisphereSampler;
class Scene;

namespace adapter {

struct GlyphRequest {
  std::vector<vtkIdType> cellIds;  ///< input cell ids; empty: the `count` most complex patches
  int count = 4;
  double scale = 0.5;  ///< radius = scale * sqrt(patch area)
  /// Per patch: drawn by this process (a parallel run draws each selected
  /// patch on the process that shoots from it). Empty: every patch.
  std::vector<char> owned;
};

/// Fills `out` with the leaves of the selected patches' hemispheres, each
/// leaf tessellated to at least level 3 so the glyph looks round, placed on
/// the patch centroid in its frame. Cell data: PatchId (input cell), Level,
/// Density, Rays (expected rays over the solve), SolidAngle,
/// ProjectedSolidAngle, VisibleSurfaceId (-1: sky or not probed). Returns the
/// warning for requested ids that are not patches (empty: none).
std::string buildGlyphs(const Scene& scene, const HemisphereSampler& sampler,
                        const std::vector<vtkIdType>& patchCell, const GlyphRequest& request,
                        vtkPolyData* out);

}  // namespace adapter
}  // namespace hemirad

#endif
