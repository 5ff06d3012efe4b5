"""The batch pipeline behind ``./run.sh`` and ``pvpython -m hemirad``.

read a mesh (or make the Cornell box) -> vtkHemisphereRadiosity -> write a
VTU (polydata as an unstructured grid, cell and field data kept) -> optional
PNG rendering. Every step is a plain function usable from a script.
"""
import os
import sys
import time

from vtkmodules.vtkCommonCore import vtkCommand, vtkPoints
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
          progress=None, allocation="Projected", density_threshold=1.0, exposure=0.0,
          white_point=0.0, white_balance=True):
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
        density_threshold=density_threshold, exposure=exposure, white_point=white_point,
        white_balance=white_balance)
    return out, warnings


def solve_with_glyphs(surface, rays=1000000, seed=0, threshold=1e-3, max_iterations=1000,
                      batches=8, threads=0, two_sided=False, reflectance_array="Reflectance",
                      emission_array="Emission", surface_array="SurfaceId",
                      default_reflectance=0.5, strategy="Uniform", subdivision="Adaptive",
                      max_level=3, uniform_fraction=0.2, progress=None, allocation="Projected",
                      density_threshold=1.0, glyph_count=4, glyph_patch_ids=None,
                      glyph_scale=0.5, exposure=0.0, white_point=0.0, white_balance=True):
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
    f.SetExposure(exposure)
    f.SetWhitePoint(white_point)
    f.SetWhiteBalance(bool(white_balance))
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

# Parallel runs (hemirad/parallel.py) and pictures (hemirad/render.py), here
# for the scripts that use them as pipeline.<name>.
from .parallel import gather_result, parallel_context, piece_of, write_pvtu  # noqa: E402,F401
from .render import (BATCH_HISTORY, CORNELL_CAMERA, HISTORY, plot_convergence,  # noqa: E402,F401
                     render_png, tone_map)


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
    a numpy array (arrays of several tuples, and always ConvergenceHistory
    and BatchHistory, one row per tuple)."""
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
        if a.GetNumberOfTuples() > 1 or name in (HISTORY, BATCH_HISTORY):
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
        glyph_patch_ids=opt("glyph_patches"), glyph_scale=opt("glyph_scale", 0.5),
        exposure=opt("exposure", 0.0) or 0.0, white_point=opt("white_point", 0.0),
        white_balance=opt("white_balance", True))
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
        render_png(result, render, size=(n, n), camera=camera,
                   glyphs=glyphs if opt("render_glyphs") else None,
                   cull_back=not args.two_sided)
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
