"""Parallel runs of the command line under MPI: each process's piece of the
scene, the result gathered on process 0 or written as one .pvtu."""
import os

from vtkmodules.vtkCommonDataModel import vtkPolyData

from .errors import PipelineError
from .pipeline import to_unstructured_grid


# Parallel runs (mpiexec -n K pvbatch --symmetric .../pvbatch_main.py) -----
#
# Every process reads the scene, keeps a contiguous share of its polygons and
# strips as its piece, and the filter solves the whole scene together (see
# vtkHemisphereRadiosity: each process shoots from its own cells). The result
# is written as one .vtu gathered on process 0, identical in content to the
# serial run's, or as a .pvtu with one piece per process.

def parallel_context():
    """(controller, rank, size); controller is None in a serial run.

    Raises PipelineError under MPI without --symmetric: only process 0 would
    run the script and the filter would wait for the others for ever.
    """
    try:
        from vtkmodules.vtkParallelCore import vtkMultiProcessController
    except ImportError:
        return None, 0, 1
    c = vtkMultiProcessController.GetGlobalController()
    if c is None or c.GetNumberOfProcesses() < 2:
        return None, 0, 1
    try:
        from paraview.modules.vtkRemotingCore import vtkProcessModule
        pm = vtkProcessModule.GetProcessModule()
        if pm is not None and not pm.GetSymmetricMPIMode():
            raise PipelineError("a parallel run of the pipeline needs every process to run it: "
                                "use pvbatch --symmetric")
    except ImportError:
        pass
    return c, c.GetLocalProcessId(), c.GetNumberOfProcesses()


def _share(count, rank, size):
    return count * rank // size, count * (rank + 1) // size


def _cells(cells, first, last):
    """Cells [first, last) of a vtkCellArray as a new vtkCellArray."""
    from vtkmodules.vtkCommonDataModel import vtkCellArray
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
    offsets = vtk_to_numpy(cells.GetOffsetsArray())
    conn = vtk_to_numpy(cells.GetConnectivityArray())
    out = vtkCellArray()
    o = offsets[first:last + 1]
    out.SetData(numpy_to_vtk(o - o[0], deep=1, array_type=cells.GetOffsetsArray().GetDataType()),
                numpy_to_vtk(conn[o[0]:o[-1]].copy(), deep=1,
                             array_type=cells.GetConnectivityArray().GetDataType()))
    return out


def _rows(arrays_and_ranges, like):
    """A new array like `like` (name, type, components) holding, in order, the
    tuples [start, start + n) of each (array, start, n)."""
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
    import numpy
    parts = [vtk_to_numpy(a).reshape(a.GetNumberOfTuples(), -1)[start:start + n]
             for a, start, n in arrays_and_ranges]
    out = numpy_to_vtk(numpy.ascontiguousarray(numpy.concatenate(parts)), deep=1,
                       array_type=like.GetDataType())
    out.SetName(like.GetName())
    return out


def piece_of(surface, rank, size):
    """Process `rank`'s piece: a contiguous share of the polygons and of the
    strips (vertex and line cells, which the filter drops, are left out), with
    their cell data, on the whole point set (points are not copied)."""
    nv, nl = surface.GetNumberOfVerts(), surface.GetNumberOfLines()
    npo, nst = surface.GetNumberOfPolys(), surface.GetNumberOfStrips()
    p0, p1 = _share(npo, rank, size)
    s0, s1 = _share(nst, rank, size)
    piece = vtkPolyData()
    piece.SetPoints(surface.GetPoints())
    piece.GetPointData().PassData(surface.GetPointData())
    piece.GetFieldData().PassData(surface.GetFieldData())
    piece.SetPolys(_cells(surface.GetPolys(), p0, p1))
    piece.SetStrips(_cells(surface.GetStrips(), s0, s1))
    cd = surface.GetCellData()
    for i in range(cd.GetNumberOfArrays()):
        a = cd.GetArray(i)
        if a is None:
            raise PipelineError("cell array '%s' is not numeric: a parallel run cannot split it"
                                % cd.GetAbstractArray(i).GetName())
        piece.GetCellData().AddArray(
            _rows([(a, nv + nl + p0, p1 - p0), (a, nv + nl + npo + s0, s1 - s0)], a))
    return piece


def gather_result(controller, surface, result, tag=4711):
    """On process 0: the whole result, cells in the serial order (all polygons,
    then all strips, as the filter outputs them) on the surface's own points;
    None elsewhere. `result` is this process's filter output for piece_of()."""
    rank, size = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
    if rank != 0:
        controller.Send(result, 0, tag)
        return None
    pieces = [result] + [controller.ReceiveDataObject(r, tag) for r in range(1, size)]
    full = vtkPolyData()
    full.SetPoints(surface.GetPoints())
    full.GetPointData().PassData(surface.GetPointData())
    full.GetFieldData().PassData(result.GetFieldData())
    full.SetPolys(surface.GetPolys())
    full.SetStrips(surface.GetStrips())
    cd = result.GetCellData()
    for i in range(cd.GetNumberOfArrays()):
        a = cd.GetArray(i)
        arrays = [p.GetCellData().GetArray(a.GetName()) for p in pieces]
        polys = [(x, 0, p.GetNumberOfPolys()) for x, p in zip(arrays, pieces)]
        strips = [(x, p.GetNumberOfPolys(), p.GetNumberOfStrips()) for x, p in zip(arrays, pieces)]
        full.GetCellData().AddArray(_rows(polys + strips, a))
    full.GetCellData().SetActiveScalars("Radiosity")
    return full


def write_pvtu(result, path, controller=None):
    """Each process writes its piece; process 0 also writes the .pvtu that
    lists them (VTK's parallel XML writer, inline binary as write_vtu)."""
    from vtkmodules.vtkIOParallelXML import vtkXMLPUnstructuredGridWriter
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    rank = controller.GetLocalProcessId() if controller else 0
    size = controller.GetNumberOfProcesses() if controller else 1
    writer = vtkXMLPUnstructuredGridWriter()
    writer.SetFileName(path)
    writer.SetInputData(to_unstructured_grid(result))
    writer.SetNumberOfPieces(size)
    writer.SetStartPiece(rank)
    writer.SetEndPiece(rank)
    if controller:
        writer.SetController(controller)
    writer.SetDataModeToBinary()
    writer.SetCompressorTypeToZLib()
    if not writer.Write():
        raise PipelineError("cannot write '%s'" % path)
