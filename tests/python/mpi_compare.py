"""Comparisons of a distributed result with the serial one (tests/python/test_mpi.py)."""
import numpy
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkDataSetAttributes

# The run every comparison uses (serial, pvbatch --symmetric pipeline, proxies).
PARAMS = dict(resolution=4, rays=200000, seed=3, strategy="VisibleSurfaceDynamic", max_level=2)
RESULTS = ("Radiosity", "Irradiance", "RadiosityStdError", "Emission", "Reflectance",
           "TransportRays", "SubdivisionRays", "VisualComplexity", "SurfaceId")
TOTALS = ("TotalEmittedPower", "AbsorbedPower", "BackFacePower", "EscapedPower", "UnshotPower",
          "GatheringSurplusPower", "Iterations", "TransportRays", "SubdivisionRays", "Seed", "Converged", "Partial")


def check(ok, what):
    if not ok:
        raise AssertionError("FAIL: " + what)
    print("ok - " + what)


def read(path):
    if path.endswith(".pvtu"):
        from vtkmodules.vtkIOXML import vtkXMLPUnstructuredGridReader as R
    elif path.endswith(".vtu"):
        from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader as R
    else:
        from vtkmodules.vtkIOXML import vtkXMLPolyDataReader as R
    r = R()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def ghost_count(data):
    g = data.GetCellData().GetArray(vtkDataSetAttributes.GhostArrayName())
    return 0 if g is None else int(numpy.count_nonzero(
        vtk_to_numpy(g) & vtkDataSetAttributes.DUPLICATECELL))


def cell_keys(data):
    """Per cell: its point coordinates in order, rounded to nothing (exact)."""
    keys = []
    for i in range(data.GetNumberOfCells()):
        ids = data.GetCell(i).GetPointIds()
        keys.append(tuple(c for k in range(ids.GetNumberOfIds())
                          for c in data.GetPoint(ids.GetId(k))))
    return keys


def rel(a, b, scale):
    return float(numpy.max(numpy.abs(a - b) / numpy.maximum(scale, 1e-300))) if a.size else 0.0


def expect_equal(serial, other, what, tol=1e-12):
    """Every cell of `other` (ghost copies included) carries the serial
    result of the same cell (matched by its point coordinates) to `tol`
    relative; every serial cell is in `other` once as a non-ghost cell; the
    field-data totals are equal."""
    skeys, okeys = cell_keys(serial), cell_keys(other)
    index = {k: i for i, k in enumerate(skeys)}
    check(len(index) == len(skeys), "%s: serial cells are distinct" % what)
    match = [index.get(k, -1) for k in okeys]
    check(min(match) >= 0, "%s: every cell is a serial cell" % what)
    g = other.GetCellData().GetArray(vtkDataSetAttributes.GhostArrayName())
    own = numpy.ones(len(okeys), bool) if g is None else \
        (vtk_to_numpy(g) & vtkDataSetAttributes.DUPLICATECELL) == 0
    owned = sorted(m for m, o in zip(match, own) if o)
    check(owned == list(range(len(skeys))),
          "%s: the %d serial cells appear once as non-ghost cells (%d ghosts)"
          % (what, len(skeys), len(okeys) - int(own.sum())))
    match = numpy.array(match)
    sb = vtk_to_numpy(serial.GetCellData().GetArray("Radiosity"))[match]
    for name in RESULTS:
        s = vtk_to_numpy(serial.GetCellData().GetArray(name)).astype(float)[match]
        o = vtk_to_numpy(other.GetCellData().GetArray(name)).astype(float)
        scale = numpy.maximum(numpy.abs(s), sb) if name == "RadiosityStdError" else numpy.abs(s)
        r = rel(s, o, scale)
        check(r <= tol, "%s: %s equals the serial run (max relative difference %.1e)"
              % (what, name, r))
    for name in TOTALS:
        s = serial.GetFieldData().GetArray(name)
        o = other.GetFieldData().GetArray(name)
        sv = numpy.array([s.GetComponent(0, c) for c in range(s.GetNumberOfComponents())])
        ov = numpy.array([o.GetComponent(0, c) for c in range(o.GetNumberOfComponents())])
        r = rel(sv, ov, numpy.abs(sv))
        check(r <= tol, "%s: field %s equals the serial run (%.1e)" % (what, name, r))
