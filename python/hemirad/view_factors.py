"""hemirad.view_factors: the view factors of a mesh as a scipy.sparse matrix.

For pvpython scripts::

    import hemirad
    from hemirad import pipeline
    mesh = pipeline.read_surface("enclosure.vtp")
    vf = hemirad.view_factors(mesh, view_factor_rays=16384, view_factor_closure=True)
    F = vf.matrix                      # scipy.sparse.csr_matrix, F[i, j] by input cell id
    print(F.sum(axis=1).max(), vf.sky.max(), vf.largest_correction)
    hemirad.write_matrix_market(vf, "F.mtx")   # SciPy, MATLAB, Julia read it

F[i, j] is the fraction of cell i's cosine-weighted view (both faces,
halved, for a two-sided mesh) that first meets the front of cell j; the
engine's documentation of the estimate, its reciprocity and its closure is
in core/include/hemirad/view_factors.h. Every option of hemirad.solve
applies (strategy, points, estimator, batches, seed, threads, two_sided,
memory_limit, view_factor_rays, view_factor_closure, view_factor_patches);
no radiosity solve is run.
"""
import datetime
import os

import numpy
import scipy.io
import scipy.sparse
from vtkmodules.util.numpy_support import vtk_to_numpy

from . import options as _options
from . import pipeline
from .atomic import write_atomically
from .errors import PipelineError
from .parallel import process_count

__all__ = ["ViewFactors", "view_factors", "write_matrix_market", "from_table", "input_cell_ids"]

_PER_CELL = (("row_sum", "ViewFactorRowSum"), ("row_sum_std_error", "ViewFactorRowSumStdError"),
             ("sky", "SkyViewFactor"), ("back_face", "BackFaceViewFactor"))


class ViewFactors:
    """The view factors of a mesh, every per-cell array indexed as the matrix is.

    matrix, std_error: scipy.sparse.csr_matrix (cells x cells, by input cell
      id; a parallel run's piece: by global id, its own cells' rows) of F_ij
      and of its standard error (the same pattern).
    row_sum, row_sum_std_error, sky, back_face: numpy arrays of one value per
      row of the matrix (by input cell id, as the matrix; 0 for rows not
      computed and for the input's vertex and line cells, which are no
      patches); row_sum + sky + back_face is 1 up to the noise.
    area: numpy array of the cells' areas by input cell id (the shooting
      area: twice it for a two-sided mesh; 0 for vertex and line cells), for
      reciprocity: area[i] F[i, j] = area[j] F[j, i].
    cell_id: numpy array, the input cell id (the matrix's index) of each
      cell of `output`: the filter's output has only the input's polygons and
      strips, so with vertex or line cells in the input output cell k is
      input cell cell_id[k] (under MPI, its global id).
    reciprocal: whether the estimate was made reciprocal (Bidirectional and
      every row computed); largest_correction: the closure's largest
      relative change (0 without closure).
    output: the filter's vtkPolyData (the cells with the per-cell arrays, in
    its own numbering: see cell_id); stats: its field data; warnings: the
    filter's warnings; settings: the options used (options.resolve's dict).
    """

    def __init__(self, output, table, warnings, settings, cell_id=None):
        """cell_id: the input cell id of each output cell (input_cell_ids);
        default: output cell k is input cell k."""
        n = output.GetNumberOfCells()
        self.output, self.warnings, self.settings = output, warnings, settings
        self.stats = pipeline.field_values(output)
        self.cell_id = (numpy.arange(n) if cell_id is None
                        else numpy.asarray(cell_id, dtype=numpy.int64).reshape(-1))
        if len(self.cell_id) != n:
            raise PipelineError("%d cell ids for %d output cells" % (len(self.cell_id), n))
        cells = max(n, int(self.cell_id.max()) + 1 if n else 0)
        self.matrix, self.std_error = from_table(table, cells)
        rows = self.matrix.shape[0]
        cd = output.GetCellData()
        for attribute, name in _PER_CELL:
            setattr(self, attribute, _by_id(vtk_to_numpy(cd.GetArray(name)), self.cell_id, rows))
        areas = _cell_areas(output) * (2.0 if settings["two_sided"] else 1.0)
        self.area = _by_id(areas, self.cell_id, rows)
        self.reciprocal = bool(self.stats.get("ViewFactorReciprocal", 0))
        self.largest_correction = float(self.stats.get("ViewFactorLargestCorrection", 0.0))

    def __repr__(self):
        return "ViewFactors(%d cells, %d factors)" % (self.matrix.shape[0], self.matrix.nnz)


def from_table(table, cells):
    """The ViewFactors vtkTable (columns i, j, F, StdError) as two CSR matrices
    cells x cells (or larger, to the largest id: a parallel run's piece names
    cells by global id): (F, standard errors)."""
    if table.GetNumberOfRows() == 0:
        empty = scipy.sparse.csr_matrix((cells, cells))
        return empty, empty.copy()
    cols = {name: vtk_to_numpy(table.GetColumnByName(name)) for name in ("i", "j", "F", "StdError")}
    # A parallel run's piece names cells by global id: the matrix spans them.
    cells = max(cells, int(max(cols["i"].max(), cols["j"].max())) + 1)
    shape = (cells, cells)
    f = scipy.sparse.csr_matrix((cols["F"], (cols["i"], cols["j"])), shape=shape)
    se = scipy.sparse.csr_matrix((cols["StdError"], (cols["i"], cols["j"])), shape=shape)
    return f, se


def _by_id(values, cell_id, rows):
    """An array of `rows` values, values[k] at cell_id[k] and 0 elsewhere."""
    out = numpy.zeros(rows, dtype=float)
    out[cell_id] = values.reshape(-1)
    return out


def input_cell_ids(surface, output):
    """The id by which the filter's table and the matrix name each cell of
    `output`, the filter's output for `surface`: the input cell id (the
    output drops vertex and line cells, which come first in a vtkPolyData:
    output cell k is input cell k + their number), or under MPI (more than
    one process, and `surface` with global cell ids) the global id, read
    from `output`'s copy of that array."""
    n = output.GetNumberOfCells()
    ids = surface.GetCellData().GetGlobalIds()
    if ids is not None and process_count() > 1:
        copied = output.GetCellData().GetArray(ids.GetName())
        if copied is not None and copied.GetNumberOfTuples() == n:
            return vtk_to_numpy(copied).astype(numpy.int64).reshape(-1)
    return surface.GetNumberOfVerts() + surface.GetNumberOfLines() + numpy.arange(n)


def _cell_areas(polydata):
    from vtkmodules.vtkFiltersVerdict import vtkCellSizeFilter
    sizes = vtkCellSizeFilter()
    sizes.SetInputData(polydata)
    sizes.SetComputeArea(True)
    for off in ("SetComputeVertexCount", "SetComputeLength", "SetComputeVolume"):
        getattr(sizes, off)(False)
    sizes.Update()
    return vtk_to_numpy(sizes.GetOutput().GetCellData().GetArray("Area")).astype(float)


def view_factors(polydata, **options):
    """The view factors of a surface: a ViewFactors (matrix, std_error,
    row_sum, sky, back_face, area, ...). polydata and options as for
    hemirad.solve (view_factor_mode is set to Only: no radiosity solve).
    Raises the same errors as hemirad.solve."""
    import warnings as _warnings
    from .errors import HemiRadWarning
    if "view_factor_mode" in options:
        raise TypeError("hemirad.view_factors() sets view_factor_mode itself (Only); "
                        "hemirad.solve(view_factor_mode='WithRadiosity') gives both")
    settings = _options.resolve(dict(options, view_factor_mode="Only"), "hemirad.view_factors()")
    surface = pipeline.prepare(polydata, settings)
    out, _, table, messages = pipeline.run_filter(surface, settings)
    for message in messages:
        _warnings.warn(message, HemiRadWarning, stacklevel=2)
    if out.GetCellData().GetArray("ViewFactorRowSum") is None:
        raise PipelineError("the view factors were not computed (interrupted?)")
    return ViewFactors(out, table, messages, settings, input_cell_ids(surface, out))


def write_matrix_market(factors, path, comment=""):
    """Writes factors.matrix (a ViewFactors, or any scipy.sparse matrix) to
    the Matrix Market file `path` (coordinate real general, every entry,
    also of a symmetric matrix; 1-based, 17 digits),
    atomically (hemirad.atomic); for a ViewFactors the header comments record
    the rays, reciprocity and closure, and `path` with .mtx replaced by
    .patches.csv gets, per computed row, the input cell id (0-based: the
    .mtx's row is cell + 1), area, row sum and its standard error, sky and
    back-face factors."""
    matrix = factors.matrix if isinstance(factors, ViewFactors) else factors
    lines = ["HemiRad view factors F[i, j], i and j input cell ids + 1",
             "written %s" % datetime.datetime.now().isoformat(timespec="seconds")]
    if isinstance(factors, ViewFactors):
        s = factors.settings
        lines.append("%d rays per row in %d batches, strategy %s, points %s, estimator %s, seed %d"
                     % (s["view_factor_rays"], s["batches"], s["strategy"], s["points"],
                        s["estimator"], s["seed"]))
        lines.append("reciprocal %d, closure %d (largest correction %.3g)"
                     % (factors.reciprocal, s["view_factor_closure"], factors.largest_correction))
    if comment:
        lines.append(comment)

    def write(temporary):
        with open(temporary, "wb") as out:
            # general always: SciPy would write a symmetric matrix (equal
            # areas) as "symmetric", its upper triangle left out.
            scipy.io.mmwrite(out, matrix.tocoo(), comment="\n".join(lines), field="real",
                             precision=17, symmetry="general")
    write_atomically(path, write)
    if isinstance(factors, ViewFactors):
        write_atomically(patches_path(path), lambda temporary: _write_patches(factors, temporary))


def patches_path(path):
    """The per-row companion of a .mtx file: X.mtx -> X.patches.csv."""
    stem = path[:-4] if path.lower().endswith(".mtx") else path
    return stem + ".patches.csv"


def _write_patches(factors, temporary):
    rows = numpy.flatnonzero(factors.row_sum + factors.sky + factors.back_face > 0)
    with open(temporary, "w") as out:
        out.write("cell,area,row_sum,row_sum_std_error,sky,back_face\n")
        for i in rows:
            out.write("%d,%.17g,%.17g,%.17g,%.17g,%.17g\n" % (
                i, factors.area[i], factors.row_sum[i], factors.row_sum_std_error[i],
                factors.sky[i], factors.back_face[i]))
