// What the filter says about inputs it cannot use as given: material arrays
// that are no cell arrays (a name of the user's own: an error listing the
// cell arrays; the default name on point data: a warning).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "filter_run.h"
#include "scenes.h"
#include "vtkCellData.h"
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
