// Small inputs shared by the VTK layer's tests.
#pragma once

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

namespace hemirad::test {

/// Two unit squares facing each other (z = 0 up, z = 1 down), the first emitting.
inline vtkSmartPointer<vtkPolyData> facingSquares(double reflectance0, double reflectance1) {
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  const double corners[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (const double z : {0.0, 1.0})
    for (const auto& xy : corners) pts->InsertNextPoint(xy[0], xy[1], z);
  pd->SetPoints(pts);
  vtkNew<vtkCellArray> polys;
  const vtkIdType up[4] = {0, 1, 2, 3}, down[4] = {4, 7, 6, 5};
  polys->InsertNextCell(4, up);
  polys->InsertNextCell(4, down);
  pd->SetPolys(polys);
  vtkNew<vtkDoubleArray> rho, emission;
  rho->SetName("Reflectance");
  rho->InsertNextValue(reflectance0);
  rho->InsertNextValue(reflectance1);
  emission->SetName("Emission");
  emission->InsertNextValue(1.0);
  emission->InsertNextValue(0.0);
  pd->GetCellData()->AddArray(rho);
  pd->GetCellData()->AddArray(emission);
  return pd;
}

}  // namespace hemirad::test
