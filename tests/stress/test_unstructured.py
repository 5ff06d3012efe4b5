"""Non-polydata input: an unstructured grid of hexahedra, a 3 x 3 x 3 block
of unit cells with the centre cell removed, so its boundary surface is 54
outward quads plus the 6 walls of a closed cubic cavity facing into it.

vtkHemisphereRadiosity accepts any vtkDataSet and uses the surface of data
that is not polydata (vtkDataSetSurfaceFilter inside the filter). Checked
with the grid straight into the filter (the same result, bitwise, as its
surface extracted first), with vtkDataSetSurfaceFilter in Python and through
hemirad.pipeline (read_surface of a .vtu file), for every strategy:
- outer faces: their light leaves the block, B = E exactly;
- cavity: a closed furnace, B = E/(1-rho) within 7 standard errors
  (32 batches: P(|t_31| > 7) ~ 7e-8 per patch), nothing else enters it;
- emitted = 60 m^2 x E, escaped = 54 m^2 x E to rounding.
"""
import os
import tempfile

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import VTK_HEXAHEDRON, vtkUnstructuredGrid
from vtkmodules.vtkFiltersGeometry import vtkDataSetSurfaceFilter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter

import corpus
from hemirad import pipeline
from stress import CONFIGS, check_balance, check_finite, check_messages, config_label, solve
from testing import cell_array, check, field, finish

E, RHO = corpus.E0, corpus.RHO0

grid = vtkUnstructuredGrid()
pts = vtkPoints()
pts.SetDataTypeToDouble()
index = {}
for x in range(4):
    for y in range(4):
        for z in range(4):
            index[x, y, z] = pts.InsertNextPoint(x, y, z)
grid.SetPoints(pts)
for x in range(3):
    for y in range(3):
        for z in range(3):
            if (x, y, z) == (1, 1, 1):
                continue
            c = [(x, y, z), (x + 1, y, z), (x + 1, y + 1, z), (x, y + 1, z),
                 (x, y, z + 1), (x + 1, y, z + 1), (x + 1, y + 1, z + 1), (x, y + 1, z + 1)]
            grid.InsertNextCell(VTK_HEXAHEDRON, 8, [index[p] for p in c])
for name, value in (("Emission", E), ("Reflectance", RHO)):
    arr = numpy_to_vtk(np.full(grid.GetNumberOfCells(), value), deep=1)
    arr.SetName(name)
    grid.GetCellData().AddArray(arr)


def surface_of(data):
    s = vtkDataSetSurfaceFilter()
    s.SetInputData(data)
    s.Update()
    return s.GetOutput()


def check_solution(out, label):
    B, se = cell_array(out, "Radiosity")[:, 0], cell_array(out, "RadiosityStdError")[:, 0]
    centres = np.array([np.mean([out.GetPoint(out.GetCell(i).GetPointId(k)) for k in range(4)], 0)
                        for i in range(out.GetNumberOfCells())])
    cavity = np.all((centres >= 1.0) & (centres <= 2.0), axis=1)
    unshot = sum(field(out, "UnshotPower"))
    bias = RHO * unshot / (1 - RHO)  # areas are 1 (see test_corpus.py)
    check(cavity.sum() == 6 and np.all(B[~cavity] == E),
          label + ": 6 cavity walls; the 54 outer faces have B = E")
    dev = np.abs(B[cavity] - E / (1 - RHO))
    check(np.all(dev <= corpus.FURNACE_K * se[cavity] + bias),
          label + ": cavity furnace B = %.3g within 7 SE (worst %.2f SE)"
          % (E / (1 - RHO), (dev / se[cavity]).max()))
    check(abs(field(out, "TotalEmittedPower")[0] - 60 * E) < 1e-12
          and abs(field(out, "EscapedPower")[0] - 54 * E) < 1e-9,
          label + ": emitted 60 W, escaped 54 W")


surface = surface_of(grid)
check(surface.GetNumberOfCells() == 60, "the grid's surface: 60 quads")
for cfg in CONFIGS:
    label = "grid surface [%s]" % config_label(cfg)
    out, glyphs, msgs = solve(surface, cfg, Rays=64000, Batches=32)
    check_messages(msgs, label)
    check_finite(out, glyphs, label)
    check_balance(out, label)
    check_solution(out, label)
    # The grid itself into the filter: its surface is used, with the same result.
    label = "grid straight in [%s]" % config_label(cfg)
    direct, glyphs, msgs = solve(grid, cfg, Rays=64000, Batches=32)
    check_messages(msgs, label)
    check(direct.GetNumberOfCells() == 60 and direct.IsA("vtkPolyData"),
          label + ": accepted, the output is the 60-quad surface")
    check_finite(direct, glyphs, label)
    check_balance(direct, label)
    check_solution(direct, label)
    check(np.array_equal(cell_array(direct, "Radiosity"), cell_array(out, "Radiosity")),
          label + ": bitwise the result of the surface extracted first")

# The command-line path: a .vtu file read by hemirad.pipeline.read_surface.
with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "block.vtu")
    w = vtkXMLUnstructuredGridWriter()
    w.SetFileName(path)
    w.SetInputData(grid)
    w.SetDataModeToBinary()
    w.Write()
    read = pipeline.read_surface(path)
    out, warnings = pipeline.solve(read, rays=64000, batches=32, seed=1)
    # The block's 54 outer faces emit into open space (by design here), so
    # the geometry warnings name them: the only warnings there are.
    named = (len(warnings) == 2 and warnings[0].startswith("54 emitters sent every ray to the sky")
             and "the mesh looks closed" in warnings[1] and "open space" in warnings[1])
    check(read.GetNumberOfCells() == 60 and named,
          "pipeline.read_surface(.vtu): 60 surface quads, solved with only the warnings naming "
          "the outer faces that radiate into open space %s" % warnings)
    check_solution(out, "pipeline .vtu")
finish()
