"""Parallel runs of the command line under MPI: each process's piece of the
scene, the result gathered on process 0 or written as one .pvtu."""
import os
import sys

import numpy
from vtkmodules.vtkCommonDataModel import vtkPolyData

from .atomic import (install, prepare_target, remove_quietly, run_vtk_writer, temporary_beside,
                     write_atomically)
from .errors import PipelineError
from .pipeline import patch_relative_errors, to_unstructured_grid


# Parallel runs (mpiexec -n K pvbatch --symmetric .../pvbatch_main.py) -----
#
# Every process reads the scene, keeps a contiguous share of its polygons and
# strips as its piece, and the filter solves the whole scene together (see
# vtkHemisphereRadiosity: each process shoots from its own cells). The result
# is written as one .vtu gathered on process 0, identical in content to the
# serial run's, or as a .pvtu with one piece per process.

def _global_controller():
    try:
        from vtkmodules.vtkParallelCore import vtkMultiProcessController
    except ImportError:
        return None
    return vtkMultiProcessController.GetGlobalController()


def process_count():
    """The number of MPI processes (1 in a serial run), without the checks of
    parallel_context."""
    c = _global_controller()
    return c.GetNumberOfProcesses() if c is not None else 1


def local_rank():
    """This process's rank under MPI (0 in a serial run)."""
    c = _global_controller()
    return c.GetLocalProcessId() if c is not None else 0


def parallel_context():
    """(controller, rank, size); controller is None in a serial run.

    Raises PipelineError under MPI without --symmetric: only process 0 would
    run the script and the filter would wait for the others for ever.
    """
    c = _global_controller()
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
    ids = cd.GetGlobalIds()
    if ids is not None:  # the attribute, not only the array: the filter names cells by it
        piece.GetCellData().SetGlobalIds(piece.GetCellData().GetArray(ids.GetName()))
    return piece


def with_global_ids(surface):
    """`surface` with a GlobalIds cell attribute (each cell's index), added to
    a shallow copy when it has none: a parallel run's view factors name cells
    by it."""
    if surface.GetCellData().GetGlobalIds() is not None:
        return surface
    from vtkmodules.vtkCommonCore import vtkIdTypeArray
    copy = vtkPolyData()
    copy.ShallowCopy(surface)
    copy.GetCellData().ShallowCopy(surface.GetCellData())
    ids = vtkIdTypeArray()
    ids.SetName("GlobalIds")
    ids.SetNumberOfValues(surface.GetNumberOfCells())
    for i in range(surface.GetNumberOfCells()):
        ids.SetValue(i, i)
    copy.GetCellData().SetGlobalIds(ids)
    return copy


def _on_process_0(controller, data, tag):
    """On process 0: every process's `data` (a VTK data object), in process
    order; None on the others, which send theirs."""
    if controller.GetLocalProcessId() != 0:
        controller.Send(data, 0, tag)
        return None
    others = range(1, controller.GetNumberOfProcesses())
    return [data] + [controller.ReceiveDataObject(r, tag) for r in others]


def gather_table(controller, table, tag=4713):
    """On process 0: every process's ViewFactors table, rows concatenated in
    process order; None elsewhere."""
    from vtkmodules.vtkCommonDataModel import vtkTable
    tables = _on_process_0(controller, table, tag)
    if tables is None:
        return None
    full = vtkTable()
    for c in range(table.GetNumberOfColumns()):
        name = table.GetColumnName(c)
        column = table.GetColumn(c).NewInstance()
        column.SetName(name)
        for t in tables:
            part = t.GetColumnByName(name)
            for k in range(part.GetNumberOfTuples()):
                column.InsertNextTuple(part.GetTuple(k))
        full.AddColumn(column)
    return full


def gather_result(controller, surface, result, settings=None, tag=4711):
    """On process 0: the whole result, cells in the serial order (all polygons,
    then all strips, as the filter outputs them) on the surface's own points,
    and with settings["smooth_shading"] its point data for smooth shading
    (vtkRadiositySmoothShading over the whole result, as a serial run has
    it); None elsewhere. `result` is this process's filter output for
    piece_of()."""
    pieces = _on_process_0(controller, result, tag)
    if pieces is None:
        return None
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
    if settings and settings["smooth_shading"]:
        from .HemiRadFilters import vtkRadiositySmoothShading
        smooth = vtkPolyData()
        vtkRadiositySmoothShading.Smooth(full, settings["crease_angle"], smooth)
        return smooth
    return full


def patch_totals(controller, result, tag=4712):
    """On process 0: (patches of every process, their relative errors
    (pipeline.patch_relative_errors), all processes' together), for the
    summary line of a .pvtu run, where each process keeps its own piece;
    None elsewhere. Collective."""
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
    from vtkmodules.vtkCommonCore import vtkDoubleArray
    mine = numpy.concatenate([[result.GetNumberOfCells()], patch_relative_errors(result)])
    if controller is None:
        return int(mine[0]), mine[1:]
    if controller.GetLocalProcessId() != 0:
        controller.Send(numpy_to_vtk(mine, deep=1), 0, tag)
        return None
    parts = [mine]
    for r in range(1, controller.GetNumberOfProcesses()):
        received = vtkDoubleArray()
        controller.Receive(received, r, tag)
        parts.append(vtk_to_numpy(received).copy())
    return int(sum(p[0] for p in parts)), numpy.concatenate([p[1:] for p in parts])


def write_pvtu(result, path, controller=None):
    """Each process writes its piece (<name without .pvtu>_<process>.vtu,
    VTK's naming, inline binary as write_vtu) and process 0 the .pvtu that
    lists them, atomically: every piece goes to a temporary file beside it;
    only when every process has written its piece are they renamed into
    place, and then the .pvtu is written (hemirad.atomic). A reader sees
    the old .pvtu or the new one, each piece complete; only a failure
    between the pieces' renames and the .pvtu's leaves the old .pvtu with
    new pieces. Raises PipelineError naming the file and the cause (on
    process 0 also when another process failed: that one says why)."""
    rank = controller.GetLocalProcessId() if controller else 0
    size = controller.GetNumberOfProcesses() if controller else 1
    grid = to_unstructured_grid(result)
    piece = _piece_path(path, rank)
    temporary, error, moved = None, None, False
    try:
        temporary, error = _stage_piece(grid, piece)
        # _all_ok is collective and answers alike everywhere: every process
        # takes the same branches.
        if _all_ok(controller, error is None):
            error = _attempt(lambda: install(piece, temporary, os.path.realpath(piece)))
            moved = _all_ok(controller, error is None)
    finally:
        if temporary:
            remove_quietly(temporary)
    if error:
        raise error
    if rank == 0 and not moved:
        raise PipelineError("cannot write '%s': another process could not write its piece" % path)
    if rank == 0:
        write_atomically(path, lambda temporary: _write_summary(grid, path, size, temporary))


def _piece_path(path, rank):
    return "%s_%d.vtu" % (os.path.splitext(path)[0], rank)


def _stage_piece(grid, piece):
    """(temporary file holding this process's piece, None), or (None or the
    temporary file, PipelineError)."""
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter
    try:
        target = prepare_target(piece)
        if os.path.exists(target) and not os.path.isfile(target):
            raise PipelineError("cannot write '%s': not a regular file" % piece)
        temporary = temporary_beside(piece, target)
    except PipelineError as e:
        return None, e
    writer = vtkXMLUnstructuredGridWriter()
    writer.SetInputData(grid)
    writer.SetDataModeToBinary()
    writer.SetCompressorTypeToZLib()
    return temporary, _attempt(lambda: run_vtk_writer(writer, temporary, piece))


#: numpy's dtype (kind, bytes) -> the VTK XML type name.
_XML_TYPES = {("f", 4): "Float32", ("f", 8): "Float64", ("i", 1): "Int8", ("u", 1): "UInt8",
              ("i", 2): "Int16", ("u", 2): "UInt16", ("i", 4): "Int32", ("u", 4): "UInt32",
              ("i", 8): "Int64", ("u", 8): "UInt64"}


def _write_summary(grid, path, pieces, temporary):
    """The .pvtu of `pieces` pieces of data like `grid` (VTK's parallel
    unstructured grid format: the arrays' names, types and components, and
    the piece files; the data is in the pieces)."""
    import xml.etree.ElementTree as ET
    root = ET.Element("VTKFile", type="PUnstructuredGrid", version="0.1",
                      byte_order="LittleEndian" if sys.byteorder == "little" else "BigEndian",
                      header_type="UInt32", compressor="vtkZLibDataCompressor")
    top = ET.SubElement(root, "PUnstructuredGrid", GhostLevel="0")
    for tag, data in (("PPointData", grid.GetPointData()), ("PCellData", grid.GetCellData())):
        element = ET.SubElement(top, tag, _active_attributes(data))
        for i in range(data.GetNumberOfArrays()):
            _array_element(element, data.GetAbstractArray(i))
    points = grid.GetPoints()
    if points is not None:
        _array_element(ET.SubElement(top, "PPoints"), points.GetData(), "Points")
    for r in range(pieces):
        ET.SubElement(top, "Piece", Source=os.path.basename(_piece_path(path, r)))
    ET.indent(root)
    ET.ElementTree(root).write(temporary, encoding="utf-8", xml_declaration=True)


def _active_attributes(data):
    """{"Scalars": name, ...} of the active attributes of point or cell data."""
    out = {}
    for kind in ("Scalars", "Vectors", "Normals", "Tensors", "TCoords"):
        a = getattr(data, "Get" + kind)()
        if a is not None and a.GetName():
            out[kind] = a.GetName()
    return out


def _array_element(parent, array, name=None):
    import xml.etree.ElementTree as ET
    from vtkmodules.util.numpy_support import get_numpy_array_type
    if array.IsA("vtkStringArray"):
        kind = "String"
    else:
        dtype = numpy.dtype(get_numpy_array_type(array.GetDataType()))
        kind = _XML_TYPES[(dtype.kind if dtype.kind != "b" else "u", dtype.itemsize)]
    ET.SubElement(parent, "PDataArray", type=kind, Name=name or array.GetName() or "",
                  NumberOfComponents=str(array.GetNumberOfComponents()))


def any_process(controller, flag):
    """True on every process when `flag` is true on any (collective; `flag`
    itself in a serial run, controller None)."""
    if controller is None:
        return flag
    return _all_reduce(controller, 1 if flag else 0, "MAX_OP") == 1


def _all_ok(controller, ok):
    """True on every process when `ok` is true on every process (collective)."""
    if controller is None:
        return ok
    return _all_reduce(controller, 1 if ok else 0, "MIN_OP") == 1


def _all_reduce(controller, value, op):
    from vtkmodules.vtkCommonCore import vtkIntArray
    from vtkmodules.vtkParallelCore import vtkCommunicator
    mine, out = vtkIntArray(), vtkIntArray()
    mine.InsertNextValue(value)
    controller.AllReduce(mine, out, getattr(vtkCommunicator, op))
    return out.GetValue(0)


def _attempt(step):
    """Runs step(); returns its PipelineError, or None."""
    try:
        step()
    except PipelineError as e:
        return e
    return None
