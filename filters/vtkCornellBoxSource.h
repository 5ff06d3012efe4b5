/**
 * @class vtkCornellBoxSource
 * @brief The Cornell box (Cornell Program of Computer Graphics data), in metres.
 *
 * Five walls (the ceiling with a hole where the light is), the light, and
 * the short and tall blocks (five faces each), as quadrilaterals; every face
 * is subdivided Resolution x Resolution. Normals face into the room for the
 * walls, the light faces down, the blocks face outwards. Cell arrays:
 * `Reflectance` (RGB: white 0.725 0.71 0.68, red 0.63 0.065 0.05 on the left
 * wall at x = 0.55 m, green 0.14 0.45 0.091 on the right wall at x = 0),
 * `Emission` (RGB W/m^2: LightEmission on the light, 0 elsewhere) and
 * `SurfaceId` (one per original face). The camera of the data set is at
 * (0.278, 0.273, -0.800) looking along +z.
 */
#ifndef vtkCornellBoxSource_h
#define vtkCornellBoxSource_h

#include "HemiRadFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

class HEMIRADFILTERS_EXPORT vtkCornellBoxSource : public vtkPolyDataAlgorithm {
 public:
  static vtkCornellBoxSource* New();
  vtkTypeMacro(vtkCornellBoxSource, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Subdivisions along each edge of every face (>= 1).
  vtkSetClampMacro(Resolution, int, 1, 1024);
  vtkGetMacro(Resolution, int);
  ///@}

  ///@{
  /// Emitted exitance of the light, RGB W/m^2.
  vtkSetVector3Macro(LightEmission, double);
  vtkGetVector3Macro(LightEmission, double);
  ///@}

  vtkCornellBoxSource(const vtkCornellBoxSource&) = delete;
  void operator=(const vtkCornellBoxSource&) = delete;

 protected:
  vtkCornellBoxSource();
  ~vtkCornellBoxSource() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

 private:
  int Resolution{8};
  // Radiance (17, 12, 4) W/(m^2 sr), the usual RGB stand-in for the
  // measured spectrum, times pi.
  double LightEmission[3]{53.407, 37.699, 12.566};
};

#endif
