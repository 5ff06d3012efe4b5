#include "HemiRadOutput.h"

#include "hemirad/hemisphere_sampler.h"
#include "hemirad/scene.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkStringArray.h"
#include "vtkTypeInt64Array.h"
#include "vtkUnsignedCharArray.h"

namespace hemirad {
namespace adapter {
namespace {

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

void addField(vtkFieldData* fd, const char* name, int64_t v) {
  vtkNew<vtkTypeInt64Array> a;
  a->SetName(name);
  a->InsertNextValue(v);
  fd->AddArray(a);
}

// The input's polygons and strips with their cell data (vertex and line
// cells dropped: output cell i is the input cell local.patchCell[i]).
void copyStructure(vtkPolyData* input, const BuiltScene& local, vtkPolyData* output) {
  if (local.droppedCells == 0) return output->ShallowCopy(input);
  const vtkIdType n = static_cast<vtkIdType>(local.patchCell.size());
  output->SetPoints(input->GetPoints());
  output->GetPointData()->PassData(input->GetPointData());
  output->GetFieldData()->PassData(input->GetFieldData());
  output->SetPolys(input->GetPolys());
  output->SetStrips(input->GetStrips());
  vtkCellData* out = output->GetCellData();
  out->CopyAllocate(input->GetCellData(), n);
  for (vtkIdType i = 0; i < n; ++i) out->CopyData(input->GetCellData(), local.patchCell[i], i);
}

// Radiosity, Irradiance, Emission, Reflectance, RadiosityStdError, RadiosityError95.
void addRgbArrays(const ResultCells& c, const std::vector<glm::dvec3>& radiosity, vtkCellData* cd) {
  const vtkIdType n = static_cast<vtkIdType>(radiosity.size());
  const auto& P = c.scene->patches();
  const auto& which = c.gathered->outputPatch;
  const auto& ld = c.local->description;
  const SolverResult& r = *c.result;
  const glm::dvec3 zero(0.0);
  auto known = [&](vtkIdType i) { return which[i] != kNoPatch; };
  addRgb(cd, "Radiosity", n, [&](vtkIdType i) { return radiosity[i]; });
  addRgb(cd, "Irradiance", n,
         [&](vtkIdType i) { return known(i) ? r.irradiance[which[i]] : zero; });
  addRgb(cd, "Emission", n,
         [&](vtkIdType i) { return known(i) ? P[which[i]].emission : ld.emission[i]; });
  addRgb(cd, "Reflectance", n,
         [&](vtkIdType i) { return known(i) ? P[which[i]].reflectance : ld.reflectance[i]; });
  addRgb(cd, "RadiosityStdError", n,
         [&](vtkIdType i) { return known(i) ? r.radiosityStdError[which[i]] : zero; });
  addRgb(cd, "RadiosityError95", n,
         [&](vtkIdType i) { return known(i) ? r.radiosityError95[which[i]] : zero; });
}

// SurfaceId, TransportRays, SubdivisionRays, VisualComplexity.
void addCountArrays(const ResultCells& c, vtkIdType n, vtkCellData* cd) {
  vtkNew<vtkTypeInt64Array> surface, transport, subdivision;
  vtkNew<vtkDoubleArray> complexity;
  surface->SetName("SurfaceId");
  transport->SetName("TransportRays");
  subdivision->SetName("SubdivisionRays");
  complexity->SetName("VisualComplexity");
  surface->SetNumberOfValues(n);
  transport->SetNumberOfValues(n);
  subdivision->SetNumberOfValues(n);
  complexity->SetNumberOfValues(n);
  const auto& P = c.scene->patches();
  const SolverResult& r = *c.result;
  const auto* hemi = dynamic_cast<const HemisphereSampler*>(c.sampler);
  for (vtkIdType i = 0; i < n; ++i) {
    const uint32_t k = c.gathered->outputPatch[i];
    const bool known = k != kNoPatch;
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
}

void addColors(const ToneMap& tone, const std::vector<glm::dvec3>& radiosity, vtkCellData* cd) {
  vtkNew<vtkUnsignedCharArray> color;
  color->SetName("RadiosityColor");
  color->SetNumberOfComponents(3);
  color->SetNumberOfTuples(static_cast<vtkIdType>(radiosity.size()));
  for (size_t i = 0; i < radiosity.size(); ++i)
    color->SetTypedTuple(static_cast<vtkIdType>(i), tone(radiosity[i]).data());
  cd->AddArray(color);
}

void addHistories(const SolverResult& r, vtkFieldData* fd) {
  vtkNew<vtkDoubleArray> history, batches;
  history->SetName("ConvergenceHistory");
  history->SetNumberOfComponents(5);
  const char* iterationColumns[] = {"Batch", "Iteration", "TransportRays", "Seconds",
                                    "UnshotFraction"};
  for (int c = 0; c < 5; ++c) history->SetComponentName(c, iterationColumns[c]);
  for (const auto& h : r.history) {
    const double row[5] = {static_cast<double>(h.batch), static_cast<double>(h.iteration),
                           static_cast<double>(h.rays), h.seconds, h.unshotFraction};
    history->InsertNextTypedTuple(row);
  }
  batches->SetName("BatchHistory");
  batches->SetNumberOfComponents(4);
  const char* batchColumns[] = {"Batch", "TransportRays", "Seconds", "RelativeError"};
  for (int c = 0; c < 4; ++c) batches->SetComponentName(c, batchColumns[c]);
  for (const auto& b : r.batchHistory) {
    const double row[4] = {static_cast<double>(b.batch), static_cast<double>(b.rays), b.seconds,
                           b.relativeError};
    batches->InsertNextTypedTuple(row);
  }
  fd->AddArray(history);
  fd->AddArray(batches);
}

}  // namespace

ToneMap writeCellArrays(const ResultCells& c, const ToneMapOptions& toneMap, vtkPolyData* output) {
  copyStructure(c.input, *c.local, output);
  const auto& which = c.gathered->outputPatch;
  const vtkIdType n = static_cast<vtkIdType>(c.local->patchCell.size());
  // Radiosity per output cell (an unmatched ghost cell: its own emission).
  std::vector<glm::dvec3> radiosity(static_cast<size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
    radiosity[i] =
        which[i] != kNoPatch ? c.result->radiosity[which[i]] : c.local->description.emission[i];
  vtkCellData* cd = output->GetCellData();
  addRgbArrays(c, radiosity, cd);
  addCountArrays(c, n, cd);
  cd->SetActiveScalars("Radiosity");
  const ToneMap tone = makeToneMap(c.scene->patches(), c.result->radiosity, toneMap);
  addColors(tone, radiosity, cd);
  return tone;
}

void writeInputCells(const ResultCells& c, vtkPolyData* output) {
  copyStructure(c.input, *c.local, output);
}

void writeFieldData(const SolverResult& r, const RunRecord& record, vtkFieldData* fd) {
  addField(fd, "TotalEmittedPower", r.energy.emitted);
  addField(fd, "AbsorbedPower", r.energy.absorbed);
  addField(fd, "BackFacePower", r.energy.backFace);
  addField(fd, "EscapedPower", r.energy.escaped);
  addField(fd, "UnshotPower", r.energy.unshot);
  addField(fd, "GatheringSurplusPower", r.energy.gatheringSurplus);
  addField(fd, "EnergyBalanceError", r.energy.balanceError());
  addField(fd, "Iterations", static_cast<int64_t>(r.iterations));
  addField(fd, "TransportRays", static_cast<int64_t>(r.transportRayCount));
  addField(fd, "SubdivisionRays", static_cast<int64_t>(r.subdivisionRayCount));
  addField(fd, "TracedRays", static_cast<int64_t>(r.tracedRayCount));
  addField(fd, "EstimatedError", r.estimatedError);
  addField(fd, "TargetReached", static_cast<int64_t>(r.targetReached ? 1 : 0));
  addField(fd, "SolveSeconds", r.seconds);
  addField(fd, "Seed", record.seed);
  addField(fd, "Converged", static_cast<int64_t>(r.converged ? 1 : 0));
  addField(fd, "Partial", static_cast<int64_t>(r.aborted ? 1 : 0));
  addField(fd, "MemoryEstimate", record.memoryMiB);
  addField(fd, "RadiosityColorWhitePoint", record.whitePoint);
  addHistories(r, fd);
  addField(fd, "MaxLevel", record.maxLevel);
  vtkNew<vtkStringArray> strategy;
  strategy->SetName("Strategy");
  strategy->InsertNextValue(record.strategy);
  fd->AddArray(strategy);
}

}  // namespace adapter
}  // namespace hemirad
