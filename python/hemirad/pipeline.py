"""The batch pipeline behind ``./run.sh`` and ``pvpython -m hemirad``.

read a mesh (or make the Cornell box) -> vtkHemisphereRadiosity -> write a
VTU (polydata as an unstructured grid, cell and field data kept) -> optional
PNG rendering. Every step is a plain function usable from a script.
"""
import os
import sys
import time

from vtkmodules.vtkCommonCore import vtkCommand, vtkPoints, vtkUnsignedCharArray
from vtkmodules.vtkCommonDataModel import vtkPolyData, vtkUnstructuredGrid
from vtkmodules.vtkFiltersCore import vtkAppendFilter
from vtkmodules.vtkFiltersGeometry import vtkDataSetSurfaceFilter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING

from . import materials
from .HemiRadFilters import vtkCornellBoxSource, vtkHemisphereRadiosity

READERS = {
    ".vtp": ("vtkmodules.vtkIOXML", "vtkXMLPolyDataReader"),
    ".vtu": ("vtkmodules.vtkIOXML", "vtkXMLUnstructuredGridReader"),
    ".vtk": ("vtkmodules.vtkIOLegacy", "vtkDataSetReader"),
    ".stl": ("vtkmodules.vtkIOGeometry", "vtkSTLReader"),
    ".ply": ("vtkmodules.vtkIOPLY", "vtkPLYReader"),
    ".obj": ("vtkmodules.vtkIOGeometry", "vtkOBJReader"),
    ".vtm": ("vtkmodules.vtkIOXML", "vtkXMLMultiBlockDataReader"),
    ".vtpc": ("vtkmodules.vtkIOXML", "vtkXMLPartitionedDataSetCollectionReader"),
}


class PipelineError(RuntimeError):
    """A problem with the user's input or options, reported without a traceback."""


def read_surface(path, surface_array="SurfaceId"):
    """Reads a mesh file and returns its surface as vtkPolyData.

    Surfaces for materials (see :mod:`hemirad.materials`): an .obj file's
    usemtl materials (or g groups) and a multiblock (.vtm) or partitioned
    data set collection's (.vtpc) blocks become the integer cell array
    `surface_array` with their names in the field array SurfaceNames; blocks
    are merged into one vtkPolyData.
    """
    ext = os.path.splitext(path)[1].lower()
    if ext not in READERS:
        raise PipelineError("cannot read '%s': the extension must be one of %s"
                            % (path, " ".join(sorted(READERS))))
    if not os.path.isfile(path):
        raise PipelineError("no such file: '%s'" % path)
    module, cls = READERS[ext]
    reader = getattr(__import__(module, fromlist=[cls]), cls)()
    reader.SetFileName(path)
    errors = _collect(reader, vtkCommand.ErrorEvent)
    reader.Update()
    data = reader.GetOutputDataObject(0)
    if errors or data is None:
        hint = ""
        if ext in (".vtp", ".vtu") and _has_appended_data(path):
            hint = (" (a known problem of ParaView 5.11 with Debian 12's expat: XML files with"
                    " appended data do not parse; save the file with binary or ascii data mode)")
        raise PipelineError("cannot read '%s': %s%s" % (
            path, _strip_vtk_prefix(errors[-1]) if errors else "no data", hint))
    if data.IsA("vtkCompositeDataSet"):
        try:
            return materials.merge_blocks(data, surface_array)
        except materials.MaterialError as e:
            raise PipelineError("'%s': %s" % (path, e)) from None
    if isinstance(data, vtkPolyData):
        if ext == ".obj":
            materials.obj_surfaces(data, path, surface_array)
        return data
    # Any other data set: radiosity lives on its boundary surface.
    surface = vtkDataSetSurfaceFilter()
    surface.SetInputData(data)
    surface.Update()
    return surface.GetOutput()


def _has_appended_data(path):
    with open(path, "rb") as f:
        return b"<AppendedData" in f.read(1 << 20)


def cornell_box(resolution=8):
    src = vtkCornellBoxSource()
    src.SetResolution(resolution)
    src.Update()
    return src.GetOutput()


def _collect(obj, event):
    """Observes error or warning events of a VTK object; returns the message list."""
    messages = []

    def on_event(caller, ev, calldata=None):
        messages.append(str(calldata).strip() if calldata is not None else ev)

    obj.AddObserver(event, calldata_type(VTK_STRING)(on_event))
    return messages


# Strategy names (ARCHITECTURE.md) and their vtkHemisphereRadiosity values.
STRATEGIES = {"Uniform": 0, "LocalDensity": 1, "GlobalDensity": 2, "GlobalDensityDynamic": 3,
              "VisibleSurface": 4, "VisibleSurfaceNeighbours": 5, "VisibleSurfaceDynamic": 6,
              "Auto": 7}
SUBDIVISIONS = {"Regular": 0, "Adaptive": 1}
ALLOCATIONS = {"Projected": 0, "PerLeaf": 1}


def solve(surface, rays=1000000, seed=0, threshold=1e-3, max_iterations=1000, batches=8,
          threads=0, two_sided=False, reflectance_array="Reflectance",
          emission_array="Emission", surface_array="SurfaceId", default_reflectance=0.5,
          strategy="Uniform", subdivision="Adaptive", max_level=3, uniform_fraction=0.2,
          progress=None, allocation="Projected", density_threshold=1.0):
    """Runs vtkHemisphereRadiosity on a vtkPolyData.

    Returns (output polydata, warnings list). Raises PipelineError with the
    filter's message when it rejects the input. (hemirad.solve is the same
    with the statistics as a dict and the Hemispheres port.)
    """
    out, _, warnings = solve_with_glyphs(
        surface, rays=rays, seed=seed, threshold=threshold, max_iterations=max_iterations,
        batches=batches, threads=threads, two_sided=two_sided,
        reflectance_array=reflectance_array, emission_array=emission_array,
        surface_array=surface_array, default_reflectance=default_reflectance,
        strategy=strategy, subdivision=subdivision, max_level=max_level,
        uniform_fraction=uniform_fraction, progress=progress, allocation=allocation,
        density_threshold=density_threshold)
    return out, warnings


def solve_with_glyphs(surface, rays=1000000, seed=0, threshold=1e-3, max_iterations=1000,
                      batches=8, threads=0, two_sided=False, reflectance_array="Reflectance",
                      emission_array="Emission", surface_array="SurfaceId",
                      default_reflectance=0.5, strategy="Uniform", subdivision="Adaptive",
                      max_level=3, uniform_fraction=0.2, progress=None, allocation="Projected",
                      density_threshold=1.0, glyph_count=4, glyph_patch_ids=None,
                      glyph_scale=0.5):
    """solve() that also returns the Hemispheres port: (output, hemispheres, warnings)."""
    f = vtkHemisphereRadiosity()
    f.SetInputData(surface)
    f.SetRays(int(rays))
    f.SetSeed(int(seed))
    f.SetConvergenceThreshold(threshold)
    f.SetMaxIterations(int(max_iterations))
    f.SetBatches(int(batches))
    f.SetNumberOfThreads(int(threads))
    f.SetTwoSided(bool(two_sided))
    f.SetReflectanceArrayName(reflectance_array)
    f.SetEmissionArrayName(emission_array)
    f.SetSurfaceIdArrayName(surface_array)
    f.SetDefaultReflectance(default_reflectance)
    if strategy not in STRATEGIES:
        raise PipelineError("unknown strategy '%s'; one of %s" % (strategy, ", ".join(STRATEGIES)))
    if subdivision not in SUBDIVISIONS:
        raise PipelineError("unknown subdivision '%s'; Regular or Adaptive" % subdivision)
    f.SetStrategy(STRATEGIES[strategy])
    f.SetSubdivision(SUBDIVISIONS[subdivision])
    if allocation not in ALLOCATIONS:
        raise PipelineError("unknown allocation '%s'; Projected or PerLeaf" % allocation)
    f.SetAllocation(ALLOCATIONS[allocation])
    f.SetMaxLevel(int(max_level))
    f.SetUniformFraction(uniform_fraction)
    f.SetDensityThreshold(density_threshold)
    f.SetGlyphCount(int(glyph_count))
    f.SetGlyphScale(glyph_scale)
    ids = list(glyph_patch_ids or [])
    f.SetNumberOfGlyphPatchIds(len(ids))
    for i, v in enumerate(ids):
        f.SetGlyphPatchId(i, int(v))
    errors = _collect(f, vtkCommand.ErrorEvent)
    warnings = _collect(f, vtkCommand.WarningEvent)
    if progress:
        f.AddObserver(vtkCommand.ProgressEvent,
                      lambda caller, ev: progress(caller.GetProgress(), caller.GetProgressText()))
    f.Update()
    if errors:
        raise PipelineError(_strip_vtk_prefix(errors[0]))
    out = vtkPolyData()
    out.ShallowCopy(f.GetOutput(0))
    glyphs = vtkPolyData()
    glyphs.ShallowCopy(f.GetOutput(1))
    return out, glyphs, [_strip_vtk_prefix(w) for w in warnings]


def _strip_vtk_prefix(message):
    # VTK prefixes "ERROR: In file, line N\nvtkClass (0x...): " to messages.
    lines = message.strip().splitlines()
    last = lines[-1] if lines else message
    return last.split("): ", 1)[1] if "): " in last else last


def to_unstructured_grid(polydata):
    """The same cells, points, cell/point data and field data as a vtkUnstructuredGrid."""
    if polydata.GetNumberOfCells() == 0:
        # vtkAppendFilter leaves an empty grid without cell arrays, which the
        # XML writer's inline mode dereferences: build a valid empty grid.
        grid = vtkUnstructuredGrid()
        grid.SetPoints(polydata.GetPoints() or vtkPoints())
        grid.Allocate(0)
        grid.SetFieldData(polydata.GetFieldData())
        return grid
    append = vtkAppendFilter()
    append.AddInputData(polydata)
    append.Update()
    grid = append.GetOutput()
    grid.SetFieldData(polydata.GetFieldData())
    return grid


def write_vtu(polydata, path):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    writer = vtkXMLUnstructuredGridWriter()
    writer.SetFileName(path)
    writer.SetInputData(to_unstructured_grid(polydata))
    # Inline binary, not appended: Debian 12's expat security update (reparse
    # deferral) breaks ParaView 5.11's reading of appended XML data, so files
    # in appended mode would not open in ParaView on such machines.
    writer.SetDataModeToBinary()
    writer.SetCompressorTypeToZLib()
    if not writer.Write():
        raise PipelineError("cannot write '%s'" % path)


def write_vtp(polydata, path):
    """Writes a vtkPolyData as .vtp, inline binary (see write_vtu)."""
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    writer = vtkXMLPolyDataWriter()
    writer.SetFileName(path)
    writer.SetInputData(polydata)
    writer.SetDataModeToBinary()
    writer.SetCompressorTypeToZLib()
    if not writer.Write():
        raise PipelineError("cannot write '%s'" % path)


# --- Parallel runs (mpiexec -n K pvbatch --symmetric .../pvbatch_main.py) -----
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


def field_value(data, name, component=None):
    a = data.GetFieldData().GetAbstractArray(name)
    if a is None:
        return None
    if a.IsA("vtkStringArray"):
        return a.GetValue(0)
    if component is None and a.GetNumberOfComponents() > 1:
        return tuple(a.GetComponent(0, c) for c in range(a.GetNumberOfComponents()))
    return a.GetComponent(0, component or 0)


def field_values(data):
    """Every field-data array of `data` as {name: value}: a string, an int
    (integer arrays), a float, a tuple (one tuple of several components), or
    a numpy array (arrays of several tuples, e.g. a per-iteration history)."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    out = {}
    fd = data.GetFieldData()
    for i in range(fd.GetNumberOfArrays()):
        a = fd.GetAbstractArray(i)
        name = a.GetName()
        if name is None:
            continue
        if a.IsA("vtkStringArray"):
            values = [a.GetValue(j) for j in range(a.GetNumberOfValues())]
            out[name] = values[0] if len(values) == 1 else values
            continue
        if not a.IsA("vtkDataArray") or a.GetNumberOfTuples() == 0:
            continue
        v = vtk_to_numpy(a)
        if a.GetNumberOfTuples() > 1:
            out[name] = v.copy()
            continue
        cast = int if v.dtype.kind in "iub" else float
        row = [cast(x) for x in v.reshape(-1)]
        out[name] = row[0] if len(row) == 1 else tuple(row)
    return out


def summary(data, seconds=None):
    """One line: patches, rays, iterations, seconds, energy balance."""
    emitted = sum(field_value(data, "TotalEmittedPower") or (0, 0, 0))
    unshot = sum(field_value(data, "UnshotPower") or (0, 0, 0))
    return ("%d patches, %d transport rays, %d iterations, %.2f s solve%s, "
            "unshot %.2e of emitted, energy balance error %.1e, strategy %s, seed %d%s" % (
                data.GetNumberOfCells(), field_value(data, "TransportRays"),
                field_value(data, "Iterations"), field_value(data, "SolveSeconds"),
                "" if seconds is None else " (%.2f s total)" % seconds,
                unshot / emitted if emitted > 0 else 0.0,
                field_value(data, "EnergyBalanceError"), field_value(data, "Strategy"),
                field_value(data, "Seed"),
                "" if field_value(data, "Converged") else " (not converged)"))


def tone_map(polydata, exposure=None):
    """sRGB colours (unsigned char, 3 components) of Radiosity.

    exposure None: radiosity is scaled so that the 90th percentile of the
    non-emitting patches' luminance maps to 0.8, then gamma-encoded.
    """
    rad = polydata.GetCellData().GetArray("Radiosity")
    emi = polydata.GetCellData().GetArray("Emission")
    n = rad.GetNumberOfTuples()
    if exposure is None:
        lum = sorted(sum(rad.GetTuple3(i)) / 3.0 for i in range(n)
                     if emi is None or max(emi.GetTuple3(i)) == 0.0)
        ref = lum[int(0.9 * (len(lum) - 1))] if lum else 0.0
        exposure = 0.8 / ref if ref > 0 else 1.0
    colors = vtkUnsignedCharArray()
    colors.SetName("RadiosityColor")
    colors.SetNumberOfComponents(3)
    colors.SetNumberOfTuples(n)
    for i in range(n):
        rgb = []
        for c in rad.GetTuple3(i):
            v = min(1.0, max(0.0, c * exposure))
            v = 12.92 * v if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055
            rgb.append(int(round(255 * v)))
        colors.SetTuple3(i, *rgb)
    return colors


def render_png(polydata, path, size=(800, 800), camera=None, exposure=None, glyphs=None):
    """Renders the radiosity colours to a PNG (needs a display: use xvfb-run).

    camera: dict(position=, focal_point=, view_up=, view_angle=) or None for
    a camera that frames the whole surface from 30 degrees to the side and
    20 degrees above its +z view. glyphs: the Hemispheres port, drawn on top
    coloured by Density (blue = sparse, red = dense), or None.
    """
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.vtkRenderingCore import (vtkActor, vtkPolyDataMapper, vtkRenderer,
                                             vtkRenderWindow, vtkWindowToImageFilter)
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (registers the OpenGL backend)

    shown = vtkPolyData()
    shown.ShallowCopy(polydata)
    shown.GetCellData().AddArray(tone_map(polydata, exposure))
    shown.GetCellData().SetActiveScalars("RadiosityColor")
    mapper = vtkPolyDataMapper()
    mapper.SetInputData(shown)
    mapper.SetScalarModeToUseCellData()
    mapper.SetColorModeToDirectScalars()
    actor = vtkActor()
    actor.SetMapper(mapper)
    # Radiosity is the exitance itself: show it unlit.
    actor.GetProperty().LightingOff()
    ren = vtkRenderer()
    ren.AddActor(actor)
    if glyphs is not None and glyphs.GetNumberOfCells() > 0:
        ren.AddActor(_glyph_actor(glyphs))
    ren.SetBackground(0.0, 0.0, 0.0)
    win = vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(*size)
    win.AddRenderer(ren)
    cam = ren.GetActiveCamera()
    if camera:
        cam.SetPosition(*camera["position"])
        cam.SetFocalPoint(*camera["focal_point"])
        cam.SetViewUp(*camera.get("view_up", (0, 1, 0)))
        cam.SetViewAngle(camera.get("view_angle", 30.0))
        ren.ResetCameraClippingRange()
    else:
        ren.ResetCamera()
        cam.Azimuth(30.0)
        cam.Elevation(20.0)
        cam.OrthogonalizeViewUp()
        ren.ResetCamera()
    win.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.ReadFrontBufferOff()
    grab.Update()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()


def _glyph_actor(glyphs):
    """The hemisphere glyphs coloured by Density, lit, with their edges."""
    from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper
    mapper = vtkPolyDataMapper()
    mapper.SetInputData(glyphs)
    dens = glyphs.GetCellData().GetArray("Density")
    if dens is not None:
        mapper.SetScalarModeToUseCellFieldData()
        mapper.SelectColorArray("Density")
        lo, hi = dens.GetRange()
        mapper.SetScalarRange(lo, hi if hi > lo else lo + 1.0)
        lut = mapper.GetLookupTable()
        lut.SetHueRange(0.667, 0.0)
        lut.Build()
        mapper.ScalarVisibilityOn()
    actor = vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().EdgeVisibilityOn()
    actor.GetProperty().SetEdgeColor(0.1, 0.1, 0.1)
    return actor


HISTORY = "ConvergenceHistory"
BATCH_HISTORY = "BatchHistory"


def plot_convergence(result, path):
    """Plots unshot power and the estimated error against iterations and time.

    Needs the filter's per-iteration history in the field data (see README,
    "Convergence plot"): `ConvergenceHistory`, one tuple per iteration of
    every batch in order, components (batch, iteration, transport rays so
    far, seconds since the solve started, unshot / emitted power), and
    `BatchHistory`, one tuple per batch, components (batch, transport rays
    so far, seconds, estimated relative error of Radiosity over the batches
    done so far, NaN for the first). Raises PipelineError when they are absent.
    """
    import numpy as np
    fd = result.GetFieldData()
    hist = fd.GetArray(HISTORY)
    if hist is None or hist.GetNumberOfComponents() < 5 or hist.GetNumberOfTuples() == 0:
        raise PipelineError(
            "no convergence plot: the filter's output has no %s field array (per-iteration "
            "unshot power and time); this build of vtkHemisphereRadiosity does not record one"
            % HISTORY)
    from vtkmodules.util.numpy_support import vtk_to_numpy
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    h = vtk_to_numpy(hist).reshape(hist.GetNumberOfTuples(), -1)
    if not np.isfinite(h[:, :4]).all():
        raise PipelineError("%s has non-finite values" % HISTORY)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    for b in np.unique(h[:, 0]):
        m = h[:, 0] == b
        ax1.semilogy(h[m, 1], np.maximum(h[m, 4], 1e-16), lw=1,
                     label="batch %d" % (b + 1) if b < 3 else None)
    ax1.set_xlabel("iteration")
    ax1.set_ylabel("unshot / emitted power")
    ax1.set_title("Unshot power per batch")
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend(fontsize=8)
    ax2.semilogy(h[:, 3], np.maximum(h[:, 4], 1e-16), ".", ms=2, label="unshot / emitted")
    bh = fd.GetArray(BATCH_HISTORY)
    if bh is not None and bh.GetNumberOfComponents() >= 4 and bh.GetNumberOfTuples() > 0:
        b = vtk_to_numpy(bh).reshape(bh.GetNumberOfTuples(), -1)
        ok = np.isfinite(b[:, 3]) & (b[:, 3] > 0)
        ax2.semilogy(b[ok, 2], b[ok, 3], "o-", label="estimated relative error")
    ax2.set_xlabel("time (s)")
    ax2.set_title("Against time")
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend(fontsize=8)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=80)
    plt.close(fig)


# The Cornell data set's camera (metres), field of view about 39.3 degrees.
CORNELL_CAMERA = dict(position=(0.278, 0.273, -0.800), focal_point=(0.278, 0.273, 0.0),
                      view_up=(0, 1, 0), view_angle=39.3)


class ProgressBar:
    """A one-line progress bar on stderr (only when it is a terminal)."""

    def __init__(self, stream=sys.stderr):
        self.stream = stream
        self.enabled = stream.isatty()
        self.last = -1

    def __call__(self, fraction, text):
        if not self.enabled:
            return
        pct = int(100 * fraction)
        if pct == self.last:
            return
        self.last = pct
        bar = "#" * (pct // 4)
        self.stream.write("\r[%-25s] %3d%% %s" % (bar, pct, text or ""))
        self.stream.flush()

    def done(self):
        if self.enabled and self.last >= 0:
            self.stream.write("\n")


def run(args):
    """Runs the pipeline for parsed command-line arguments; returns the exit status.

    Under MPI (pvbatch --symmetric) every process solves its piece of the
    scene; -o X.vtu gathers the result on process 0, -o X.pvtu writes one
    piece per process.
    """
    start = time.time()
    opt = lambda name, default=None: getattr(args, name, default)  # noqa: E731
    controller, rank, size = parallel_context()
    if args.scene:
        surface = read_surface(args.scene, args.surface_array)
        camera = None
    else:
        surface = cornell_box(args.resolution)
        camera = CORNELL_CAMERA
    if opt("materials"):
        try:
            counts = materials.apply(surface, args.materials, surface_array=args.surface_array,
                                     reflectance_array=args.reflectance_array,
                                     emission_array=args.emission_array,
                                     default_reflectance=args.default_reflectance)
        except materials.MaterialError as e:
            raise PipelineError(str(e)) from None
        if rank == 0:
            print("materials: " + ", ".join("%s (%d cells)" % kv for kv in counts.items()))
    if opt("prepare"):
        if rank == 0:
            write_vtp(surface, args.prepare)
            print("wrote %s (%d cells, not solved)" % (args.prepare, surface.GetNumberOfCells()))
        return 0
    whole = surface
    if controller:
        surface = piece_of(whole, rank, size)
    bar = ProgressBar() if rank == 0 else None
    result, glyphs, warnings = solve_with_glyphs(
        surface, rays=args.rays, seed=args.seed, threshold=args.threshold,
        max_iterations=args.max_iterations, batches=args.batches, threads=args.threads,
        two_sided=args.two_sided, reflectance_array=args.reflectance_array,
        emission_array=args.emission_array, surface_array=args.surface_array,
        default_reflectance=args.default_reflectance, strategy=args.strategy,
        subdivision=args.subdivision, max_level=args.max_level,
        uniform_fraction=args.uniform_fraction, progress=bar, allocation=args.allocation,
        density_threshold=opt("density_threshold", 1.0), glyph_count=opt("glyph_count", 4),
        glyph_patch_ids=opt("glyph_patches"), glyph_scale=opt("glyph_scale", 0.5))
    if bar:
        bar.done()
    if rank == 0:
        for w in warnings:
            print("warning: " + w, file=sys.stderr)
    if args.output.lower().endswith(".pvtu"):
        write_pvtu(result, args.output, controller)
    else:
        if controller:
            result = gather_result(controller, whole, result)
            if result is None:  # not process 0: its piece is on process 0 now
                return 0
        write_vtu(result, args.output)
    if rank != 0:
        return 0
    status = 0
    print("wrote " + args.output)
    render = opt("render") or opt("png")
    if opt("glyphs"):
        if controller:
            print("warning: no glyph file in a parallel run (run serially for the hemispheres)",
                  file=sys.stderr)
        else:
            if glyphs.GetNumberOfCells() == 0:
                print("warning: the glyph file is empty: the %s strategy subdivides no hemisphere"
                      % args.strategy, file=sys.stderr)
            write_vtu(glyphs, args.glyphs)
            print("wrote %s (%d hemispheres)" % (args.glyphs, _count_patches(glyphs)))
    if render and not controller:
        n = opt("render_size", 800)
        render_png(result, render, size=(n, n), camera=camera, exposure=args.exposure,
                   glyphs=glyphs if opt("render_glyphs") else None)
        print("wrote " + render)
    elif render:
        print("warning: no PNG in a parallel run (render the written file)", file=sys.stderr)
    if opt("plot"):
        try:
            plot_convergence(result, args.plot)
            print("wrote " + args.plot)
        except PipelineError as e:
            print("error: %s" % e, file=sys.stderr)
            status = 2
    print(summary(result, time.time() - start) +
          (" (%d processes)" % size if controller else ""))
    # GetRange skips NaN: look at every value.
    from vtkmodules.util.numpy_support import vtk_to_numpy
    import numpy
    bad = []
    for name in ("Radiosity", "Irradiance", "RadiosityStdError"):
        arr = result.GetCellData().GetArray(name)
        if arr is not None and not numpy.isfinite(vtk_to_numpy(arr)).all():
            bad.append(name)
    if bad:
        print("error: non-finite values in " + ", ".join(bad), file=sys.stderr)
        return 1
    return status


def _count_patches(glyphs):
    ids = glyphs.GetCellData().GetArray("PatchId")
    if ids is None or ids.GetNumberOfTuples() == 0:
        return 0
    from vtkmodules.util.numpy_support import vtk_to_numpy
    import numpy
    return len(numpy.unique(vtk_to_numpy(ids)))
