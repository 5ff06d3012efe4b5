// The scene of a solve in a canonical patch order, gathered from every process
// of a parallel run (vtkMultiProcessController), and the sum over processes
// the engine's Distribution needs. Private to HemiRad::Filters.
//
// Patch order: the engine keys random streams and ray counts by patch index,
// so the index of a patch must not depend on how the mesh is split or in
// which order its cells come. Patches are therefore sorted by a key of their
// own: the cell's vertex count, vertex mean and Newell normal (both summed
// from its lexicographically smallest vertex on, in its own point order),
// its materials and SurfaceId; exact duplicates are ordered by their global
// id (the GlobalIds cell attribute or a "GlobalCellIds" array) when the input
// has one, then by process and position. A serial run uses the same order, so
// a parallel run equals it to rounding.
#ifndef HemiRadDistributed_h
#define HemiRadDistributed_h

#include <functional>
#include <string>
#include <vector>

#include "HemiRadSceneBuilder.h"

class vtkMultiProcessController;
class vtkPolyData;

namespace hemirad {
namespace adapter {

/// Which optional input arrays this process's piece has (they must agree
/// between the processes that have cells).
struct PieceArrays {
  bool reflectance = false;
  bool emission = false;
};

struct GatheredScene {
  /// Every process's patches in canonical order (description, and in
  /// patchCell the label of each: global id when present, else the cell id
  /// in its own process's piece).
  BuiltScene scene;
  std::vector<char> owned;  ///< patches this process shoots (its own cells)
  /// Canonical patch of each of this process's patches (`local` order, its
  /// output cells); kNoPatch for a ghost cell that matches no patch.
  std::vector<uint32_t> outputPatch;
  size_t unmatchedGhosts = 0;
};

/// Gathers `local` (this process's piece, every polygon and strip) from all
/// processes of `controller` (nullptr or one process: this piece alone) and
/// orders it canonically. Cells flagged DUPLICATECELL in the ghost array are
/// copies of another process's cells: not sent, mapped to their original by
/// key. Collective; throws InputError on every process alike when the pieces
/// disagree on the material arrays.
GatheredScene gatherScene(vtkMultiProcessController* controller, vtkPolyData* input,
                          const BuiltScene& local, const PieceArrays& arrays);

/// The engine's sum over processes: gathered on process 0, summed there in
/// rank order, broadcast, so that every process gets the same bits.
std::function<void(double*, size_t)> sumOverProcesses(vtkMultiProcessController* controller);

/// The view factors' exchange (ViewFactorDistribution::concatenate): every
/// process's values in rank order, to every process.
std::function<std::vector<double>(const std::vector<double>&)> concatenateOverProcesses(
    vtkMultiProcessController* controller);

/// Collective: empty on every process when `localError` is empty everywhere,
/// else "process R: <its error>" of the lowest process R with an error.
std::string firstError(vtkMultiProcessController* controller, const std::string& localError);

}  // namespace adapter
}  // namespace hemirad

#endif
