// Turns a vtkPolyData into the engine's SceneDescription: one patch per
// polygon or strip, materials from cell arrays. Private to HemiRad::Filters.
#ifndef HemiRadSceneBuilder_h
#define HemiRadSceneBuilder_h

#include <string>
#include <vector>

#include "hemirad/scene.h"
#include "vtkType.h"

class vtkPolyData;

namespace hemirad {
namespace adapter {

struct MaterialArrays {
  std::string reflectance = "Reflectance";
  std::string emission = "Emission";
  std::string surfaceId = "SurfaceId";
  double defaultReflectance = 0.5;
};

struct BuiltScene {
  SceneDescription description;
  std::vector<vtkIdType> patchCell;  ///< input cell of each patch, in output order
  vtkIdType droppedCells = 0;        ///< vertex and line cells
  vtkIdType vertexCells = 0;         ///< of droppedCells: vertex and polyvertex cells
  vtkIdType lineCells = 0;           ///< of droppedCells: line and polyline cells
  bool hasSurfaceIds = false;
};

/// Throws hemirad::InputError with a message naming the array, cell and value.
BuiltScene buildScene(vtkPolyData* input, const MaterialArrays& names);

/// "Ignored 13 vertex cells and 3 line cells: ..." (empty when none was).
std::string ignoredCellsMessage(vtkIdType vertexCells, vtkIdType lineCells);

/// What a solve needs in memory, in bytes, estimated conservatively from the
/// scene before anything big is built:
/// - scene: 116 B per triangle (the engine's triangle data), 160 B per
///   triangle for Embree (its copies of vertices and indices and a
///   high-quality BVH with spatial splits), the description (24 B per
///   point, 16 B per triangle) and 400 B per patch (patch record, materials,
///   output arrays);
/// - solver: 310 B per patch (per-batch and result state);
/// - hemispheres (every strategy but Uniform): 400 B per leaf (spherical
///   triangle, its sampler, allocation and stratification data) for at most
///   4^(MaxLevel+1) leaves per patch that can shoot (area > 0 and emission
///   or reflectance > 0), capped at the sampler's leaf limit
///   (HemisphereOptions::maxLeaves); the *Dynamic strategies also log 8 B per
///   ray of an iteration (at most Rays / Batches).
/// Regular subdivision reaches the leaf bound; adaptive usually stays below.
struct MemoryEstimate {
  double scene = 0.0, solver = 0.0, hemispheres = 0.0;
  uint64_t leafBound = 0;  ///< leaves counted in `hemispheres`
  double total() const { return scene + solver + hemispheres; }
};
struct MemoryPlan {
  bool hemispheres = false;  ///< the strategy subdivides
  bool dynamic = false;      ///< the strategy logs each iteration's rays
  int maxLevel = 0;
  uint64_t raysPerBatch = 0;
};
MemoryEstimate estimateMemory(const SceneDescription& scene, const MemoryPlan& plan);

}  // namespace adapter
}  // namespace hemirad

#endif
