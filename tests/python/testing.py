"""Helpers for the pvpython tests: tiny scenes as vtkPolyData, message capture."""
import os
import sys

from vtkmodules.util.misc import calldata_type
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.util.vtkConstants import VTK_STRING
from vtkmodules.vtkCommonCore import vtkCommand, vtkDoubleArray, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

import numpy as np

FAILURES = []


def xvfb_run(xvfb):
    """The xvfb-run command for a display of its own: -a searches for a free
    server number from a start that differs between test processes, so that
    tests started at once (ctest -j) do not all race for :99."""
    start = 100 + (os.getpid() * 7) % 800
    return [xvfb, "-a", "-n", str(start), "-s", "-screen 0 1280x1024x24"]


def check(condition, message):
    """Records a failed check (the test goes on, then exits non-zero)."""
    if not condition:
        FAILURES.append(message)
        print("FAIL: " + message, file=sys.stderr)
    else:
        print("ok: " + message)


def finish():
    if FAILURES:
        print("%d check(s) failed" % len(FAILURES), file=sys.stderr)
        sys.exit(1)
    print("all checks passed")


def polydata(points, polys, reflectance=None, emission=None, strips=(), verts=(), lines=()):
    """A vtkPolyData from point coordinates and cell point lists; material
    lists are per cell in vtkPolyData order (verts, lines, polys, strips)."""
    pd = vtkPolyData()
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    for p in points:
        pts.InsertNextPoint(*p)
    pd.SetPoints(pts)
    for setter, cells in ((pd.SetVerts, verts), (pd.SetLines, lines), (pd.SetPolys, polys),
                          (pd.SetStrips, strips)):
        ca = vtkCellArray()
        for c in cells:
            ca.InsertNextCell(len(c), list(c))
        setter(ca)
    for name, values in (("Reflectance", reflectance), ("Emission", emission)):
        if values is not None:
            arr = numpy_to_vtk(np.asarray(values, dtype=float), deep=1)
            arr.SetName(name)
            pd.GetCellData().AddArray(arr)
    return pd


def parallel_squares(distance=1.0):
    """Unit emitter at z=0 facing +z, unit receiver at z=distance facing -z."""
    d = distance
    pts = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, d), (0, 1, d), (1, 1, d), (1, 0, d)]
    return polydata(pts, [(0, 1, 2, 3), (4, 5, 6, 7)], reflectance=[0.0, 0.0],
                    emission=[1.0, 0.0])


class Messages:
    """Captures a VTK object's error and warning messages."""

    def __init__(self, obj):
        self.errors, self.warnings = [], []
        obj.AddObserver(vtkCommand.ErrorEvent, calldata_type(VTK_STRING)(
            lambda o, e, msg: self.errors.append(str(msg))))
        obj.AddObserver(vtkCommand.WarningEvent, calldata_type(VTK_STRING)(
            lambda o, e, msg: self.warnings.append(str(msg))))


def cell_array(data, name):
    a = data.GetCellData().GetArray(name)
    return None if a is None else vtk_to_numpy(a)


def field(data, name):
    a = data.GetFieldData().GetAbstractArray(name)
    if a is None:
        return None
    if a.IsA("vtkStringArray"):
        return a.GetValue(0)
    values = [a.GetComponent(0, c) for c in range(a.GetNumberOfComponents())]
    return values[0] if len(values) == 1 else values


def build_dir():
    return os.environ["HEMIRAD_BUILD"]


def source_dir():
    return os.environ["HEMIRAD_SOURCE"]


def png_pixels(path):
    """A PNG's pixels as a (rows, columns, RGB) uint8 array, rows from the
    bottom (VTK's display y)."""
    from vtkmodules.vtkIOImage import vtkPNGReader
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    nx, ny, _ = img.GetDimensions()
    return vtk_to_numpy(img.GetPointData().GetScalars()).reshape(ny, nx, -1)[:, :, :3]
