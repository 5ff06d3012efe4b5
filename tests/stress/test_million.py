"""A million triangles: the closed unit cube, each wall a 289 x 289 grid of
quads split in two (1,002,252 triangles), generated with numpy.

- As 1,002,252 triangle cells (a million patches): Uniform only. The
  hemisphere strategies cost per patch before any transport (LocalDensity
  and VisibleSurface take 10-20 s here on 2 cores, Auto's five-ray pilot
  needs 5 rays per patch out of Rays, and GlobalDensity's pyramid counts did
  not finish in 2 minutes): too slow for the suite, see bench/ for speed.
- As 1734 triangle strips (one per grid row, the same million triangles):
  every strategy.

The solves are tiny (a few rays per patch): the budget ends them, with one
warning. Checked: no NaN/Inf, energy balance to 1e-9, nothing escapes the
closed cube, emitted power = 6 m^2 x E.
"""
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

import corpus
from stress import CONFIGS, check_balance, check_finite, check_messages, config_label, solve
from testing import check, field, finish

N = 289


def grid_points():
    s = np.linspace(0.0, 1.0, N + 1)
    S, T = np.meshgrid(s, s, indexing="ij")
    walls = []
    for w in range(6):
        o, u, v = (np.array(a, dtype=float) for a in corpus.WALLS[w])
        walls.append((o + S[..., None] * u + T[..., None] * v).reshape(-1, 3))
    return np.concatenate(walls)


def cells(connectivity, sizes):
    offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
    ca = vtkCellArray()
    ca.SetData(numpy_to_vtkIdTypeArray(offsets, deep=1),
               numpy_to_vtkIdTypeArray(np.asarray(connectivity, dtype=np.int64).ravel(), deep=1))
    return ca


def polydata(kind):
    pts = grid_points()
    idx = np.arange(6 * (N + 1) ** 2).reshape(6, N + 1, N + 1)
    if kind == "triangles":
        a, b = idx[:, :-1, :-1].ravel(), idx[:, 1:, :-1].ravel()
        c, d = idx[:, 1:, 1:].ravel(), idx[:, :-1, 1:].ravel()
        conn = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
        ca, setter = cells(conn, np.full(len(conn), 3)), "SetPolys"
    else:
        # Strip along s for each row t: (s_i, t+1), (s_i, t), (s_i+1, t+1), ...
        # faces u x v (into the cube), like corpus.strips.
        rows = []
        for w in range(6):
            for t in range(N):
                pair = np.stack([idx[w, :, t + 1], idx[w, :, t]], 1).ravel()
                rows.append(pair)
        conn = np.concatenate(rows)
        ca, setter = cells(conn, np.full(len(rows), 2 * (N + 1))), "SetStrips"
    pd = vtkPolyData()
    vp = vtkPoints()
    vp.SetDataTypeToDouble()
    vp.SetData(numpy_to_vtk(pts, deep=1))
    pd.SetPoints(vp)
    getattr(pd, setter)(ca)
    for name, value in (("Emission", corpus.E0), ("Reflectance", corpus.RHO0)):
        arr = numpy_to_vtk(np.full(pd.GetNumberOfCells(), value), deep=1)
        arr.SetName(name)
        pd.GetCellData().AddArray(arr)
    return pd


def run(pd, cfg, label, **props):
    out, glyphs, msgs = solve(pd, cfg, **props)
    check_messages(msgs, label)
    check(out.GetNumberOfCells() == pd.GetNumberOfCells(), label + ": every cell in the output")
    check_finite(out, glyphs, label)
    check_balance(out, label)
    check(field(out, "EscapedPower") == [0.0, 0.0, 0.0], label + ": nothing escapes")
    emitted = field(out, "TotalEmittedPower")[0]
    check(abs(emitted - 6.0) < 1e-9, label + ": emitted power %.12f = 6" % emitted)
    check(field(out, "TransportRays") > 0, label + ": transport was done")


tris = polydata("triangles")
check(tris.GetNumberOfCells() == 1002252, "1,002,252 triangles")
run(tris, CONFIGS[0], "1M triangle patches [Uniform]", Rays=3000000, Batches=2, MaxLevel=0)
del tris

strips = polydata("strips")
check(strips.GetNumberOfCells() == 6 * N, "1734 strips")
for cfg in CONFIGS:
    run(strips, cfg, "1M triangles in strips [%s]" % config_label(cfg), Rays=200000, Batches=2,
        MaxLevel=2)
finish()
