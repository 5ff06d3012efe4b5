#include "HemiRadGlyphs.h"

#include <algorithm>
#include <glm/geometric.hpp>
#include <map>
#include <numeric>

#include "hemirad/hemisphere_sampler.h"
#include "hemirad/sampling.h"
#include "hemirad/scene.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkIdTypeArray.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkTypeInt64Array.h"

namespace hemirad {
namespace adapter {
namespace {
constexpr int kSmoothLevel = 3;  // glyph triangles are at least this fine

void tessellate(const SphericalTriangle& t, int levels, std::vector<SphericalTriangle>& out) {
  if (levels <= 0) return out.push_back(t);
  for (const auto& c : t.children()) tessellate(c, levels - 1, out);
}
}  // namespace

namespace {

// The patches to draw: the requested cells, or the GlyphCount most complex
// patches; only this process's in a parallel run. `warning` names requested
// cells that have no subdivided hemisphere.
std::vector<uint32_t> chooseGlyphPatches(const Scene& scene, const HemisphereSampler& sampler,
                                         const std::vector<vtkIdType>& patchCell,
                                         const GlyphRequest& request, std::string& warning) {
  std::vector<uint32_t> chosen;
  if (!request.cellIds.empty()) {
    std::map<vtkIdType, uint32_t> patchOf;
    for (uint32_t p = 0; p < patchCell.size(); ++p) patchOf[patchCell[p]] = p;
    std::vector<vtkIdType> unknown;
    for (vtkIdType id : request.cellIds) {
      auto it = patchOf.find(id);
      if (it == patchOf.end() || sampler.hemisphere(it->second).leaves.empty())
        unknown.push_back(id);
      else if (std::find(chosen.begin(), chosen.end(), it->second) == chosen.end())
        chosen.push_back(it->second);
    }
    if (!unknown.empty())
      warning = std::to_string(unknown.size()) +
                " of GlyphPatchIds (first: " + std::to_string(unknown.front()) +
                ") are not polygons with a subdivided hemisphere; they get no glyph";
  } else {
    std::vector<uint32_t> order(scene.patchCount());
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
      return sampler.complexity(a) > sampler.complexity(b);
    });
    for (uint32_t p : order)
      if (static_cast<int>(chosen.size()) < request.count && sampler.complexity(p) > 0)
        chosen.push_back(p);
  }
  if (!request.owned.empty())
    chosen.erase(
        std::remove_if(chosen.begin(), chosen.end(), [&](uint32_t p) { return !request.owned[p]; }),
        chosen.end());
  return chosen;
}

/// The glyph polydata under construction: points, triangles, cell arrays.
struct GlyphArrays {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkIdTypeArray> patchId;
  vtkNew<vtkIntArray> level;
  vtkNew<vtkDoubleArray> density, rays, solid, projected;
  vtkNew<vtkTypeInt64Array> surface;
  GlyphArrays() {
    points->SetDataTypeToDouble();
    patchId->SetName("PatchId");
    level->SetName("Level");
    density->SetName("Density");
    rays->SetName("Rays");
    solid->SetName("SolidAngle");
    projected->SetName("ProjectedSolidAngle");
    surface->SetName("VisibleSurfaceId");
  }
};

// Patch p's hemisphere, each leaf tessellated to kSmoothLevel, on a sphere of
// GlyphScale x sqrt(area) about the patch centroid.
void drawHemisphere(const Scene& scene, const HemisphereSampler& sampler, uint32_t p,
                    vtkIdType cell, double scale, GlyphArrays& g) {
  const Patch& P = scene.patch(p);
  const Frame frame(P.normal);
  const glm::dvec3 centre = P.centroid + scene.center();
  const double radius = scale * std::sqrt(P.area);
  const auto& leaves = sampler.hemisphere(p).leaves;
  const auto& total = sampler.totalLeafRays(p);
  std::vector<SphericalTriangle> pieces;
  for (size_t k = 0; k < leaves.size(); ++k) {
    const HemisphereRegion& leaf = leaves[k];
    pieces.clear();
    tessellate(leaf.triangle, std::max(0, kSmoothLevel - leaf.level), pieces);
    for (const auto& t : pieces) {
      vtkIdType ids[3];
      const glm::dvec3 v[3] = {t.a, t.b, t.c};
      for (int i = 0; i < 3; ++i) {
        const glm::dvec3 x = centre + radius * frame.toWorld(v[i]);
        ids[i] = g.points->InsertNextPoint(x.x, x.y, x.z);
      }
      g.polys->InsertNextCell(3, ids);
      g.patchId->InsertNextValue(cell);
      g.level->InsertNextValue(leaf.level);
      g.density->InsertNextValue(leaf.density);
      g.rays->InsertNextValue(k < total.size() ? total[k] : 0.0);
      g.solid->InsertNextValue(leaf.solidAngle);
      g.projected->InsertNextValue(leaf.projected);
      g.surface->InsertNextValue(leaf.visibleSurface == kSkySurface ? -1 : leaf.visibleSurface);
    }
  }
}

}  // namespace

std::string buildGlyphs(const Scene& scene, const HemisphereSampler& sampler,
                        const std::vector<vtkIdType>& patchCell, const GlyphRequest& request,
                        vtkPolyData* out) {
  std::string warning;
  GlyphArrays g;
  for (uint32_t p : chooseGlyphPatches(scene, sampler, patchCell, request, warning))
    drawHemisphere(scene, sampler, p, patchCell[p], request.scale, g);
  out->SetPoints(g.points);
  out->SetPolys(g.polys);
  vtkCellData* cd = out->GetCellData();
  for (vtkDataArray* a : std::initializer_list<vtkDataArray*>{g.patchId, g.level, g.density, g.rays,
                                                              g.solid, g.projected, g.surface})
    cd->AddArray(a);
  cd->SetActiveScalars("Density");
  return warning;
}

}  // namespace adapter
}  // namespace hemirad
