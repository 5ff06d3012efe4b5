#include "HemiRadViewFactors.h"

#include <algorithm>
#include <map>
#include <unordered_map>

#include "hemirad/scene.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkTable.h"
#include "vtkTypeInt64Array.h"

namespace hemirad {
namespace adapter {
namespace {

vtkNew<vtkDoubleArray> cellArray(const char* name, vtkIdType n) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfValues(n);
  return a;
}

void addValue(vtkFieldData* fd, const char* name, double v) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->InsertNextValue(v);
  fd->AddArray(a);
}

// The net radiative flux of canonical patch k: the mean over the channels of B - H.
double netFlux(const SolverResult& r, uint32_t k) {
  const glm::dvec3 q = r.radiosity[k] - r.irradiance[k];
  return (q.x + q.y + q.z) / 3.0;
}

}  // namespace

std::vector<uint32_t> viewFactorRows(const GatheredScene& gathered,
                                     const std::vector<vtkIdType>& cellIds) {
  const auto& labels = gathered.scene.patchCell;
  std::unordered_map<vtkIdType, uint32_t> patchOf;
  for (uint32_t k = 0; k < labels.size(); ++k)
    if (!patchOf.emplace(labels[k], k).second)
      // A parallel run without global ids names cells by their id in their
      // own piece: the table's i and j would be ambiguous.
      throw InputError("cell id " + std::to_string(labels[k]) +
                       " names two patches (a parallel run's pieces without global cell ids): "
                       "view factors name cells by id, so give the input GlobalIds (e.g. "
                       "Generate Global Ids) or run serially");
  if (cellIds.empty()) return {};
  std::vector<uint32_t> rows;
  for (const vtkIdType id : cellIds) {
    const auto it = patchOf.find(id);
    if (it == patchOf.end())
      throw InputError("ViewFactorPatchIds names cell " + std::to_string(id) +
                       ", which is not a polygon or strip of the input (" +
                       std::to_string(labels.size()) + " are)");
    rows.push_back(it->second);
  }
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  return rows;
}

void writeViewFactors(const ResultCells& c, const ViewFactorResult& f, vtkPolyData* output,
                      vtkTable* table) {
  const auto& which = c.gathered->outputPatch;
  const auto& labels = c.gathered->scene.patchCell;
  const vtkIdType n = static_cast<vtkIdType>(which.size());
  auto rowSum = cellArray("ViewFactorRowSum", n), rowSe = cellArray("ViewFactorRowSumStdError", n),
       sky = cellArray("SkyViewFactor", n), back = cellArray("BackFaceViewFactor", n);
  vtkNew<vtkIdTypeArray> ci, cj;
  vtkNew<vtkDoubleArray> factor, error;
  ci->SetName("i");
  cj->SetName("j");
  factor->SetName("F");
  error->SetName("StdError");
  for (vtkIdType i = 0; i < n; ++i) {
    const uint32_t k = which[i];
    const bool known = k != kNoPatch;
    rowSum->SetValue(i, known ? f.rowSum[k] : 0.0);
    rowSe->SetValue(i, known ? f.rowSumStdError[k] : 0.0);
    sky->SetValue(i, known ? f.sky[k] : 0.0);
    back->SetValue(i, known ? f.backFace[k] : 0.0);
    if (!known) continue;
    for (uint64_t e = f.rowOffsets[k]; e < f.rowOffsets[k + 1]; ++e) {
      ci->InsertNextValue(labels[k]);
      cj->InsertNextValue(labels[f.columns[e]]);
      factor->InsertNextValue(f.factor[e]);
      error->InsertNextValue(f.stdError[e]);
    }
  }
  vtkCellData* cd = output->GetCellData();
  cd->AddArray(rowSum);
  cd->AddArray(rowSe);
  cd->AddArray(sky);
  cd->AddArray(back);
  table->AddColumn(ci);
  table->AddColumn(cj);
  table->AddColumn(factor);
  table->AddColumn(error);
  vtkFieldData* fd = output->GetFieldData();
  addValue(fd, "ViewFactorEntries", static_cast<double>(f.entries()));
  addValue(fd, "ViewFactorRays", static_cast<double>(f.transportRays));
  addValue(fd, "ViewFactorSeconds", f.seconds);
  addValue(fd, "ViewFactorReciprocal", f.reciprocal ? 1.0 : 0.0);
  addValue(fd, "ViewFactorLargestCorrection", f.largestCorrection);
}

void writeGreyBody(const ResultCells& c, vtkPolyData* output) {
  const auto& which = c.gathered->outputPatch;
  const vtkIdType n = static_cast<vtkIdType>(which.size());
  const SolverResult& r = *c.result;
  auto flux = cellArray("NetRadiativeFlux", n);
  for (vtkIdType i = 0; i < n; ++i)
    flux->SetValue(i, which[i] != kNoPatch ? netFlux(r, which[i]) : 0.0);
  output->GetCellData()->AddArray(flux);
  // Per surface, over every process's patches: the net power leaving it.
  const double faces = c.scene->options().twoSided ? 2.0 : 1.0;
  std::map<int64_t, double> power;
  for (uint32_t k = 0; k < c.scene->patchCount(); ++k) {
    const Patch& P = c.scene->patch(k);
    power[P.surfaceId] += netFlux(r, k) * faces * P.area;
  }
  vtkNew<vtkTypeInt64Array> ids;
  vtkNew<vtkDoubleArray> watts;
  ids->SetName("NetPowerSurfaceId");
  watts->SetName("SurfaceNetPower");
  for (const auto& [id, w] : power) {
    ids->InsertNextValue(id);
    watts->InsertNextValue(w);
  }
  output->GetFieldData()->AddArray(ids);
  output->GetFieldData()->AddArray(watts);
}

}  // namespace adapter
}  // namespace hemirad
