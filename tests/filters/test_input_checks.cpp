// What the filter says about inputs it cannot use as given: material arrays
// that are no cell arrays (a name of the user's own: an error listing the
// cell arrays; the default name on point data: a warning), and float32
// points far enough from the origin that their rounding distorts the cells
// (a warning, never for ordinary meshes).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "filter_run.h"
#include "scenes.h"
#include "vtkCellData.h"
#include "vtkCornellBoxSource.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

namespace {

using hemirad::test::FilterRun;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The facing squares with their material arrays moved to the points.
vtkSmartPointer<vtkPolyData> pointMaterials() {
  auto pd = hemirad::test::facingSquares(0.3, 0.3);
  for (const char* name : {"Emission", "Reflectance"}) {
    pd->GetCellData()->RemoveArray(name);
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    for (int i = 0; i < 8; ++i) a->InsertNextValue(i < 4 ? 1.0 : 0.3);
    pd->GetPointData()->AddArray(a);
  }
  return pd;
}

std::vector<std::string> matching(const std::vector<std::string>& messages, const char* part) {
  std::vector<std::string> found;
  for (const auto& m : messages)
    if (contains(m, part)) found.push_back(m);
  return found;
}

// A box of side `size` with `n` x `n` quads a face, its corner at `corner`,
// normals inward, the floor emitting; points of the given precision.
vtkSmartPointer<vtkPolyData> box(double size, int n, const double corner[3], bool single) {
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  single ? pts->SetDataTypeToFloat() : pts->SetDataTypeToDouble();
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkDoubleArray> e;
  e->SetName("Emission");
  for (int axis = 0; axis < 3; ++axis)
    for (const int high : {0, 1})
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          vtkIdType ids[4];
          const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
          for (int k = 0; k < 4; ++k) {
            double p[3];
            p[axis] = corner[axis] + high * size;
            p[(axis + 1) % 3] = corner[(axis + 1) % 3] + size * (i + di[k]) / n;
            p[(axis + 2) % 3] = corner[(axis + 2) % 3] + size * (j + dj[k]) / n;
            ids[high ? 3 - k : k] = pts->InsertNextPoint(p);
          }
          polys->InsertNextCell(4, ids);
          e->InsertNextValue(axis == 2 && !high ? 1.0 : 0.0);
        }
  pd->SetPoints(pts);
  pd->SetPolys(polys);
  pd->GetCellData()->AddArray(e);
  return pd;
}

std::vector<std::string> floatWarnings(vtkPolyData* pd) {
  FilterRun run(pd);
  run.filter->SetRays(20000);
  EXPECT_EQ(run.update(), 1) << run.messages.all(run.messages.errors);
  return matching(run.messages.warnings, "float32");
}

}  // namespace

TEST(InputChecks, DefaultMaterialArraysOnThePointsAreAWarning) {
  FilterRun run(pointMaterials());
  ASSERT_EQ(run.update(), 1) << run.messages.all(run.messages.errors);
  const auto emission = matching(run.messages.warnings, "'Emission' is a point array");
  const auto reflectance = matching(run.messages.warnings, "'Reflectance' is a point array");
  ASSERT_EQ(emission.size(), 1u) << run.messages.all(run.messages.warnings);
  ASSERT_EQ(reflectance.size(), 1u) << run.messages.all(run.messages.warnings);
  EXPECT_TRUE(contains(emission[0], "not a cell array, so it is not used (no patch emits)") &&
              contains(emission[0], "Point Data to Cell Data"))
      << emission[0];
  EXPECT_TRUE(contains(reflectance[0], "every patch reflects DefaultReflectance, 0.5"))
      << reflectance[0];
  vtkDataArray* rho = run.output()->GetCellData()->GetArray("Reflectance");
  EXPECT_EQ(rho->GetComponent(0, 0), 0.5);  // the default, not the points' 0.3
}

TEST(InputChecks, AbsentDefaultMaterialArraysAreNoMessage) {
  auto pd = hemirad::test::facingSquares(0.3, 0.3);
  pd->GetCellData()->RemoveArray("Reflectance");
  FilterRun run(pd);
  ASSERT_EQ(run.update(), 1) << run.messages.all(run.messages.errors);
  EXPECT_TRUE(run.messages.warnings.empty()) << run.messages.all(run.messages.warnings);
}

TEST(InputChecks, ANameNoCellArrayHasIsAnErrorListingTheCellArrays) {
  using Setter = void (vtkHemisphereRadiosity::*)(const char*);
  const std::vector<std::pair<const char*, Setter>> properties = {
      {"ReflectanceArrayName", &vtkHemisphereRadiosity::SetReflectanceArrayName},
      {"EmissionArrayName", &vtkHemisphereRadiosity::SetEmissionArrayName},
      {"TemperatureArrayName", &vtkHemisphereRadiosity::SetTemperatureArrayName},
      {"EmissivityArrayName", &vtkHemisphereRadiosity::SetEmissivityArrayName},
      {"SurfaceIdArrayName", &vtkHemisphereRadiosity::SetSurfaceIdArrayName}};
  for (const auto& [name, set] : properties) {
    FilterRun run(hemirad::test::facingSquares(0.3, 0.3));
    (run.filter->*set)("Nope");
    EXPECT_EQ(run.update(), 0) << name;
    ASSERT_EQ(run.messages.errors.size(), 1u) << name << run.messages.all(run.messages.errors);
    const std::string& e = run.messages.errors[0];
    EXPECT_EQ(e.substr(e.find("Invalid input:"), e.find_last_not_of('\n') + 1 - e.find("Invalid")),
              "Invalid input: " + std::string(name) +
                  " is 'Nope' but the input has no cell array of that name (its cell arrays: "
                  "'Reflectance', 'Emission'); correct the name, or clear it to use no array");
  }
  // A point array of that name: the way to convert it.
  auto pd = pointMaterials();
  pd->GetPointData()->GetArray("Emission")->SetName("E");
  FilterRun run(pd);
  run.filter->SetEmissionArrayName("E");
  EXPECT_EQ(run.update(), 0);
  ASSERT_EQ(run.messages.errors.size(), 1u) << run.messages.all(run.messages.errors);
  EXPECT_TRUE(contains(run.messages.errors[0],
                       "EmissionArrayName is 'E' but the input has no cell array of that name "
                       "(it has no cell arrays); 'E' is a point array: convert it with Point Data "
                       "to Cell Data"))
      << run.messages.errors[0];
}

TEST(InputChecks, Float32PointsFarFromTheOriginAreAWarning) {
  const double atOrigin[3] = {0, 0, 0}, far[3] = {1e6, 0, 0}, utm[3] = {500000, 5500000, 20};
  // A 0.3 m box at x = 1e6 (floats 0.0625 apart there: 10% of an edge).
  auto w = floatWarnings(box(0.3, 1, far, true));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(contains(w[0],
                       "The points are single precision (float32) and reach 1000000.31 "
                       "from the origin, where float32 resolves only 0.0625: coordinates "
                       "were rounded by up to 0.03125, 10") &&
              contains(w[0], "% of the median edge 0.3") &&
              contains(w[0],
                       "store the points in double precision, or translate the mesh near "
                       "the origin"))
      << w[0];
  // A unit box at 1e8 (floats 8 apart) collapses to a point.
  const double farther[3] = {1e8, 1e8, 1e8};
  w = floatWarnings(box(1, 1, farther, true));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(contains(w[0], "rounded by up to 4, and the median edge is 0 (the cells collapsed)"))
      << w[0];
  // A 10 m building of 1 m cells in UTM coordinates.
  EXPECT_EQ(floatWarnings(box(10, 10, utm, true)).size(), 1u);
  // The same in double precision, and ordinary float32 meshes: no warning.
  EXPECT_TRUE(floatWarnings(box(0.3, 1, far, false)).empty());
  EXPECT_TRUE(floatWarnings(box(10, 10, utm, false)).empty());
  EXPECT_TRUE(floatWarnings(box(1, 50, atOrigin, true)).empty());
  const double roomCorner[3] = {-2000, -3000, 0};  // a 5 m room in mm, 250 mm cells
  EXPECT_TRUE(floatWarnings(box(5000, 20, roomCorner, true)).empty());
  vtkNew<vtkCornellBoxSource> cornell;
  cornell->SetResolution(8);
  cornell->Update();
  auto single = vtkSmartPointer<vtkPolyData>::New();
  single->DeepCopy(cornell->GetOutput());
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToFloat();
  vtkPoints* given = cornell->GetOutput()->GetPoints();
  pts->SetNumberOfPoints(given->GetNumberOfPoints());
  for (vtkIdType i = 0; i < given->GetNumberOfPoints(); ++i) pts->SetPoint(i, given->GetPoint(i));
  single->SetPoints(pts);
  ASSERT_EQ(single->GetPoints()->GetDataType(), VTK_FLOAT);
  EXPECT_TRUE(floatWarnings(single).empty());
}
