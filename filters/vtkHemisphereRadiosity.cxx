#include "vtkHemisphereRadiosity.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <new>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "HemiRadDistributed.h"
#include "HemiRadFailureReport.h"
#include "HemiRadGlyphs.h"
#include "HemiRadOutput.h"
#include "HemiRadSceneBuilder.h"
#include "HemiRadViewFactors.h"
#include "hemirad/criteria.h"
#include "hemirad/hemisphere_sampler.h"
#include "hemirad/memory.h"
#include "hemirad/sampler.h"
#include "hemirad/scene.h"
#include "hemirad/settings.h"
#include "hemirad/solver.h"
#include "hemirad/tone_map.h"
#include "hemirad/view_factors.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataSetSurfaceFilter.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"
#include "vtkRadiositySmoothShading.h"
#include "vtkSmartPointer.h"
#include "vtkTable.h"
#include "vtksys/SystemInformation.hxx"

vtkStandardNewMacro(vtkHemisphereRadiosity);

// The filter's errors: vtkErrorMacro's, noted so that the executive's
// failure report after them is dropped (HemiRadFailureReport.h).
#define hemiradErrorMacro(x)     \
  do {                           \
    this->Failures->noteError(); \
    vtkErrorMacro(x);            \
  } while (false)

using hemirad::Setting;
using hemirad::SettingKind;
using hemirad::SettingSpec;

// ---------------------------------------------------------------------------
// Properties: each row of the settings table bound to its member.

struct vtkHemisphereRadiosity::Property {
  using Self = vtkHemisphereRadiosity;
  using Member = std::variant<int Self::*, vtkIdType Self::*, double Self::*, bool Self::*,
                              std::string Self::*, std::vector<vtkIdType> Self::*>;
  Setting setting;
  Member member;

  static constexpr std::array<Property, static_cast<size_t>(Setting::Count)> all() {
    return {{{Setting::Strategy, &Self::Strategy},
             {Setting::Subdivision, &Self::Subdivision},
             {Setting::Allocation, &Self::Allocation},
             {Setting::MaxLevel, &Self::MaxLevel},
             {Setting::UniformFraction, &Self::UniformFraction},
             {Setting::DensityThreshold, &Self::DensityThreshold},
             {Setting::PointSet, &Self::PointSet},
             {Setting::Estimator, &Self::Estimator},
             {Setting::DirectLight, &Self::DirectLight},
             {Setting::ControlVariate, &Self::ControlVariate},
             {Setting::Rays, &Self::Rays},
             {Setting::TargetError, &Self::TargetError},
             {Setting::ConvergenceThreshold, &Self::ConvergenceThreshold},
             {Setting::MaxIterations, &Self::MaxIterations},
             {Setting::Seed, &Self::Seed},
             {Setting::Batches, &Self::Batches},
             {Setting::NumberOfThreads, &Self::NumberOfThreads},
             {Setting::TwoSided, &Self::TwoSided},
             {Setting::ReflectanceArrayName, &Self::ReflectanceArrayName},
             {Setting::EmissionArrayName, &Self::EmissionArrayName},
             {Setting::TemperatureArrayName, &Self::TemperatureArrayName},
             {Setting::EmissivityArrayName, &Self::EmissivityArrayName},
             {Setting::SurfaceIdArrayName, &Self::SurfaceIdArrayName},
             {Setting::DefaultReflectance, &Self::DefaultReflectance},
             {Setting::GlyphPatchIds, &Self::GlyphPatchIds},
             {Setting::GlyphCount, &Self::GlyphCount},
             {Setting::GlyphScale, &Self::GlyphScale},
             {Setting::MemoryLimit, &Self::MemoryLimit},
             {Setting::Exposure, &Self::Exposure},
             {Setting::WhitePoint, &Self::WhitePoint},
             {Setting::WhiteBalance, &Self::WhiteBalance},
             {Setting::SmoothShading, &Self::SmoothShading},
             {Setting::CreaseAngle, &Self::CreaseAngle},
             {Setting::ViewFactors, &Self::ViewFactors},
             {Setting::ViewFactorRaysPerPatch, &Self::ViewFactorRaysPerPatch},
             {Setting::ViewFactorClosure, &Self::ViewFactorClosure},
             {Setting::ViewFactorPatchIds, &Self::ViewFactorPatchIds}}};
  }
  static constexpr bool inTableOrder() {
    const auto rows = all();
    for (size_t i = 0; i < rows.size(); ++i)
      if (static_cast<size_t>(rows[i].setting) != i) return false;
    return true;
  }
};

namespace {

template <class T>
void assignDefault(T& member, const SettingSpec& s) {
  if constexpr (std::is_same_v<T, std::string>)
    member = s.defaultText;
  else if constexpr (std::is_same_v<T, std::vector<vtkIdType>>)
    member.clear();
  else
    member = static_cast<T>(s.defaultValue);
}

template <class T>
void printValue(ostream& os, const T& v, const SettingSpec& s) {
  if constexpr (std::is_same_v<T, std::vector<vtkIdType>>)
    os << v.size() << " ids";
  else if constexpr (std::is_same_v<T, int>) {
    if (s.kind == SettingKind::Choice)
      os << (v >= 0 && static_cast<uint32_t>(v) < s.choices.count ? s.choices.names[v]
                                                                  : "(invalid)");
    else
      os << v;
  } else
    os << v;
}

const SettingSpec& spec(const char* name) {
  const SettingSpec* s = hemirad::findSetting(name);
  if (!s) throw std::logic_error(std::string("no settings-table row named ") + name);
  return *s;
}

Setting settingOf(const SettingSpec& s) { return static_cast<Setting>(&s - hemirad::kSettings); }

}  // namespace

vtkHemisphereRadiosity::vtkHemisphereRadiosity()
    : Failures(std::make_unique<hemirad::adapter::FailureReport>()) {
  static_assert(Property::inTableOrder(), "one property per settings-table row, in its order");
  this->SetNumberOfOutputPorts(3);
  for (const Property& p : Property::all())
    std::visit([&](auto member) { assignDefault(this->*member, hemirad::settingSpec(p.setting)); },
               p.member);
}

vtkHemisphereRadiosity::~vtkHemisphereRadiosity() = default;

void vtkHemisphereRadiosity::SetExecutive(vtkExecutive* executive) {
  this->Superclass::SetExecutive(executive);
  this->Failures->watch(executive);
}

vtkTypeBool vtkHemisphereRadiosity::ProcessRequest(vtkInformation* request,
                                                   vtkInformationVector** inputVector,
                                                   vtkInformationVector* outputVector) {
  this->Failures->startRequest();
  return this->Superclass::ProcessRequest(request, inputVector, outputVector);
}

void vtkHemisphereRadiosity::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  for (const Property& p : Property::all()) {
    const SettingSpec& s = hemirad::settingSpec(p.setting);
    os << indent << s.name << ": ";
    std::visit([&](auto member) { printValue(os, this->*member, s); }, p.member);
    os << (*s.unit ? " " : "") << s.unit << "\n";
  }
}

int vtkHemisphereRadiosity::ClampToTable(const char* name, int value) {
  return static_cast<int>(this->ClampToTable(name, static_cast<vtkIdType>(value)));
}

vtkIdType vtkHemisphereRadiosity::ClampToTable(const char* name, vtkIdType value) {
  const SettingSpec& s = spec(name);
  const int64_t used = hemirad::clampSetting(settingOf(s), static_cast<int64_t>(value));
  this->NoteClamp(name, used != value, static_cast<double>(value), static_cast<double>(used),
                  s.minimum, s.maximum);
  return static_cast<vtkIdType>(used);
}

double vtkHemisphereRadiosity::ClampToTable(const char* name, double value) {
  const SettingSpec& s = spec(name);
  const double used = hemirad::clampSetting(settingOf(s), value);
  this->NoteClamp(name, !std::isnan(value) && used != value, value, used, s.minimum, s.maximum);
  return used;
}

int vtkHemisphereRadiosity::TableBound(const char* name, bool max, int) const {
  return static_cast<int>(this->TableBound(name, max, vtkIdType{}));
}

vtkIdType vtkHemisphereRadiosity::TableBound(const char* name, bool max, vtkIdType) const {
  // The clamp of the extreme values is the bound (2^63 - 1 where the table says int64's top).
  return static_cast<vtkIdType>(
      hemirad::clampSetting(settingOf(spec(name)), max ? INT64_MAX : INT64_MIN));
}

double vtkHemisphereRadiosity::TableBound(const char* name, bool max, double) const {
  const SettingSpec& s = spec(name);
  return max ? s.maximum : s.minimum;
}

void vtkHemisphereRadiosity::NoteClamp(const char* name, bool clamped, double requested,
                                       double used, double min, double max) {
  if (clamped)
    this->Clamped[name] = Clamp{requested, used, min, max};
  else
    this->Clamped.erase(name);
}

std::string vtkHemisphereRadiosity::ClampReport() const {
  if (this->Clamped.empty()) return {};
  using hemirad::formatSettingNumber;
  std::ostringstream s;
  s << "Settings outside their ranges were clamped (requested -> used, accepted range): ";
  const char* sep = "";
  for (const auto& [name, c] : this->Clamped) {
    s << sep << name << " " << formatSettingNumber(c.requested) << " -> "
      << formatSettingNumber(c.used) << " [" << formatSettingNumber(c.min) << ", "
      << formatSettingNumber(c.max) << "]";
    sep = "; ";
  }
  return s.str();
}

namespace {
bool IsOutOfMemory(const std::string& error) { return error.rfind("out of memory", 0) == 0; }

// The id-list properties' element setters (ParaView sets them one by one).
bool resizeIds(std::vector<vtkIdType>& ids, int n) {
  if (static_cast<int>(ids.size()) == n) return false;
  ids.resize(std::max(0, n), 0);
  return true;
}
bool setId(std::vector<vtkIdType>& ids, int i, vtkIdType id) {
  if (i < 0 || i >= static_cast<int>(ids.size()) || ids[i] == id) return false;
  ids[i] = id;
  return true;
}
}  // namespace

void vtkHemisphereRadiosity::SetNumberOfViewFactorPatchIds(int n) {
  if (resizeIds(this->ViewFactorPatchIds, n)) this->Modified();
}

void vtkHemisphereRadiosity::SetViewFactorPatchId(int i, vtkIdType id) {
  if (setId(this->ViewFactorPatchIds, i, id)) this->Modified();
}

void vtkHemisphereRadiosity::SetGlyphPatchIds(const vtkIdType* ids, int n) {
  this->GlyphPatchIds.assign(ids, ids + std::max(0, n));
  this->Modified();
}

void vtkHemisphereRadiosity::SetNumberOfGlyphPatchIds(int n) {
  if (resizeIds(this->GlyphPatchIds, n)) this->Modified();
}

void vtkHemisphereRadiosity::SetGlyphPatchId(int i, vtkIdType id) {
  if (setId(this->GlyphPatchIds, i, id)) this->Modified();
}

double vtkHemisphereRadiosity::GetBytesPerLeaf() { return hemirad::kBytesPerLeaf; }

double vtkHemisphereRadiosity::GetHemisphereBytesPerPatch() {
  return hemirad::kHemisphereBytesPerPatch;
}

const char* vtkHemisphereRadiosity::GetSettingsTable() {
  static const std::string table = hemirad::settingsTableJson();
  return table.c_str();
}

std::string vtkHemisphereRadiosity::GetSettingRangeError(const char* name, vtkIdType value) {
  const SettingSpec* s = name ? hemirad::findSetting(name) : nullptr;
  if (!s || (s->kind != SettingKind::Integer && s->kind != SettingKind::IdList)) return {};
  return hemirad::wholeRangeError(settingOf(*s), static_cast<int64_t>(value));
}

vtkIdType vtkHemisphereRadiosity::GetEffectiveMemoryLimit() const {
  if (this->MemoryLimit > 0) return this->MemoryLimit;
  vtksys::SystemInformation info;
  const long long kib = info.GetHostMemoryTotal();
  return kib > 0 ? static_cast<vtkIdType>(kib / 1024 * 3 / 4) : 0;
}

bool vtkHemisphereRadiosity::AbortRequested() {
  vtkAlgorithm* container = this->GetContainerAlgorithm();
  return this->GetAbortExecute() || (container && container->GetAbortExecute());
}

int vtkHemisphereRadiosity::FillInputPortInformation(int, vtkInformation* info) {
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

int vtkHemisphereRadiosity::FillOutputPortInformation(int port, vtkInformation* info) {
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 2 ? "vtkTable" : "vtkPolyData");
  return 1;
}

// ---------------------------------------------------------------------------
// RequestData and its steps.

struct vtkHemisphereRadiosity::Run {
  /// A parallel run (pvbatch/pvserver under MPI): every process gathers the
  /// whole scene, shoots from its own cells and outputs them. Null: serial.
  vtkMultiProcessController* controller = nullptr;
  bool lead = true;  ///< process 0 (or serial): the one that warns
  vtkSmartPointer<vtkPolyData> input;
  // The engine's settings (MakeSettings).
  hemirad::Strategy strategy = hemirad::Strategy::Auto;
  hemirad::CriterionOptions criterion;
  hemirad::HemisphereOptions hemisphere;
  hemirad::SolverOptions solver;
  hemirad::SceneOptions scene;
  hemirad::ToneMapOptions toneMap;
  hemirad::adapter::MaterialArrays materials;
  hemirad::MemoryLimit memoryLimit;
  hemirad::MemoryPlan memoryPlan;
  std::unique_ptr<hemirad::Sampler> sampler;
  // GatherScene.
  hemirad::adapter::BuiltScene local;
  hemirad::adapter::GatheredScene gathered;
  /// From the input's counts (MakeSettings), then from the gathered scene's (CheckMemory).
  hemirad::MemoryEstimate memory;
  std::unique_ptr<hemirad::Scene> engineScene;
  // Solve.
  hemirad::SolverResult result;
  // ComputeViewFactors (empty unless asked for).
  hemirad::ViewFactorResult viewFactors;
};

int vtkHemisphereRadiosity::RequestData(vtkInformation*, vtkInformationVector** inputVector,
                                        vtkInformationVector* outputVector) {
  vtkDataSet* given = vtkDataSet::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  vtkPolyData* glyphs = vtkPolyData::GetData(outputVector, 1);
  vtkTable* factors = vtkTable::GetData(outputVector, 2);
  if (!given || !output || !glyphs || !factors) {
    hemiradErrorMacro("The input must be a vtkDataSet, the outputs vtkPolyData and a vtkTable.");
    return 0;
  }
  glyphs->Initialize();
  factors->Initialize();
  Run run;
  run.controller = vtkMultiProcessController::GetGlobalController();
  if (run.controller && run.controller->GetNumberOfProcesses() < 2) run.controller = nullptr;
  run.lead = !run.controller || run.controller->GetLocalProcessId() == 0;
  const std::string clamped = this->ClampReport();
  if (run.lead && !clamped.empty()) vtkWarningMacro(<< clamped << ".");
  this->SetProgressText("Building the scene");
  this->UpdateProgress(0.0);
  this->TakeSurface(given, run);
  if (!run.controller && run.input->GetNumberOfCells() == 0) {
    this->LastSolve.reset();
    output->Initialize();
    return 1;
  }
  const bool solves = this->ViewFactors != static_cast<int>(hemirad::ViewFactorMode::Only);
  if (!this->MakeSettings(run)) return 0;
  const std::string key = this->SolveKey(given);
  if (this->TakeLastSolve(key, run))
    this->WarnAboutCells(run);
  else if (!this->GatherScene(run) || (solves && !this->Solve(run)) ||
           !this->ComputeViewFactors(run))
    return 0;
  this->WarnAboutResults(run);
  try {
    this->WriteOutputs(run, output, glyphs, factors);
  } catch (const std::bad_alloc&) {
    hemiradErrorMacro(<< OutOfMemory(run, "writing the output") << ".");
    output->Initialize();
    return 0;
  } catch (const std::length_error&) {
    hemiradErrorMacro(<< OutOfMemory(run, "writing the output") << ".");
    output->Initialize();
    return 0;
  }
  if (!run.result.aborted && !run.viewFactors.aborted) {
    this->LastSolve = std::make_unique<Run>(std::move(run));
    this->LastSolveKey = key;
  }
  return 1;
}

namespace {
void appendValue(std::ostringstream& key, double v) { key << std::hexfloat << v; }
void appendValue(std::ostringstream& key, int v) { key << v; }
void appendValue(std::ostringstream& key, vtkIdType v) { key << v; }
void appendValue(std::ostringstream& key, bool v) { key << v; }
void appendValue(std::ostringstream& key, const std::string& v) { key << v.size() << ':' << v; }
void appendValue(std::ostringstream& key, const std::vector<vtkIdType>& v) {
  key << v.size() << ':';
  for (const vtkIdType id : v) key << id << ',';
}
}  // namespace

// The input by identity and modification time (a new object, or new data in
// the same one, has a later MTime), then the value of every setting that
// shapes the solve.
std::string vtkHemisphereRadiosity::SolveKey(vtkDataSet* given) const {
  std::ostringstream key;
  key << static_cast<const void*>(given) << '@' << given->GetMTime();
  for (const Property& p : Property::all()) {
    if (!hemirad::settingShapesTheSolve(p.setting)) continue;
    key << '|';
    std::visit([&](auto member) { appendValue(key, this->*member); }, p.member);
  }
  return key.str();
}

bool vtkHemisphereRadiosity::TakeLastSolve(const std::string& key, Run& run) {
  const bool mine = this->LastSolve && this->LastSolveKey == key;
  // Every process redraws, or every process solves (the solve is collective).
  const bool every = hemirad::adapter::firstError(run.controller, mine ? "" : "solve").empty();
  std::unique_ptr<Run> last = std::move(this->LastSolve);
  this->LastSolveKey.clear();
  if (!every) return false;
  run.local = std::move(last->local);
  run.gathered = std::move(last->gathered);
  run.memory = last->memory;
  run.engineScene = std::move(last->engineScene);
  run.sampler = std::move(last->sampler);
  run.result = std::move(last->result);
  run.viewFactors = std::move(last->viewFactors);
  this->UpdateProgress(1.0);
  return true;
}

void vtkHemisphereRadiosity::TakeSurface(vtkDataSet* given, Run& run) {
  run.input = vtkPolyData::SafeDownCast(given);
  if (run.input) return;
  // Other data than polydata: its outer surface, with the cell data of the
  // cells each polygon bounds. Not tested under MPI: a piece's surface
  // includes the faces it shares with other pieces; ghost cells should let
  // vtkDataSetSurfaceFilter tell them apart (not verified here), so their
  // absence is worth a warning.
  if (run.controller && run.lead && !given->HasAnyGhostCells())
    vtkWarningMacro("A parallel run with "
                    << given->GetClassName()
                    << " input and no ghost cells: each process uses the surface of its "
                       "own piece, so faces between pieces become walls. Generate ghost "
                       "cells first, or extract the surface of the whole dataset.");
  vtkNew<vtkDataSetSurfaceFilter> surface;
  surface->SetInputData(given);
  surface->SetContainerAlgorithm(this);
  surface->Update();
  run.input = surface->GetOutput();
}

bool vtkHemisphereRadiosity::MakeSettings(Run& run) {
  run.strategy = static_cast<hemirad::Strategy>(this->Strategy);
  run.criterion.subdivision = static_cast<hemirad::Subdivision>(this->Subdivision);
  run.criterion.maxLevel = this->MaxLevel;
  run.criterion.densityThreshold = this->DensityThreshold;
  run.hemisphere.uniformFraction = this->UniformFraction;
  run.hemisphere.allocation = static_cast<hemirad::Allocation>(this->Allocation);
  run.solver.points = static_cast<hemirad::PointSetKind>(this->PointSet);
  run.solver.estimator = static_cast<hemirad::EstimatorKind>(this->Estimator);
  run.solver.directLight = this->DirectLight;
  run.solver.controlVariate = this->ControlVariate;
  run.solver.rays = static_cast<uint64_t>(this->Rays);
  run.solver.convergenceThreshold = this->ConvergenceThreshold;
  run.solver.targetError = this->TargetError;
  run.solver.maxIterations = static_cast<uint32_t>(this->MaxIterations);
  run.solver.seed = static_cast<uint64_t>(this->Seed);
  run.solver.batches = static_cast<uint32_t>(this->Batches);
  run.solver.threads = this->NumberOfThreads;
  run.scene.twoSided = this->TwoSided;
  run.toneMap = {this->Exposure, this->WhitePoint, this->WhiteBalance};
  run.materials.reflectance = this->ReflectanceArrayName;
  run.materials.emission = this->EmissionArrayName;
  run.materials.temperature = this->TemperatureArrayName;
  run.materials.emissivity = this->EmissivityArrayName;
  run.materials.surfaceId = this->SurfaceIdArrayName;
  run.materials.defaultReflectance = this->DefaultReflectance;
  run.memoryLimit.mib = static_cast<uint64_t>(this->GetEffectiveMemoryLimit());
  run.memoryLimit.automatic = this->MemoryLimit <= 0;
  try {
    run.sampler = hemirad::makeSampler(run.strategy, run.criterion, run.hemisphere);
    run.memoryPlan = hemirad::memoryPlan(run.strategy, run.criterion, run.hemisphere, run.solver);
  } catch (const std::exception& e) {
    hemiradErrorMacro(<< e.what());
    return false;
  }
  // What an allocation failure before CheckMemory reports: the input's counts,
  // every patch taken to shoot.
  hemirad::MemoryCounts counts;
  counts.points = static_cast<uint64_t>(run.input->GetNumberOfPoints());
  counts.patches = counts.shooting = static_cast<uint64_t>(run.input->GetNumberOfCells());
  if (vtkCellArray* polys = run.input->GetPolys())
    counts.triangles = static_cast<uint64_t>(std::max<vtkIdType>(
        0, polys->GetNumberOfConnectivityIds() - 2 * polys->GetNumberOfCells()));
  run.memory = hemirad::estimateMemory(counts, run.memoryPlan);
  return true;
}

bool vtkHemisphereRadiosity::GatherScene(Run& run) {
  if (!this->GatherPieces(run) || !this->CheckMemory(run) || !this->BuildScene(run)) return false;
  this->WarnAboutCells(run);
  return true;
}

void vtkHemisphereRadiosity::ReportError(const std::string& error) {
  if (error.empty()) return;
  if (IsOutOfMemory(error))
    hemiradErrorMacro(<< error << ".");
  else
    hemiradErrorMacro("Invalid input: " << error);
}

// Geometry and materials: this process's piece, then every piece in the
// canonical patch order (see HemiRadDistributed.h).
bool vtkHemisphereRadiosity::GatherPieces(Run& run) {
  std::string error;
  try {
    run.local = hemirad::adapter::buildScene(run.input, run.materials);
  } catch (const std::bad_alloc&) {
    error = OutOfMemory(run, "reading the mesh");
  } catch (const std::length_error&) {
    error = OutOfMemory(run, "reading the mesh");
  } catch (const std::exception& e) {
    error = e.what();
  }
  error = hemirad::adapter::firstError(run.controller, error);
  if (error.empty()) {
    hemirad::adapter::PieceArrays arrays;
    vtkCellData* icd = run.input->GetCellData();
    const auto& names = run.materials;
    arrays.reflectance =
        !names.reflectance.empty() && icd->GetAbstractArray(names.reflectance.c_str());
    arrays.emission = !names.emission.empty() && icd->GetAbstractArray(names.emission.c_str());
    // Grey-body materials stand for both arrays.
    arrays.reflectance = arrays.reflectance || run.local.greyBody;
    arrays.emission = arrays.emission || run.local.greyBody;
    try {
      // A function of the gathered data alone: it fails on every process alike.
      run.gathered = hemirad::adapter::gatherScene(run.controller, run.input, run.local, arrays);
    } catch (const std::bad_alloc&) {
      error = OutOfMemory(run, "gathering the mesh");
    } catch (const std::length_error&) {
      error = OutOfMemory(run, "gathering the mesh");
    } catch (const std::exception& e) {
      error = PieceError(run, e.what());
    }
  }
  this->ReportError(error);
  return error.empty();
}

// Before the ray-tracing index, the first big allocation; a function of the
// gathered scene and the settings, so every process decides alike (the
// automatic limit aside: firstError).
bool vtkHemisphereRadiosity::CheckMemory(Run& run) {
  const hemirad::MemoryPlan& plan = run.memoryPlan;
  run.memory = hemirad::estimateMemory(run.gathered.scene.description, plan);
  std::string refusal = hemirad::leafRefusal(run.memory, plan);
  if (refusal.empty()) refusal = hemirad::memoryRefusal(run.memory, plan, run.memoryLimit);
  const std::string error = hemirad::adapter::firstError(run.controller, refusal);
  if (!error.empty()) hemiradErrorMacro(<< "Refused: " << error << ".");
  return error.empty();
}

bool vtkHemisphereRadiosity::BuildScene(Run& run) {
  std::string error;
  try {
    // A function of the gathered data alone: it fails on every process alike.
    run.engineScene = std::make_unique<hemirad::Scene>(run.gathered.scene.description, run.scene);
  } catch (const std::bad_alloc&) {
    error = OutOfMemory(run, "building the scene and its ray-tracing index");
  } catch (const std::length_error&) {
    error = OutOfMemory(run, "building the scene and its ray-tracing index");
  } catch (const std::exception& e) {
    error = PieceError(run, e.what());
  }
  this->ReportError(error);
  return error.empty();
}

std::string vtkHemisphereRadiosity::OutOfMemory(const Run& run, const char* step) {
  return hemirad::outOfMemory(step, run.memory, run.memoryPlan, run.memoryLimit);
}

std::string vtkHemisphereRadiosity::PieceError(const Run& run, const std::string& error) {
  if (!run.controller) return error;
  // Collective (the gathered scene fails on every process alike): name the
  // process and the cell of its own piece when the piece alone fails.
  std::string mine;
  try {
    hemirad::Scene piece(run.local.description, run.scene);
  } catch (const std::exception& e) {
    mine = e.what();
  }
  const std::string first = hemirad::adapter::firstError(run.controller, mine);
  return first.empty() ? error : first;
}

void vtkHemisphereRadiosity::WarnAboutCells(const Run& run) {
  if (run.lead)
    for (const std::string& w : run.local.warnings) vtkWarningMacro(<< w << ".");
  const std::string ignored =
      hemirad::adapter::ignoredCellsMessage(run.local.vertexCells, run.local.lineCells);
  if (!ignored.empty()) vtkWarningMacro(<< ignored << ".");
  if (run.gathered.unmatchedGhosts > 0)
    vtkWarningMacro(<< run.gathered.unmatchedGhosts
                    << " ghost cells match no cell of any process; they get Radiosity = Emission "
                       "and no other result.");
  const hemirad::Scene& scene = *run.engineScene;
  if (!run.lead || scene.degeneratePatchCount() == 0) return;
  // The lowest cell id: patches are in canonical order, not in cell order.
  const auto& labels = run.gathered.scene.patchCell;
  vtkIdType first = -1;
  for (uint32_t i = 0; i < scene.patchCount(); ++i)
    if (scene.patch(i).triangleCount == 0 && (first < 0 || labels[i] < first)) first = labels[i];
  if (scene.degeneratePatchCount() == 1)
    vtkWarningMacro("1 cell has zero area (cell "
                    << first << "); it takes no part in the transport (Radiosity = Emission).");
  else
    vtkWarningMacro(<< scene.degeneratePatchCount() << " cells have zero area (the first is cell "
                    << first << "); they take no part in the transport (Radiosity = Emission).");
}

bool vtkHemisphereRadiosity::Solve(Run& run) {
  hemirad::SolverOptions opt = run.solver;
  opt.progress = [this](double fraction, const std::string& phase) {
    this->SetProgressText(phase.c_str());
    this->UpdateProgress(fraction);
    return !this->AbortRequested();
  };
  if (run.controller) {
    opt.distribution.owned = run.gathered.owned;
    opt.distribution.sumOverProcesses = hemirad::adapter::sumOverProcesses(run.controller);
  }
  try {
    run.result = hemirad::solve(*run.engineScene, *run.sampler, opt);
  } catch (const std::bad_alloc&) {
    hemiradErrorMacro(<< OutOfMemory(run, "solving") << ".");
    return false;
  } catch (const std::length_error&) {
    hemiradErrorMacro(<< OutOfMemory(run, "solving") << ".");
    return false;
  } catch (const std::exception& e) {
    hemiradErrorMacro("Radiosity solve failed: " << e.what());
    return false;
  }
  this->SetProgressText("Writing the output");
  this->UpdateProgress(1.0);
  this->SetProgressText(nullptr);
  return true;
}

// The view factors, with the solve's strategy, point set, estimator,
// batches and seed (a sampler of their own: it is prepared for them), the
// rows of ViewFactorPatchIds, and the memory limit. Under MPI each process
// traces the rows of the patches it owns and the rows are exchanged after
// every batch (ViewFactorDistribution): every process holds the serial
// matrix and outputs its own cells' rows.
bool vtkHemisphereRadiosity::ComputeViewFactors(Run& run) {
  if (this->ViewFactors == static_cast<int>(hemirad::ViewFactorMode::Off)) return true;
  hemirad::ViewFactorOptions opt;
  opt.raysPerPatch = static_cast<uint64_t>(this->ViewFactorRaysPerPatch);
  opt.batches = run.solver.batches;
  opt.seed = run.solver.seed;
  opt.threads = run.solver.threads;
  opt.estimator = run.solver.estimator;
  opt.points = run.solver.points;
  opt.closure = this->ViewFactorClosure;
  opt.memoryLimitMiB = static_cast<double>(run.memoryLimit.mib);
  if (run.controller) {
    opt.distribution.owned = run.gathered.owned;
    opt.distribution.concatenate = hemirad::adapter::concatenateOverProcesses(run.controller);
  }
  opt.progress = [this](double fraction, const std::string& phase) {
    this->SetProgressText(phase.c_str());
    this->UpdateProgress(fraction);
    return !this->AbortRequested();
  };
  std::string error;
  try {
    opt.rows = hemirad::adapter::viewFactorRows(run.gathered, this->ViewFactorPatchIds);
    auto sampler = hemirad::makeSampler(run.strategy, run.criterion, run.hemisphere);
    run.viewFactors = hemirad::computeViewFactors(*run.engineScene, *sampler, opt);
  } catch (const std::bad_alloc&) {
    error = OutOfMemory(run, "computing the view factors");
  } catch (const std::length_error&) {
    error = OutOfMemory(run, "computing the view factors");
  } catch (const std::exception& e) {
    error = "View factors failed: " + std::string(e.what());
  }
  this->SetProgressText(nullptr);
  if (!error.empty()) {
    hemiradErrorMacro(<< error << (IsOutOfMemory(error) ? "." : ""));
    return false;
  }
  if (run.viewFactors.aborted) vtkWarningMacro("View factors interrupted: none are output.");
  return true;
}

void vtkHemisphereRadiosity::WarnAboutResults(const Run& run) {
  if (!run.lead) return;
  for (const auto& w : run.result.warnings) vtkWarningMacro(<< w << ".");
  if (!run.viewFactors.aborted)
    for (const auto& w : run.viewFactors.warnings) vtkWarningMacro(<< w << ".");
}

void vtkHemisphereRadiosity::WriteOutputs(const Run& run, vtkPolyData* output, vtkPolyData* glyphs,
                                          vtkTable* factors) {
  hemirad::adapter::ResultCells cells{
      run.input, &run.local, &run.gathered, run.engineScene.get(), run.sampler.get(), &run.result};
  const bool computed = this->ViewFactors != static_cast<int>(hemirad::ViewFactorMode::Off) &&
                        !run.viewFactors.aborted;
  if (this->ViewFactors == static_cast<int>(hemirad::ViewFactorMode::Only)) {
    hemirad::adapter::writeInputCells(cells, output);
    if (computed) hemirad::adapter::writeViewFactors(cells, run.viewFactors, output, factors);
    return;
  }
  const hemirad::ToneMap tone = hemirad::adapter::writeCellArrays(cells, run.toneMap, output);
  if (const auto* hemi = dynamic_cast<const hemirad::HemisphereSampler*>(run.sampler.get())) {
    hemirad::adapter::GlyphRequest request;
    request.cellIds = this->GlyphPatchIds;
    request.count = this->GlyphCount;
    request.scale = this->GlyphScale;
    if (run.controller) request.owned = run.gathered.owned;
    const std::string warning = hemirad::adapter::buildGlyphs(
        *run.engineScene, *hemi, run.gathered.scene.patchCell, request, glyphs);
    if (run.lead && !warning.empty()) vtkWarningMacro(<< warning << ".");
  }
  const hemirad::StrategySpec& strategy = hemirad::strategySpec(run.strategy);
  hemirad::adapter::RunRecord record;
  record.strategy = strategy.name;
  record.seed = this->Seed;
  record.maxLevel = strategy.criterion ? run.criterion.maxLevel : 0;
  record.memoryMiB = run.memory.total() / (1 << 20);
  record.whitePoint = tone.whitePoint;
  hemirad::adapter::writeFieldData(run.result, record, output->GetFieldData());
  if (run.local.greyBody) hemirad::adapter::writeGreyBody(cells, output);
  if (computed) hemirad::adapter::writeViewFactors(cells, run.viewFactors, output, factors);
  if (this->SmoothShading) {  // point data for interpolated display; cell data unchanged
    vtkNew<vtkPolyData> flat;
    flat->ShallowCopy(output);
    vtkRadiositySmoothShading::Smooth(flat, this->CreaseAngle, output);
  }
}
