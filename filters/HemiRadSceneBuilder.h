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
  bool hasSurfaceIds = false;
};

/// Throws hemirad::InputError with a message naming the array, cell and value.
BuiltScene buildScene(vtkPolyData* input, const MaterialArrays& names);

}  // namespace adapter
}  // namespace hemirad

#endif
