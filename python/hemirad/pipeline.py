"""The steps of a batch run as plain functions, usable from a script.

mesh (:mod:`hemirad.readers`: read_surface, cornell_box) -> prepare (its
surface, the material file) -> run_filter (vtkHemisphereRadiosity with the
options of :mod:`hemirad.options`) -> write_vtu / write_vtp -> pictures
(:mod:`hemirad.render`: render_png, plot_convergence). ``solve`` is
``hemirad.solve`` returning (output, warnings). The readers' and pictures'
functions are here too, for the scripts that use them as pipeline.<name>.
"""
import numpy
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkCommand, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkPolyData, vtkTable, vtkUnstructuredGrid
from vtkmodules.vtkFiltersCore import vtkAppendFilter
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter, vtkXMLUnstructuredGridWriter

from . import materials as _materials
from . import options as _options
from . import readers
from .HemiRadFilters import vtkHemisphereRadiosity
from .atomic import run_vtk_writer, write_atomically
from .errors import PipelineError, collect, strip_vtk_prefix
from .options import STRATEGIES
from .readers import cornell_box, read_surface
from .render import BATCH_HISTORY, CORNELL_CAMERA, HISTORY, plot_convergence, render_png

__all__ = [
    # the steps
    "prepare", "apply_materials", "make_filter", "run_filter", "solve", "to_unstructured_grid", "write_vtu",
    "write_vtp", "field_value", "field_values", "summary", "PipelineError",
    # for the scripts that use them as pipeline.<name>
    "STRATEGIES", "cornell_box", "read_surface", "CORNELL_CAMERA", "plot_convergence",
    "render_png",
]


# --- The solve ------------------------------------------------------------

def prepare(data, settings):
    """The vtkPolyData the filter solves for `data` and `settings`
    (options.resolve's dict): as_surface(data); vtkOBJReader output's
    MaterialIds as its surfaces; settings["materials"] applied. The caller's
    data is never modified (a shallow copy gets the new arrays)."""
    surface_array = settings["surface_array"]
    surface = readers.as_surface(data, surface_array, block_fills(settings))
    from_obj_reader = readers.is_obj_reader_output(surface, surface_array)
    if settings["materials"] is None and not from_obj_reader:
        return surface
    if surface is data:
        surface = _own_arrays(data)
    if from_obj_reader:
        readers.obj_reader_surfaces(surface, surface_array)
    if settings["materials"] is not None:
        apply_materials(surface, settings["materials"], settings)
    return surface


def block_fills(settings):
    """readers.block_fills for `settings`' array names and default reflectance:
    what a merged multiblock's blocks get for the material arrays they lack."""
    return readers.block_fills(settings["reflectance_array"], settings["emission_array"],
                               settings["default_reflectance"], settings["temperature_array"],
                               settings["emissivity_array"])


def apply_materials(surface, material_file, settings):
    """materials.apply with the array names and default reflectance of
    `settings`; returns {key: cells it set}."""
    return _materials.apply(surface, material_file, surface_array=settings["surface_array"],
                            reflectance_array=settings["reflectance_array"],
                            emission_array=settings["emission_array"],
                            default_reflectance=settings["default_reflectance"],
                            temperature_array=settings["temperature_array"],
                            emissivity_array=settings["emissivity_array"])


def _own_arrays(polydata):
    """A shallow copy of `polydata` whose cell and field data can take new
    arrays without them appearing on `polydata`."""
    copy = vtkPolyData()
    copy.ShallowCopy(polydata)
    copy.GetCellData().ShallowCopy(polydata.GetCellData())
    copy.GetFieldData().ShallowCopy(polydata.GetFieldData())
    return copy


def make_filter(surface, settings):
    """A vtkHemisphereRadiosity on `surface` with every filter setting of
    `settings` (options.resolve's dict), not yet updated."""
    f = vtkHemisphereRadiosity()
    f.SetInputData(surface)
    _options.configure(f, settings)
    return f


def run_filter(surface, settings):
    """Runs vtkHemisphereRadiosity on a vtkPolyData: (output, hemispheres,
    view_factors, warnings), view_factors the ViewFactors vtkTable (empty
    unless settings["view_factor_mode"] asks for them). settings: options.resolve's dict (its progress callable, if
    any, is called as progress(fraction, text) as the solve advances; when it
    returns True the solve stops at its next poll, at most 65536 rays later,
    with a partial result: Partial = 1 and a warning "the solve was aborted
    after N of M rays"). Raises PipelineError with the filter's message when
    it rejects the input."""
    f = make_filter(surface, settings)
    errors = collect(f, vtkCommand.ErrorEvent)
    warnings = collect(f, vtkCommand.WarningEvent)
    # The executive's "returned failure for request: vtkInformation ..." dump
    # after the filter's own error is dropped by the filter itself
    # (HemiRadFailureReport.h), so only its message reaches the user.
    progress = settings.get("progress")
    if progress:
        def on_progress(caller, ev):
            if progress(caller.GetProgress(), caller.GetProgressText()):
                caller.SetAbortExecute(1)  # polled by the solve: a partial result, Partial = 1
        f.AddObserver(vtkCommand.ProgressEvent, on_progress)
    f.Update()
    if errors:
        raise PipelineError(strip_vtk_prefix(errors[0]))
    table = vtkTable()
    table.ShallowCopy(f.GetOutputDataObject(2))
    return (_copy(f.GetOutput(0)), _copy(f.GetOutput(1)), table,
            [strip_vtk_prefix(w) for w in warnings])


def _copy(polydata):
    out = vtkPolyData()
    out.ShallowCopy(polydata)
    return out


def solve(data, **options):
    """hemirad.solve returning (output polydata, warnings list): the same
    options (see hemirad.options.OPTIONS; the same defaults), the same
    errors."""
    settings = _options.resolve(options, "pipeline.solve()")
    out, _, _, warnings = run_filter(prepare(data, settings), settings)
    return out, warnings


# --- Writers --------------------------------------------------------------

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


def _write(writer, data, path):
    """Writes `data` with an XML writer, atomically (see hemirad.atomic).

    Inline binary, not appended: Debian 12's expat security update (reparse
    deferral) breaks ParaView 5.11's reading of appended XML data, so files
    in appended mode would not open in ParaView on such machines."""
    writer.SetInputData(data)
    writer.SetDataModeToBinary()
    writer.SetCompressorTypeToZLib()
    write_atomically(path, lambda temporary: run_vtk_writer(writer, temporary, path))


def write_vtu(polydata, path):
    """Writes a vtkPolyData as .vtu (an unstructured grid, cell and field data
    kept), atomically; PipelineError naming the path and the cause."""
    _write(vtkXMLUnstructuredGridWriter(), to_unstructured_grid(polydata), path)


def write_vtp(polydata, path):
    """Writes a vtkPolyData as .vtp, atomically; PipelineError naming the path
    and the cause."""
    _write(vtkXMLPolyDataWriter(), polydata, path)


# --- Field data -----------------------------------------------------------

def field_value(data, name, component=None):
    """The first tuple of field array `name`: a string, a number, or a tuple
    (several components; one of them with `component`); None when absent."""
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
    fd = data.GetFieldData()
    out = {}
    for i in range(fd.GetNumberOfArrays()):
        a = fd.GetAbstractArray(i)
        if a.GetName() is not None:
            value = _array_value(a)
            if value is not None:
                out[a.GetName()] = value
    return out


def _array_value(a):
    """field_values' value of one array (None for an empty or unknown one)."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    if a.IsA("vtkStringArray"):
        values = [a.GetValue(j) for j in range(a.GetNumberOfValues())]
        return values[0] if len(values) == 1 else values
    if not a.IsA("vtkDataArray") or a.GetNumberOfTuples() == 0:
        return None
    v = vtk_to_numpy(a)
    if a.GetNumberOfTuples() > 1 or a.GetName() in (HISTORY, BATCH_HISTORY):
        return v.copy()
    cast = int if v.dtype.kind in "iub" else float
    row = [cast(x) for x in v.reshape(-1)]
    return row[0] if len(row) == 1 else tuple(row)


def patch_errors(data):
    """Median and 90th percentile over the non-emitting patches with light of
    each patch's relative standard error (of the mean over RGB), or None."""
    return _median_and_p90(patch_relative_errors(data))


def patch_relative_errors(data):
    """Each non-emitting patch with light's relative standard error (of the
    mean over RGB), as a numpy array (empty without the arrays or cells)."""
    cd = data.GetCellData()
    arrays = [cd.GetArray(n) for n in ("Radiosity", "RadiosityStdError", "Emission")]
    if any(a is None for a in arrays) or data.GetNumberOfCells() == 0:
        return numpy.zeros(0)
    b, se, e = (vtk_to_numpy(a).reshape(data.GetNumberOfCells(), -1).mean(1) for a in arrays)
    keep = (e <= 0) & (b > 0)
    return se[keep] / b[keep]


def _median_and_p90(relative):
    if relative is None or len(relative) == 0:
        return None
    return float(numpy.median(relative)), float(numpy.percentile(relative, 90))


def summary(data, seconds=None, totals=None):
    """One line: patches, rays, iterations, seconds, estimated error (and the
    patches' median and 90th percentile), energy balance (0 and '-' for what
    an empty result has no field data for). totals: (patches, their
    relative errors) of the whole result when `data` is one process's piece
    (parallel.patch_totals); the field data is global already."""
    def value(name, default=0):
        v = field_value(data, name)
        return default if v is None else v
    emitted = sum(value("TotalEmittedPower", (0, 0, 0)))
    unshot = sum(value("UnshotPower", (0, 0, 0)))
    error = value("EstimatedError")
    patches, relative = totals if totals else (data.GetNumberOfCells(), None)
    spread = None
    if error:
        spread = patch_errors(data) if totals is None else _median_and_p90(relative)
    return ("%d patches, %d transport rays, %d iterations, %.2f s solve%s, estimated error %s, "
            "unshot %.2e of emitted, energy balance error %.1e, strategy %s, seed %d%s" % (
                patches, value("TransportRays"), value("Iterations"),
                value("SolveSeconds"), "" if seconds is None else " (%.2f s total)" % seconds,
                ("%.2g%%" % (100 * error) if error else "unknown") +
                (" (target reached)" if value("TargetReached") else "") +
                ("" if spread is None else " (patches: median %.2g%%, 90th percentile %.2g%%)" %
                 tuple(100 * x for x in spread)),
                unshot / emitted if emitted > 0 else 0.0, value("EnergyBalanceError"),
                value("Strategy", "-"), value("Seed"),
                "" if value("Converged", 1) else " (not converged)"))
