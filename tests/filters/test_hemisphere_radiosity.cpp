// vtkHemisphereRadiosity through its public API: empty input, a bad
// material, the Cornell box (thread invariance, energy balance, field data,
// RadiosityColor = the engine's tone map of Radiosity), the glyph port, the
// clamp report, and the properties' defaults and ranges against the
// settings table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "filter_run.h"
#include "hemirad/criteria.h"
#include "hemirad/settings.h"
#include "hemirad/tone_map.h"
#include "scenes.h"
#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkCornellBoxSource.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkHemisphereRadiosity.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkUnsignedCharArray.h"

namespace {

using hemirad::test::FilterRun;
using hemirad::test::Messages;

vtkSmartPointer<vtkPolyData> cornellBox(int resolution) {
  vtkNew<vtkCornellBoxSource> box;
  box->SetResolution(resolution);
  box->Update();
  return box->GetOutput();
}

glm::dvec3 tuple3(vtkDataArray* a, vtkIdType i) {
  return {a->GetComponent(i, 0), a->GetComponent(i, 1), a->GetComponent(i, 2)};
}

double field(vtkPolyData* pd, const char* name, int component = 0) {
  vtkDataArray* a = pd->GetFieldData()->GetArray(name);
  return a ? a->GetComponent(0, component) : NAN;
}

/// Bytes of an array's values (data arrays) or of its strings.
std::string bytes(vtkAbstractArray* a) {
  if (auto* s = vtkStringArray::SafeDownCast(a)) return s->GetValue(0);
  return std::string(static_cast<const char*>(a->GetVoidPointer(0)),
                     a->GetDataSize() * a->GetDataTypeSize());
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST(HemisphereRadiosity, EmptyInputGivesEmptyOutput) {
  vtkNew<vtkPolyData> empty;
  FilterRun run(empty);
  EXPECT_EQ(run.update(), 1);
  EXPECT_EQ(run.output()->GetNumberOfCells(), 0);
  EXPECT_EQ(run.output(1)->GetNumberOfCells(), 0);
  EXPECT_TRUE(run.messages.errors.empty()) << run.messages.all(run.messages.errors);
  EXPECT_TRUE(run.messages.warnings.empty()) << run.messages.all(run.messages.warnings);
}

TEST(HemisphereRadiosity, BadReflectanceIsAnErrorNamingCellArrayAndValue) {
  FilterRun run(hemirad::test::facingSquares(0.5, 1.0));
  EXPECT_EQ(run.update(), 0);
  ASSERT_EQ(run.messages.errors.size(), 1u);
  const std::string& e = run.messages.errors[0];
  EXPECT_TRUE(contains(e, "cell 1") && contains(e, "Reflectance array 'Reflectance'") &&
              contains(e, "is 1") && contains(e, "[0, 1)"))
      << e;
  EXPECT_EQ(run.output()->GetNumberOfCells(), 0);
}

TEST(HemisphereRadiosity, CornellBoxIsThreadInvariantBalancedAndComplete) {
  const auto box = cornellBox(4);
  FilterRun one(box, hemirad::Strategy::Auto), two(box, hemirad::Strategy::Auto);
  one.filter->SetNumberOfThreads(1);
  two.filter->SetNumberOfThreads(2);
  ASSERT_EQ(one.update(), 1);
  ASSERT_EQ(two.update(), 1);
  EXPECT_TRUE(one.messages.errors.empty()) << one.messages.all(one.messages.errors);
  vtkPolyData* a = one.output();
  vtkPolyData* b = two.output();
  ASSERT_EQ(a->GetNumberOfCells(), 19 * 16);
  // Bitwise the same on 1 and 2 threads: every cell array, every field but the times.
  ASSERT_EQ(a->GetCellData()->GetNumberOfArrays(), b->GetCellData()->GetNumberOfArrays());
  for (int i = 0; i < a->GetCellData()->GetNumberOfArrays(); ++i) {
    vtkAbstractArray* x = a->GetCellData()->GetAbstractArray(i);
    SCOPED_TRACE(x->GetName());
    vtkAbstractArray* y = b->GetCellData()->GetAbstractArray(x->GetName());
    ASSERT_NE(y, nullptr);
    EXPECT_EQ(bytes(x), bytes(y));
  }
  const char* timed[] = {"SolveSeconds", "ConvergenceHistory", "BatchHistory"};
  for (int i = 0; i < a->GetFieldData()->GetNumberOfArrays(); ++i) {
    vtkAbstractArray* x = a->GetFieldData()->GetAbstractArray(i);
    if (std::find_if(std::begin(timed), std::end(timed), [&](const char* t) {
          return std::string(t) == x->GetName();
        }) != std::end(timed))
      continue;
    SCOPED_TRACE(x->GetName());
    EXPECT_EQ(bytes(x), bytes(b->GetFieldData()->GetAbstractArray(x->GetName())));
  }
  // Energy: emitted + gathering surplus = absorbed + escaped + unshot, per channel.
  EXPECT_LT(field(a, "EnergyBalanceError"), 1e-9);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(
        field(a, "TotalEmittedPower", c) + field(a, "GatheringSurplusPower", c),
        field(a, "AbsorbedPower", c) + field(a, "EscapedPower", c) + field(a, "UnshotPower", c),
        1e-9 * field(a, "TotalEmittedPower", c));
  for (const char* name :
       {"TotalEmittedPower", "AbsorbedPower", "BackFacePower", "EscapedPower", "UnshotPower",
        "EnergyBalanceError", "Iterations", "TransportRays", "SubdivisionRays", "SolveSeconds",
        "Seed", "Converged", "Partial", "MemoryEstimate", "RadiosityColorWhitePoint",
        "ConvergenceHistory", "BatchHistory", "MaxLevel", "Strategy"})
    EXPECT_NE(a->GetFieldData()->GetAbstractArray(name), nullptr) << name;
  EXPECT_EQ(bytes(a->GetFieldData()->GetAbstractArray("Strategy")), "Auto");
  EXPECT_EQ(field(a, "Seed"), 2024);
  EXPECT_GT(field(a, "MemoryEstimate"), 0.0);
}

TEST(HemisphereRadiosity, RadiosityColorIsTheEnginesToneMapOfRadiosity) {
  // The engine's tone map of the output's Radiosity, Emission and cell
  // areas. The filter sums the emitters' power in its own (canonical) patch
  // order; only the last bits of the white balance can differ, never a byte
  // at this scene and seed.
  FilterRun run(cornellBox(4));
  run.filter->SetExposure(0.5);
  ASSERT_EQ(run.update(), 1);
  vtkPolyData* out = run.output();
  vtkDataArray* radiosity = out->GetCellData()->GetArray("Radiosity");
  vtkDataArray* emission = out->GetCellData()->GetArray("Emission");
  auto* color = vtkUnsignedCharArray::SafeDownCast(out->GetCellData()->GetArray("RadiosityColor"));
  ASSERT_TRUE(radiosity && emission && color);
  std::vector<hemirad::Patch> patches(out->GetNumberOfCells());
  std::vector<glm::dvec3> b(patches.size());
  vtkNew<vtkIdList> ids;
  for (vtkIdType i = 0; i < out->GetNumberOfCells(); ++i) {
    out->GetCellPoints(i, ids);
    double p[4][3];
    for (int k = 0; k < 4; ++k) out->GetPoint(ids->GetId(k), p[k]);
    auto tri = [&](int i0, int i1, int i2) {
      const glm::dvec3 u(p[i1][0] - p[i0][0], p[i1][1] - p[i0][1], p[i1][2] - p[i0][2]);
      const glm::dvec3 v(p[i2][0] - p[i0][0], p[i2][1] - p[i0][1], p[i2][2] - p[i0][2]);
      const glm::dvec3 n(u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x);
      return 0.5 * std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
    };
    patches[i].area = tri(0, 1, 2) + tri(0, 2, 3);
    patches[i].emission = tuple3(emission, i);
    b[i] = tuple3(radiosity, i);
  }
  hemirad::ToneMapOptions options;
  options.exposure = 0.5;
  const hemirad::ToneMap tone = hemirad::makeToneMap(patches, b, options);
  EXPECT_NEAR(tone.whitePoint, field(out, "RadiosityColorWhitePoint"), 1e-12 * tone.whitePoint);
  int differing = 0;
  for (vtkIdType i = 0; i < out->GetNumberOfCells(); ++i) {
    const auto expected = tone(b[i]);
    for (int c = 0; c < 3; ++c) differing += color->GetTypedComponent(i, c) != expected[c];
  }
  EXPECT_EQ(differing, 0);
}

TEST(HemisphereRadiosity, GlyphPortHasHemispheresOnlyWhenTheStrategySubdivides) {
  const auto box = cornellBox(2);
  FilterRun visible(box, hemirad::Strategy::VisibleSurface),
      uniform(box, hemirad::Strategy::Uniform);
  visible.filter->SetMaxLevel(2);
  ASSERT_EQ(visible.update(), 1);
  ASSERT_EQ(uniform.update(), 1);
  EXPECT_GT(visible.output(1)->GetNumberOfCells(), 0);
  EXPECT_NE(visible.output(1)->GetCellData()->GetArray("Density"), nullptr);
  EXPECT_EQ(uniform.output(1)->GetNumberOfCells(), 0);
}

// A Color or Glyphs setting (or NumberOfThreads) changed alone redraws from
// the last solve; any other setting, or new input data, solves again. The
// solve's progress events tell the two apart: a redraw sends at most four
// (the executive's two and the filter's), this solve about a hundred.
TEST(HemisphereRadiosity, DisplaySettingsRedrawTheLastSolve) {
  vtkNew<vtkCornellBoxSource> box;
  box->SetResolution(2);
  vtkNew<vtkHemisphereRadiosity> filter;
  filter->SetInputConnection(box->GetOutputPort());
  filter->SetStrategy(static_cast<int>(hemirad::Strategy::VisibleSurface));
  filter->SetMaxLevel(2);
  filter->SetRays(30000);
  Messages messages;
  messages.watch(filter);
  int events = 0;
  vtkNew<vtkCallbackCommand> count;
  count->SetClientData(&events);
  count->SetCallback([](vtkObject*, unsigned long, void* n, void*) { ++*static_cast<int*>(n); });
  filter->AddObserver(vtkCommand::ProgressEvent, count);
  auto update = [&]() {
    events = 0;
    EXPECT_EQ(filter->GetExecutive()->Update(), 1);
    vtkPolyData* out = filter->GetOutput(0);
    return std::make_tuple(bytes(out->GetCellData()->GetArray("Radiosity")),
                           bytes(out->GetCellData()->GetArray("RadiosityColor")),
                           filter->GetOutput(1)->GetNumberOfCells(), events);
  };
  const auto [b0, c0, g0, solve] = update();
  ASSERT_GT(solve, 20);
  const size_t warnings = messages.warnings.size();

  filter->SetExposure(1.0);  // Color: redrawn, brighter, the same radiosity
  const auto [b1, c1, g1, e1] = update();
  EXPECT_LE(e1, 4);
  EXPECT_EQ(b1, b0);
  EXPECT_NE(c1, c0);
  EXPECT_EQ(messages.warnings.size(), 2 * warnings);  // the solve's warnings again

  filter->SetGlyphCount(1);  // Glyphs: fewer hemispheres, from the same sampler
  filter->SetNumberOfThreads(1);
  const auto [b2, c2, g2, e2] = update();
  EXPECT_LE(e2, 4);
  EXPECT_EQ(b2, b0);
  EXPECT_EQ(c2, c1);
  EXPECT_LT(g2, g0);
  EXPECT_GT(g2, 0);

  filter->SetSeed(7);  // shapes the solve: solved again
  const auto [b3, c3, g3, e3] = update();
  EXPECT_GT(e3, 20);
  EXPECT_NE(b3, b0);

  box->SetResolution(3);  // new input data: solved again
  const auto [b4, c4, g4, e4] = update();
  EXPECT_GT(e4, 20);
  EXPECT_NE(b4.size(), b3.size());

  filter->SetExposure(0.0);  // and the new solve is kept in turn
  const auto [b5, c5, g5, e5] = update();
  EXPECT_LE(e5, 4);
  EXPECT_EQ(b5, b4);
}

TEST(HemisphereRadiosity, ClampedPropertiesAreReportedInOneWarning) {
  FilterRun run(cornellBox(2));
  run.filter->SetMaxLevel(20);
  run.filter->SetBatches(1);
  run.filter->SetSeed(-3);
  run.filter->SetUniformFraction(1.5);
  EXPECT_EQ(run.filter->GetMaxLevel(), 8);
  EXPECT_EQ(run.filter->GetBatches(), 2);
  EXPECT_EQ(run.filter->GetSeed(), 0);
  EXPECT_EQ(run.filter->GetUniformFraction(), 1.0);
  ASSERT_EQ(run.update(), 1);
  std::vector<std::string> clamps;
  for (const auto& w : run.messages.warnings)
    if (contains(w, "clamped")) clamps.push_back(w);
  ASSERT_EQ(clamps.size(), 1u) << run.messages.all(run.messages.warnings);
  for (const char* item : {"MaxLevel 20 -> 8 [0, 8]", "Batches 1 -> 2 [2, 64]",
                           "Seed -3 -> 0 [0, 2^63-1]", "UniformFraction 1.5 -> 1 [0, 1]"})
    EXPECT_TRUE(contains(clamps[0], item)) << item << " in " << clamps[0];
  // Back in range: forgotten.
  run.filter->SetMaxLevel(3);
  run.filter->SetBatches(8);
  run.filter->SetSeed(1);
  run.filter->SetUniformFraction(0.2);
  run.messages.warnings.clear();
  ASSERT_EQ(run.update(), 1);
  for (const auto& w : run.messages.warnings) EXPECT_FALSE(contains(w, "clamped")) << w;
  // The engine's bounds of the 64-bit settings.
  run.filter->SetRays(VTK_ID_MAX);
  EXPECT_EQ(run.filter->GetRays(), vtkIdType{1} << 62);
  EXPECT_EQ(run.filter->GetRaysMaxValue(), vtkIdType{1} << 62);
  EXPECT_EQ(run.filter->GetSeedMaxValue(), VTK_ID_MAX);
  EXPECT_EQ(run.filter->GetMemoryLimitMaxValue(), VTK_ID_MAX);
  EXPECT_EQ(run.filter->GetWhitePointMaxValue(), 1e300);
  EXPECT_EQ(run.filter->GetExposureMinValue(), -30.0);
}

TEST(HemisphereRadiosity, DefaultsAndPrintSelfFollowTheSettingsTable) {
  vtkNew<vtkHemisphereRadiosity> f;
  std::ostringstream printed;
  f->Print(printed);
  const std::string text = printed.str();
  for (const hemirad::SettingSpec& s : hemirad::kSettings) {
    std::string value;
    switch (s.kind) {
      case hemirad::SettingKind::Choice:
        value = s.choices.names[static_cast<size_t>(s.defaultValue)];
        break;
      case hemirad::SettingKind::Text:
        value = s.defaultText;
        break;
      case hemirad::SettingKind::IdList:
        value = "0 ids";
        break;
      default:
        value = hemirad::formatSettingNumber(s.defaultValue);
    }
    const std::string line = std::string(s.name) + ": " + value + (*s.unit ? " " : "") + s.unit;
    EXPECT_TRUE(contains(text, line + "\n")) << line << " in\n" << text;
  }
  EXPECT_EQ(f->GetStrategy(), static_cast<int>(hemirad::Strategy::Uniform));
  EXPECT_EQ(f->GetPointSet(), static_cast<int>(hemirad::PointSetKind::Sobol));
  EXPECT_EQ(f->GetEstimator(), static_cast<int>(hemirad::EstimatorKind::Bidirectional));
  EXPECT_EQ(f->GetRays(), 1000000);
  EXPECT_EQ(f->GetSubdivision(), static_cast<int>(hemirad::Subdivision::Adaptive));
  EXPECT_TRUE(f->GetWhiteBalance());
  EXPECT_EQ(f->GetMaxLevelMaxValue(), 8);
  EXPECT_EQ(f->GetSubdivisionMaxValue(), 1);
}
