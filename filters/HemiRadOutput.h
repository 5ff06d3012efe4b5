// The output arrays of vtkHemisphereRadiosity: port 0's cell arrays (the
// result per cell, RadiosityColor by the engine's tone map) and field data.
// Private to HemiRad::Filters.
#ifndef HemiRadOutput_h
#define HemiRadOutput_h

#include <string>

#include "HemiRadDistributed.h"
#include "hemirad/solver.h"
#include "hemirad/tone_map.h"

class vtkFieldData;
class vtkPolyData;

namespace hemirad {
class Sampler;

namespace adapter {

/// What a result's cell arrays are made of: this process's piece, the
/// gathered scene, the engine's scene, sampler and result.
struct ResultCells {
  vtkPolyData* input = nullptr;             ///< the surface the filter worked on
  const BuiltScene* local = nullptr;        ///< this process's piece of it
  const GatheredScene* gathered = nullptr;  ///< every process's patches, canonical order
  const Scene* scene = nullptr;
  const Sampler* sampler = nullptr;
  const SolverResult* result = nullptr;
};

/// Port 0: the input's polygons and strips (vertex and line cells dropped)
/// with its cell data and the result arrays Radiosity, Irradiance, Emission,
/// Reflectance, RadiosityStdError, RadiosityError95, SurfaceId, TransportRays, SubdivisionRays,
/// VisualComplexity and RadiosityColor (Radiosity by the tone map). Output
/// cell i is local patch i, canonical patch gathered->outputPatch[i]; an
/// unmatched ghost cell keeps its own materials and no result. Returns the
/// tone map used.
ToneMap writeCellArrays(const ResultCells& cells, const ToneMapOptions& toneMap,
                        vtkPolyData* output);

/// Port 0 without a radiosity solve (view factors alone): the input's
/// polygons and strips with their cell data.
void writeInputCells(const ResultCells& cells, vtkPolyData* output);

/// What the field data records besides the result.
struct RunRecord {
  std::string strategy;  ///< its table name
  int64_t seed = 0;
  int64_t maxLevel = 0;     ///< 0 for a strategy that does not subdivide
  double memoryMiB = 0.0;   ///< the memory estimate
  double whitePoint = 0.0;  ///< RadiosityColor's
};

/// Port 0's field data: the energy totals, counts, times, flags, the run's
/// record and the convergence and batch histories (vtkHemisphereRadiosity.h).
void writeFieldData(const SolverResult& result, const RunRecord& record, vtkFieldData* fd);

}  // namespace adapter
}  // namespace hemirad

#endif
