// The thermal outputs of vtkHemisphereRadiosity: the view factors (port 2's
// table, port 0's row-sum and sky-factor cell arrays) and the grey-body
// net radiative flux. Private to HemiRad::Filters.
#ifndef HemiRadViewFactors_h
#define HemiRadViewFactors_h

#include <cstdint>
#include <vector>

#include "HemiRadOutput.h"
#include "hemirad/view_factors.h"
#include "vtkType.h"

class vtkPolyData;
class vtkTable;

namespace hemirad {
namespace adapter {

/// The patches (canonical order) of the input cells `cellIds` (empty: all);
/// throws InputError naming a cell id that is no polygon of the input, or
/// one that names two patches (pieces of a parallel run without global ids).
std::vector<uint32_t> viewFactorRows(const GatheredScene& gathered,
                                     const std::vector<vtkIdType>& cellIds);

/// Port 2: the table ViewFactors, a row per factor of this process's cells
/// (columns i and j: input cell ids; F; StdError); port 0: the cell arrays
/// ViewFactorRowSum, ViewFactorRowSumStdError, SkyViewFactor,
/// BackFaceViewFactor (0 for rows not computed) and the field data
/// ViewFactorEntries, ViewFactorRays, ViewFactorSeconds, ViewFactorReciprocal,
/// ViewFactorLargestCorrection.
void writeViewFactors(const ResultCells& cells, const ViewFactorResult& factors,
                      vtkPolyData* output, vtkTable* table);

/// Grey-body mode: the cell array NetRadiativeFlux (W/m^2, B - H, positive
/// leaving the surface) and the field data SurfaceNetPower (W per surface,
/// every process's patches), its tuples in the order of NetPowerSurfaceId.
void writeGreyBody(const ResultCells& cells, vtkPolyData* output);

}  // namespace adapter
}  // namespace hemirad

#endif
