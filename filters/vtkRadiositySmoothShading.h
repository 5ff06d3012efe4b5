/**
 * @class   vtkRadiositySmoothShading
 * @brief   Point data for smooth (interpolated) display of a radiosity result.
 *
 * Input: a vtkPolyData with cell arrays Radiosity (and RadiosityColor) and
 * SurfaceId, as vtkHemisphereRadiosity outputs it. Output: the same cells, in
 * the same order, with the same cell data, and point data Radiosity and
 * RadiosityColor: at each point, the patches that meet there are grouped
 * (two patches are in one group when they share an edge at the point, have
 * the same SurfaceId and normals at most CreaseAngle degrees apart; groups
 * follow such edges around the point), and each group gets its own copy of
 * the point holding the area-weighted mean of its patches' values
 * (RadiosityColor: the mean of the bytes, rounded). So values interpolate
 * within a surface and never across a surface boundary or a crease. A point
 * with one group keeps its id; the others' copies are appended. The point
 * array OriginalPointIds gives every output point's input id; the input's
 * point data is copied to the copies. Vertex and line cells keep their
 * points; they take no part. Without a Radiosity cell array the output is
 * the input.
 *
 * vtkHemisphereRadiosity applies it to port 0 (SmoothShading, CreaseAngle);
 * the command line applies it to a result gathered from MPI pieces.
 */
#ifndef vtkRadiositySmoothShading_h
#define vtkRadiositySmoothShading_h

#include "HemiRadFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

class HEMIRADFILTERS_EXPORT vtkRadiositySmoothShading : public vtkPolyDataAlgorithm {
 public:
  static vtkRadiositySmoothShading* New();
  vtkTypeMacro(vtkRadiositySmoothShading, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Patches whose normals differ by more than this (degrees, 0..180,
  /// default 30) do not share their points' values.
  vtkSetClampMacro(CreaseAngle, double, 0.0, 180.0);
  vtkGetMacro(CreaseAngle, double);
  ///@}

  /// The work of RequestData: `output` becomes `input` with split points
  /// and the smooth point data (`output` may not be `input`).
  static void Smooth(vtkPolyData* input, double creaseAngle, vtkPolyData* output);

  vtkRadiositySmoothShading(const vtkRadiositySmoothShading&) = delete;
  void operator=(const vtkRadiositySmoothShading&) = delete;

 protected:
  vtkRadiositySmoothShading() = default;
  ~vtkRadiositySmoothShading() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

 private:
  double CreaseAngle = 30.0;
};

#endif
