// Turns a vtkPolyData into the engine's SceneDescription: one patch per
// polygon or strip, materials from cell arrays. A private header of
// HemiRad::Filters, exported for the bench programs that read .vtp scenes.
#ifndef HemiRadSceneBuilder_h
#define HemiRadSceneBuilder_h

#include <string>
#include <vector>

#include "HemiRadFiltersModule.h"
#include "hemirad/scene.h"
#include "hemirad/settings.h"
#include "vtkType.h"

class vtkPolyData;

namespace hemirad {
namespace adapter {

/// The names of the material cell arrays (empty: none) and the reflectance
/// without one; defaults from the settings table.
struct MaterialArrays {
  std::string reflectance = settingSpec(Setting::ReflectanceArrayName).defaultText;
  std::string emission = settingSpec(Setting::EmissionArrayName).defaultText;
  /// Grey-body mode (hemirad/grey_body.h): temperatures (K) and emissivities
  /// instead of emission and reflectance.
  std::string temperature = settingSpec(Setting::TemperatureArrayName).defaultText;
  std::string emissivity = settingSpec(Setting::EmissivityArrayName).defaultText;
  std::string surfaceId = settingSpec(Setting::SurfaceIdArrayName).defaultText;
  double defaultReflectance = settingDefault<double>(Setting::DefaultReflectance);
};

struct BuiltScene {
  SceneDescription description;
  std::vector<vtkIdType> patchCell;  ///< input cell of each patch, in output order
  vtkIdType droppedCells = 0;        ///< vertex and line cells
  vtkIdType vertexCells = 0;         ///< of droppedCells: vertex and polyvertex cells
  vtkIdType lineCells = 0;           ///< of droppedCells: line and polyline cells
  bool hasSurfaceIds = false;
  /// Materials from Temperature and Emissivity (Emission = eps sigma T^4,
  /// Reflectance = 1 - eps).
  bool greyBody = false;
  /// One line each: material arrays given as point data, float32 points far
  /// from the origin.
  std::vector<std::string> warnings;
};

/// Throws hemirad::InputError with a message naming the array, cell and value.
HEMIRADFILTERS_EXPORT BuiltScene buildScene(vtkPolyData* input, const MaterialArrays& names);

/// "Ignored 13 vertex cells and 3 line cells: ..." (empty when none was).
HEMIRADFILTERS_EXPORT std::string ignoredCellsMessage(vtkIdType vertexCells, vtkIdType lineCells);

}  // namespace adapter
}  // namespace hemirad

#endif
