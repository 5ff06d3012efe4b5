#include "vtkHemisphereRadiosity.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "HemiRadDistributed.h"
#include "HemiRadGlyphs.h"
#include "HemiRadSceneBuilder.h"
#include "hemirad/criteria.h"
#include "hemirad/hemisphere_sampler.h"
#include "hemirad/sampler.h"
#include "hemirad/scene.h"
#include "hemirad/settings.h"
#include "hemirad/solver.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataSetSurfaceFilter.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkTypeInt64Array.h"
#include "vtkUnsignedCharArray.h"
#include "vtksys/SystemInformation.hxx"

vtkStandardNewMacro(vtkHemisphereRadiosity);

namespace {

const char* strategyName(int s) {
  switch (s) {
    case vtkHemisphereRadiosity::UNIFORM:
      return "Uniform";
    case vtkHemisphereRadiosity::LOCAL_DENSITY:
      return "LocalDensity";
    case vtkHemisphereRadiosity::GLOBAL_DENSITY:
      return "GlobalDensity";
    case vtkHemisphereRadiosity::GLOBAL_DENSITY_DYNAMIC:
      return "GlobalDensityDynamic";
    case vtkHemisphereRadiosity::VISIBLE_SURFACE:
      return "VisibleSurface";
    case vtkHemisphereRadiosity::VISIBLE_SURFACE_NEIGHBOURS:
      return "VisibleSurfaceNeighbours";
    case vtkHemisphereRadiosity::VISIBLE_SURFACE_DYNAMIC:
      return "VisibleSurfaceDynamic";
    case vtkHemisphereRadiosity::AUTO:
      return "Auto";
  }
  return nullptr;
}

template <class Get>
void addRgb(vtkCellData* cd, const char* name, vtkIdType n, Get get) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i) {
    const glm::dvec3 v = get(i);
    a->SetTypedTuple(i, &v.x);
  }
  cd->AddArray(a);
}

void addField(vtkFieldData* fd, const char* name, const glm::dvec3& v) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->InsertNextTypedTuple(&v.x);
  fd->AddArray(a);
}

void addField(vtkFieldData* fd, const char* name, double v) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->InsertNextValue(v);
  fd->AddArray(a);
}

void addField(vtkFieldData* fd, const char* name, vtkTypeInt64 v) {
  vtkNew<vtkTypeInt64Array> a;
  a->SetName(name);
  a->InsertNextValue(v);
  fd->AddArray(a);
}

std::string formatSetting(double v) {
  std::ostringstream s;
  if (v == std::floor(v) && std::abs(v) < 1e15)
    s << static_cast<long long>(v);
  else if (v >= 9.2e18)
    s << "2^63-1";
  else
    s << v;
  return s.str();
}

std::string mib(double bytes) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(bytes < 1024.0 * (1 << 20) ? 1 : 0);
  s << bytes / (1 << 20) << " MiB";
  return s.str();
}

// RadiosityColor: B (W/m^2, linear RGB) -> display sRGB bytes.
//   1. White balance (optional): divide by the emitters' mean emission colour
//      (power weighted) scaled to luminance 1, so that light of the lamp's
//      colour looks white; luminance is unchanged.
//   2. Exposure: multiply by 2^Exposure / W, W the white point: WhitePoint,
//      or (WhitePoint 0) the 90th percentile of the balanced luminance
//      Y = 0.2126 R + 0.7152 G + 0.0722 B over the non-emitting patches of
//      positive area (all patches of positive area when every one emits;
//      linear interpolation between order statistics, as numpy.percentile).
//   3. Clamp to [0, 1] (brighter than the white point saturates: the lamp is
//      white) and encode with the sRGB transfer function, then round(255 c).
struct ToneMap {
  glm::dvec3 scale{0.0};  // per channel: balance x 2^Exposure / W
  double whitePoint = 0.0;
};

double luminance(const glm::dvec3& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

ToneMap makeToneMap(const hemirad::Scene& scene, const std::vector<glm::dvec3>& radiosity,
                    double exposure, double whitePoint, bool whiteBalance) {
  const auto& P = scene.patches();
  glm::dvec3 balance(1.0);
  if (whiteBalance) {
    glm::dvec3 power(0.0);
    for (const auto& p : P) power += p.emission * p.area;
    const double y = luminance(power);
    // A light without some channel cannot be balanced to white: leave it.
    if (y > 0.0 && power.x > 1e-9 * y && power.y > 1e-9 * y && power.z > 1e-9 * y)
      balance = power / y;
  }
  ToneMap t;
  t.whitePoint = whitePoint;
  if (!(whitePoint > 0.0)) {
    std::vector<double> ys;
    for (int pass = 0; pass < 2 && ys.empty(); ++pass)
      for (size_t k = 0; k < P.size(); ++k)
        if (P[k].area > 0.0 && (pass == 1 || P[k].emission == glm::dvec3(0.0)))
          ys.push_back(luminance(radiosity[k] / balance));
    t.whitePoint = 0.0;
    if (!ys.empty()) {
      std::sort(ys.begin(), ys.end());
      const double at = 0.9 * static_cast<double>(ys.size() - 1);
      const size_t i = static_cast<size_t>(at);
      const double next = i + 1 < ys.size() ? ys[i + 1] : ys[i];
      t.whitePoint = ys[i] + (at - static_cast<double>(i)) * (next - ys[i]);
    }
  }
  if (t.whitePoint > 0.0) t.scale = std::exp2(exposure) / (t.whitePoint * balance);
  return t;
}

unsigned char srgbByte(double linear) {
  const double c = std::clamp(std::isfinite(linear) ? linear : 0.0, 0.0, 1.0);
  const double e = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
  return static_cast<unsigned char>(std::lround(255.0 * e));
}

}  // namespace

vtkHemisphereRadiosity::vtkHemisphereRadiosity() { this->SetNumberOfOutputPorts(2); }

int vtkHemisphereRadiosity::FillInputPortInformation(int, vtkInformation* info) {
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

void vtkHemisphereRadiosity::NoteClamp(const char* name, double requested, double used, double min,
                                       double max) {
  if (requested == used || std::isnan(requested))
    this->Clamped.erase(name);
  else
    this->Clamped[name] = Clamp{requested, used, min, max};
}

std::string vtkHemisphereRadiosity::ClampReport() const {
  if (this->Clamped.empty()) return {};
  std::ostringstream s;
  s << "Settings outside their ranges were clamped (requested -> used, accepted range): ";
  const char* sep = "";
  for (const auto& [name, c] : this->Clamped) {
    s << sep << name << " " << formatSetting(c.requested) << " -> " << formatSetting(c.used) << " ["
      << formatSetting(c.min) << ", " << formatSetting(c.max) << "]";
    sep = "; ";
  }
  return s.str();
}

bool vtkHemisphereRadiosity::AbortRequested() {
  vtkAlgorithm* container = this->GetContainerAlgorithm();
  return this->GetAbortExecute() || (container && container->GetAbortExecute());
}

vtkIdType vtkHemisphereRadiosity::GetEffectiveMemoryLimit() const {
  if (this->MemoryLimit > 0) return this->MemoryLimit;
  vtksys::SystemInformation info;
  const long long kib = info.GetHostMemoryTotal();
  return kib > 0 ? static_cast<vtkIdType>(kib / 1024 * 3 / 4) : 0;
}

vtkHemisphereRadiosity::~vtkHemisphereRadiosity() = default;

const char* vtkHemisphereRadiosity::GetSettingsTable() {
  static const std::string table = hemirad::settingsTableJson();
  return table.c_str();
}

int vtkHemisphereRadiosity::RequestData(vtkInformation*, vtkInformationVector** inputVector,
                                        vtkInformationVector* outputVector) {
  vtkDataSet* given = vtkDataSet::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  vtkPolyData* glyphs = vtkPolyData::GetData(outputVector, 1);
  if (!given || !output || !glyphs) {
    vtkErrorMacro("The input must be a vtkDataSet and the outputs vtkPolyData.");
    return 0;
  }
  glyphs->Initialize();
  // A parallel run (pvbatch/pvserver under MPI): every process gathers the
  // whole scene, shoots from its own cells and outputs them.
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  if (controller && controller->GetNumberOfProcesses() < 2) controller = nullptr;
  const bool lead = !controller || controller->GetLocalProcessId() == 0;
  const std::string clamped = this->ClampReport();
  if (lead && !clamped.empty()) vtkWarningMacro(<< clamped << ".");
  this->SetProgressText("Building the scene");
  this->UpdateProgress(0.0);
  // Other data than polydata: its outer surface, with the cell data of the
  // cells each polygon bounds.
  vtkSmartPointer<vtkPolyData> input = vtkPolyData::SafeDownCast(given);
  if (!input) {
    // Not tested under MPI: a piece's surface includes the faces it shares
    // with other pieces; ghost cells should let vtkDataSetSurfaceFilter tell
    // them apart (not verified here), so their absence is worth a warning.
    if (controller && lead && !given->HasAnyGhostCells())
      vtkWarningMacro("A parallel run with "
                      << given->GetClassName()
                      << " input and no ghost cells: each process uses the surface of its "
                         "own piece, so faces between pieces become walls. Generate ghost "
                         "cells first, or extract the surface of the whole dataset.");
    vtkNew<vtkDataSetSurfaceFilter> surface;
    surface->SetInputData(given);
    surface->SetContainerAlgorithm(this);
    surface->Update();
    input = surface->GetOutput();
  }
  if (!controller && input->GetNumberOfCells() == 0) {
    output->Initialize();
    return 1;
  }

  // 1. Geometry and materials: this process's piece, then every piece in the
  // canonical patch order (see HemiRadDistributed.h).
  hemirad::adapter::MaterialArrays names;
  names.reflectance = this->ReflectanceArrayName;
  names.emission = this->EmissionArrayName;
  names.surfaceId = this->SurfaceIdArrayName;
  names.defaultReflectance = this->DefaultReflectance;
  hemirad::SceneOptions so;
  so.twoSided = this->TwoSided;
  hemirad::adapter::BuiltScene local;
  std::string error;
  try {
    local = hemirad::adapter::buildScene(input, names);
  } catch (const std::exception& e) {
    error = e.what();
  }
  error = hemirad::adapter::firstError(controller, error);
  if (!error.empty()) {
    vtkErrorMacro("Invalid input: " << error);
    return 0;
  }
  hemirad::adapter::PieceArrays arrays;
  vtkCellData* icd = input->GetCellData();
  arrays.reflectance =
      !names.reflectance.empty() && icd->GetAbstractArray(names.reflectance.c_str());
  arrays.emission = !names.emission.empty() && icd->GetAbstractArray(names.emission.c_str());
  hemirad::adapter::GatheredScene gathered;
  std::unique_ptr<hemirad::Scene> scene;
  try {
    // Both are functions of the gathered data alone: they fail on every
    // process alike.
    gathered = hemirad::adapter::gatherScene(controller, input, local, arrays);
  } catch (const std::exception& e) {
    error = e.what();
  }
  // The memory check comes before the ray-tracing index, the first big
  // allocation; it is a function of the gathered scene and the settings, so
  // every process decides alike (the automatic limit aside: firstError).
  hemirad::adapter::MemoryEstimate memory;
  if (error.empty()) {
    hemirad::adapter::MemoryPlan plan;
    plan.hemispheres = this->Strategy != UNIFORM;
    plan.dynamic =
        this->Strategy == GLOBAL_DENSITY_DYNAMIC || this->Strategy == VISIBLE_SURFACE_DYNAMIC;
    plan.maxLevel = this->MaxLevel;
    plan.raysPerBatch = static_cast<uint64_t>(this->Rays) / std::max(1, this->Batches) + 1;
    memory = hemirad::adapter::estimateMemory(gathered.scene.description, plan);
    const vtkIdType limit = this->GetEffectiveMemoryLimit();
    std::string refusal;
    if (limit > 0 && memory.total() > static_cast<double>(limit) * (1 << 20)) {
      std::ostringstream m;
      m << "the solve would need about " << mib(memory.total()) << " (estimate: scene and "
        << "ray-tracing index " << mib(memory.scene) << ", solver " << mib(memory.solver);
      if (memory.hemispheres > 0)
        m << ", hemispheres " << mib(memory.hemispheres) << " for up to " << memory.leafBound
          << " leaves at MaxLevel " << this->MaxLevel;
      m << "), more than MemoryLimit " << limit << " MiB"
        << (this->MemoryLimit > 0 ? "" : " (automatic: 3/4 of the physical memory)") << "; ";
      if (memory.hemispheres > memory.scene + memory.solver)
        m << "lower MaxLevel, use Adaptive subdivision or the Uniform strategy, or raise "
             "MemoryLimit";
      else
        m << "use a coarser mesh (fewer triangles and patches) or raise MemoryLimit";
      refusal = m.str();
    }
    error = hemirad::adapter::firstError(controller, refusal);
    if (!error.empty()) {
      vtkErrorMacro(<< "Refused: " << error << ".");
      return 0;
    }
    try {
      scene = std::make_unique<hemirad::Scene>(gathered.scene.description, so);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  if (!error.empty() && controller) {
    // Name the process and the cell of its own piece when the piece alone fails.
    std::string mine;
    try {
      hemirad::Scene piece(local.description, so);
    } catch (const std::exception& e) {
      mine = e.what();
    }
    const std::string first = hemirad::adapter::firstError(controller, mine);
    if (!first.empty()) error = first;
  }
  if (!error.empty()) {
    vtkErrorMacro("Invalid input: " << error);
    return 0;
  }
  const auto& labels = gathered.scene.patchCell;
  const std::string ignored =
      hemirad::adapter::ignoredCellsMessage(local.vertexCells, local.lineCells);
  if (!ignored.empty()) vtkWarningMacro(<< ignored << ".");
  if (gathered.unmatchedGhosts > 0)
    vtkWarningMacro(<< gathered.unmatchedGhosts
                    << " ghost cells match no cell of any process; they get Radiosity = Emission "
                       "and no other result.");
  if (lead && scene->degeneratePatchCount() > 0) {
    // The lowest cell id: patches are in canonical order, not in cell order.
    vtkIdType first = -1;
    for (uint32_t i = 0; i < scene->patchCount(); ++i)
      if (scene->patch(i).triangleCount == 0 && (first < 0 || labels[i] < first)) first = labels[i];
    if (scene->degeneratePatchCount() == 1)
      vtkWarningMacro("1 cell has zero area (cell "
                      << first << "); it takes no part in the transport (Radiosity = Emission).");
    else
      vtkWarningMacro(<< scene->degeneratePatchCount()
                      << " cells have zero area (the first is cell " << first
                      << "); they take no part in the transport (Radiosity = Emission).");
  }

  // 2. Solve.
  std::unique_ptr<hemirad::Sampler> sampler;
  try {
    sampler = this->MakeSampler();
  } catch (const std::exception& e) {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  hemirad::SolverOptions opt;
  opt.rays = static_cast<uint64_t>(this->Rays);
  opt.convergenceThreshold = this->ConvergenceThreshold;
  opt.maxIterations = static_cast<uint32_t>(this->MaxIterations);
  opt.seed = static_cast<uint64_t>(this->Seed);
  opt.batches = static_cast<uint32_t>(this->Batches);
  opt.threads = this->NumberOfThreads;
  opt.progress = [this](double fraction, const std::string& phase) {
    this->SetProgressText(phase.c_str());
    this->UpdateProgress(fraction);
    return !this->AbortRequested();
  };
  if (controller) {
    opt.distribution.owned = gathered.owned;
    opt.distribution.sumOverProcesses = hemirad::adapter::sumOverProcesses(controller);
  }
  hemirad::SolverResult r;
  try {
    r = hemirad::solve(*scene, *sampler, opt);
  } catch (const std::exception& e) {
    vtkErrorMacro("Radiosity solve failed: " << e.what());
    return 0;
  }
  this->SetProgressText("Writing the output");
  this->UpdateProgress(1.0);
  this->SetProgressText(nullptr);
  if (lead)
    for (const auto& w : r.warnings) vtkWarningMacro(<< w << ".");

  // 3. Output: this process's polygons and strips with the result arrays
  // (output cell i is local patch i, canonical patch outputPatch[i]).
  const vtkIdType nOut = static_cast<vtkIdType>(local.patchCell.size());
  if (local.droppedCells == 0) {
    output->ShallowCopy(input);
  } else {
    output->SetPoints(input->GetPoints());
    output->GetPointData()->PassData(input->GetPointData());
    output->GetFieldData()->PassData(input->GetFieldData());
    output->SetPolys(input->GetPolys());
    output->SetStrips(input->GetStrips());
    vtkCellData* out = output->GetCellData();
    out->CopyAllocate(input->GetCellData(), nOut);
    for (vtkIdType i = 0; i < nOut; ++i) out->CopyData(input->GetCellData(), local.patchCell[i], i);
  }
  vtkCellData* cd = output->GetCellData();
  const auto& P = scene->patches();
  const auto& which = gathered.outputPatch;
  const glm::dvec3 zero(0.0);
  // An unmatched ghost cell (see above) keeps its own materials and no result.
  auto patchOr = [&](vtkIdType i, auto get, auto fallback) {
    const uint32_t k = which[i];
    return k == hemirad::kNoPatch ? fallback(i) : get(k);
  };
  const auto& ld = local.description;
  addRgb(cd, "Radiosity", nOut, [&](vtkIdType i) {
    return patchOr(
        i, [&](uint32_t k) { return r.radiosity[k]; }, [&](vtkIdType j) { return ld.emission[j]; });
  });
  addRgb(cd, "Irradiance", nOut, [&](vtkIdType i) {
    return patchOr(
        i, [&](uint32_t k) { return r.irradiance[k]; }, [&](vtkIdType) { return zero; });
  });
  addRgb(cd, "Emission", nOut, [&](vtkIdType i) {
    return patchOr(
        i, [&](uint32_t k) { return P[k].emission; }, [&](vtkIdType j) { return ld.emission[j]; });
  });
  addRgb(cd, "Reflectance", nOut, [&](vtkIdType i) {
    return patchOr(
        i, [&](uint32_t k) { return P[k].reflectance; },
        [&](vtkIdType j) { return ld.reflectance[j]; });
  });
  addRgb(cd, "RadiosityStdError", nOut, [&](vtkIdType i) {
    return patchOr(
        i, [&](uint32_t k) { return r.radiosityStdError[k]; }, [&](vtkIdType) { return zero; });
  });
  vtkNew<vtkTypeInt64Array> surface, transport, subdivision;
  vtkNew<vtkDoubleArray> complexity;
  surface->SetName("SurfaceId");
  transport->SetName("TransportRays");
  subdivision->SetName("SubdivisionRays");
  complexity->SetName("VisualComplexity");
  surface->SetNumberOfValues(nOut);
  transport->SetNumberOfValues(nOut);
  subdivision->SetNumberOfValues(nOut);
  complexity->SetNumberOfValues(nOut);
  const auto* hemi = dynamic_cast<const hemirad::HemisphereSampler*>(sampler.get());
  for (vtkIdType i = 0; i < nOut; ++i) {
    const uint32_t k = which[i];
    const bool known = k != hemirad::kNoPatch;
    surface->SetValue(i, known ? P[k].surfaceId : -1);
    transport->SetValue(i, known ? static_cast<vtkTypeInt64>(r.transportRays[k]) : 0);
    subdivision->SetValue(
        i, known && hemi ? static_cast<vtkTypeInt64>(hemi->hemisphere(k).probeRays) : 0);
    complexity->SetValue(i, known ? r.complexity[k] : 0.0);
  }
  cd->AddArray(surface);
  cd->AddArray(transport);
  cd->AddArray(subdivision);
  cd->AddArray(complexity);
  cd->SetActiveScalars("Radiosity");
  // Display-ready colours of the Radiosity just written (see ToneMap).
  const ToneMap tone =
      makeToneMap(*scene, r.radiosity, this->Exposure, this->WhitePoint, this->WhiteBalance);
  vtkDataArray* written = cd->GetArray("Radiosity");
  vtkNew<vtkUnsignedCharArray> color;
  color->SetName("RadiosityColor");
  color->SetNumberOfComponents(3);
  color->SetNumberOfTuples(nOut);
  for (vtkIdType i = 0; i < nOut; ++i)
    for (int c = 0; c < 3; ++c)
      color->SetTypedComponent(i, c, srgbByte(written->GetComponent(i, c) * tone.scale[c]));
  cd->AddArray(color);

  if (hemi) {
    hemirad::adapter::GlyphRequest request;
    request.cellIds = this->GlyphPatchIds;
    request.count = this->GlyphCount;
    request.scale = this->GlyphScale;
    if (controller) request.owned = gathered.owned;
    const std::string warning =
        hemirad::adapter::buildGlyphs(*scene, *hemi, labels, request, glyphs);
    if (lead && !warning.empty()) vtkWarningMacro(<< warning << ".");
  }

  vtkFieldData* fd = output->GetFieldData();
  addField(fd, "TotalEmittedPower", r.energy.emitted);
  addField(fd, "AbsorbedPower", r.energy.absorbed);
  addField(fd, "BackFacePower", r.energy.backFace);
  addField(fd, "EscapedPower", r.energy.escaped);
  addField(fd, "UnshotPower", r.energy.unshot);
  addField(fd, "EnergyBalanceError", r.energy.balanceError());
  addField(fd, "Iterations", static_cast<vtkTypeInt64>(r.iterations));
  addField(fd, "TransportRays", static_cast<vtkTypeInt64>(r.transportRayCount));
  addField(fd, "SubdivisionRays", static_cast<vtkTypeInt64>(r.subdivisionRayCount));
  addField(fd, "SolveSeconds", r.seconds);
  addField(fd, "Seed", static_cast<vtkTypeInt64>(this->Seed));
  addField(fd, "Converged", static_cast<vtkTypeInt64>(r.converged ? 1 : 0));
  addField(fd, "Partial", static_cast<vtkTypeInt64>(r.aborted ? 1 : 0));
  addField(fd, "MemoryEstimate", memory.total() / (1 << 20));
  addField(fd, "RadiosityColorWhitePoint", tone.whitePoint);
  // Convergence history (hemirad::SolverResult::history / batchHistory).
  vtkNew<vtkDoubleArray> history, batches;
  history->SetName("ConvergenceHistory");
  history->SetNumberOfComponents(5);
  history->SetComponentName(0, "Batch");
  history->SetComponentName(1, "Iteration");
  history->SetComponentName(2, "TransportRays");
  history->SetComponentName(3, "Seconds");
  history->SetComponentName(4, "UnshotFraction");
  for (const auto& h : r.history) {
    const double row[5] = {static_cast<double>(h.batch), static_cast<double>(h.iteration),
                           static_cast<double>(h.rays), h.seconds, h.unshotFraction};
    history->InsertNextTypedTuple(row);
  }
  batches->SetName("BatchHistory");
  batches->SetNumberOfComponents(4);
  batches->SetComponentName(0, "Batch");
  batches->SetComponentName(1, "TransportRays");
  batches->SetComponentName(2, "Seconds");
  batches->SetComponentName(3, "RelativeError");
  for (const auto& b : r.batchHistory) {
    const double row[4] = {static_cast<double>(b.batch), static_cast<double>(b.rays), b.seconds,
                           b.relativeError};
    batches->InsertNextTypedTuple(row);
  }
  fd->AddArray(history);
  fd->AddArray(batches);
  vtkNew<vtkStringArray> strategy;
  strategy->SetName("Strategy");
  strategy->InsertNextValue(strategyName(this->Strategy));
  addField(fd, "MaxLevel",
           static_cast<vtkTypeInt64>(this->Strategy == UNIFORM ? 0 : this->MaxLevel));
  fd->AddArray(strategy);
  return 1;
}

void vtkHemisphereRadiosity::SetGlyphPatchIds(const vtkIdType* ids, int n) {
  this->GlyphPatchIds.assign(ids, ids + std::max(0, n));
  this->Modified();
}

void vtkHemisphereRadiosity::SetNumberOfGlyphPatchIds(int n) {
  if (static_cast<int>(this->GlyphPatchIds.size()) == n) return;
  this->GlyphPatchIds.resize(std::max(0, n), 0);
  this->Modified();
}

void vtkHemisphereRadiosity::SetGlyphPatchId(int i, vtkIdType id) {
  if (i < 0 || i >= static_cast<int>(this->GlyphPatchIds.size()) || this->GlyphPatchIds[i] == id)
    return;
  this->GlyphPatchIds[i] = id;
  this->Modified();
}

std::unique_ptr<hemirad::Sampler> vtkHemisphereRadiosity::MakeSampler() const {
  hemirad::CriterionOptions co;
  co.subdivision =
      this->Subdivision == REGULAR ? hemirad::Subdivision::Regular : hemirad::Subdivision::Adaptive;
  co.maxLevel = this->MaxLevel;
  co.densityThreshold = this->DensityThreshold;
  hemirad::HemisphereOptions ho;
  ho.uniformFraction = this->UniformFraction;
  ho.allocation =
      this->Allocation == PER_LEAF ? hemirad::Allocation::PerLeaf : hemirad::Allocation::Projected;
  return hemirad::makeSampler(static_cast<hemirad::Strategy>(this->Strategy), co, ho);
}

void vtkHemisphereRadiosity::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  const char* strategy = strategyName(this->Strategy);
  os << indent << "Strategy: " << (strategy ? strategy : "(invalid)") << "\n"
     << indent << "Subdivision: " << (this->Subdivision == REGULAR ? "Regular" : "Adaptive") << "\n"
     << indent << "Allocation: " << (this->Allocation == PER_LEAF ? "PerLeaf" : "Projected") << "\n"
     << indent << "MaxLevel: " << this->MaxLevel << "\n"
     << indent << "UniformFraction: " << this->UniformFraction << "\n"
     << indent << "DensityThreshold: " << this->DensityThreshold << "\n"
     << indent << "GlyphPatchIds: " << this->GlyphPatchIds.size() << " ids\n"
     << indent << "GlyphCount: " << this->GlyphCount << "\n"
     << indent << "GlyphScale: " << this->GlyphScale << "\n"
     << indent << "Rays: " << this->Rays << "\n"
     << indent << "ConvergenceThreshold: " << this->ConvergenceThreshold << "\n"
     << indent << "MaxIterations: " << this->MaxIterations << "\n"
     << indent << "Seed: " << this->Seed << "\n"
     << indent << "Batches: " << this->Batches << "\n"
     << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n"
     << indent << "TwoSided: " << this->TwoSided << "\n"
     << indent << "ReflectanceArrayName: " << this->ReflectanceArrayName << "\n"
     << indent << "EmissionArrayName: " << this->EmissionArrayName << "\n"
     << indent << "SurfaceIdArrayName: " << this->SurfaceIdArrayName << "\n"
     << indent << "DefaultReflectance: " << this->DefaultReflectance << "\n"
     << indent << "MemoryLimit: " << this->MemoryLimit << " MiB\n"
     << indent << "Exposure: " << this->Exposure << " stops\n"
     << indent << "WhitePoint: " << this->WhitePoint << " W/m^2\n"
     << indent << "WhiteBalance: " << this->WhiteBalance << "\n";
}
