"""View factors and grey-body exchange (issue 16) through pvpython, the
filter's ports and the command line.

- hemirad.view_factors: F_12 of parallel squares within 5 standard errors
  of the analytic value (32 batches: Student t with 31 degrees of freedom
  passes 5 with probability 2e-5); CSR matrices indexed by input cell id;
  reciprocity area_i F_ij = area_j F_ji to rounding; closure in a closed box
  (rows sum to 1, still reciprocal).
- the filter: port 2 is a vtkTable (i, j, F, StdError) equal to the matrix;
  WithRadiosity keeps the radiosity arrays, Only has none.
- --view-factors F.mtx: scipy.io.mmread gives the same matrix to the bit;
  a symmetric matrix (equal areas) is written "general" with every entry.
- an input with vertex and line cells: the matrix, every per-cell array
  and the .patches.csv's cell column by input cell id (the arrays and the
  CSV were by output cell, shorter than the matrix).
- grey body: a convex body in a black enclosure has net flux eps sigma
  (T1^4 - T2^4) on every patch whatever its shape: exact with the default
  estimator (its rays gather a uniform enclosure), within 6 standard errors
  per patch with plain shooting; the surfaces' net powers add up to what
  the energy balance leaves (unshot + escaped - gathering surplus).
- errors: both kinds of material arrays, an emissivity of 0, a negative
  temperature, an emissivity without temperatures, a bad row id.
"""
import os
import subprocess
import sys
import tempfile
import warnings

import numpy as np
import scipy.io
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkFiltersCore import vtkAppendPolyData
from vtkmodules.vtkFiltersSources import vtkSphereSource

import hemirad
from hemirad import pipeline
from hemirad.view_factors import from_table
from testing import build_dir, check, finish, parallel_squares, polydata

SIGMA = 5.670374419e-8
PVPYTHON = "pvpython"


def parallel_rectangles_f(a, b, c):
    x, y = a / c, b / c
    x2, y2 = x * x, y * y
    return 2.0 / (np.pi * x * y) * (
        np.log(np.sqrt((1 + x2) * (1 + y2) / (1 + x2 + y2)))
        + x * np.sqrt(1 + y2) * np.arctan(x / np.sqrt(1 + y2))
        + y * np.sqrt(1 + x2) * np.arctan(y / np.sqrt(1 + x2)) - x * np.arctan(x) - y * np.arctan(y))


def box(size, m, inward=True, **cells):
    """A closed cube of edge `size` centred at 0, each face m x m quads
    (cells: verts=, lines= of polydata(), before the quads)."""
    pts, polys = [], []
    h = size / 2.0
    faces = [((-h, -h, -h), (0, size, 0), (size, 0, 0)), ((-h, -h, h), (size, 0, 0), (0, size, 0)),
             ((-h, -h, -h), (size, 0, 0), (0, 0, size)), ((-h, h, -h), (0, 0, size), (size, 0, 0)),
             ((-h, -h, -h), (0, 0, size), (0, size, 0)), ((h, -h, -h), (0, size, 0), (0, 0, size))]
    order = ((0, 0), (0, 1), (1, 1), (1, 0)) if inward else ((0, 0), (1, 0), (1, 1), (0, 1))
    for o, u, v in faces:
        o, u, v = map(np.array, (o, u, v))
        for a in range(m):
            for b in range(m):
                base = len(pts)
                pts.extend(tuple(o + u * (a + s) / m + v * (b + t) / m) for s, t in order)
                polys.append((base, base + 1, base + 2, base + 3))
    return polydata(pts, polys, **cells)


def add_arrays(mesh, **arrays):
    for name, values in arrays.items():
        a = numpy_to_vtk(np.asarray(values, dtype=float), deep=1)
        a.SetName(name)
        mesh.GetCellData().AddArray(a)
    return mesh


# --- hemirad.view_factors ---------------------------------------------------
squares = parallel_squares(1.0)
vf = hemirad.view_factors(squares, view_factor_rays=1 << 14, batches=32, seed=2)
exact = parallel_rectangles_f(1, 1, 1)
f, se = vf.matrix[0, 1], vf.std_error[0, 1]
check(abs(f - exact) <= 5 * se and 0 < se < 0.005,
      "parallel squares: F_12 %.5f +- %.5f, analytic %.5f" % (f, se, exact))
check(vf.matrix.shape == (2, 2) and vf.matrix.format == "csr", "a 2 x 2 CSR matrix")
check(vf.reciprocal and vf.matrix[1, 0] == f, "equal areas: F_21 = F_12 to the bit")
check(abs(vf.sky[0] - (1 - f)) <= 6 * se and vf.back_face[0] == 0,
      "sky factor %.5f = 1 - F_12 within the noise" % vf.sky[0])
check(np.allclose(vf.area, [1.0, 1.0]), "areas of the unit squares")
with tempfile.TemporaryDirectory() as tmp:
    # Equal areas: a symmetric matrix, which SciPy wrote as "symmetric" (one
    # triangle) though README says general.
    hemirad.write_matrix_market(vf, os.path.join(tmp, "F.mtx"))
    with open(os.path.join(tmp, "F.mtx")) as f:
        text = f.read().splitlines()
    entries = [line for line in text[1:] if not line.startswith("%")][1:]
    check(text[0] == "%%MatrixMarket matrix coordinate real general" and len(entries) == 2,
          "a symmetric matrix is written general, both entries (%s, %d entries)"
          % (text[0], len(entries)))
    check(abs(scipy.io.mmread(os.path.join(tmp, "F.mtx")).tocsr() - vf.matrix).max() == 0,
          "and reads back as the matrix, to the bit")

closed = box(1.0, 3)
vf = hemirad.view_factors(closed, view_factor_rays=2048, seed=1)
g = vf.matrix.multiply(vf.area[:, None]).tocsr()
asym = abs(g - g.T).max() / g.max()
check(asym < 1e-12, "reciprocity: area_i F_ij = area_j F_ji to %.1e" % asym)
check(np.all(vf.sky == 0) and np.all(vf.back_face == 0), "a closed box: no sky, no back face")
sums = np.asarray(vf.matrix.sum(axis=1)).ravel()
check(np.allclose(sums, vf.row_sum, rtol=0, atol=1e-12), "ViewFactorRowSum is the matrix's row sum")
check(np.abs(sums - 1).max() > 1e-4, "before closure the row sums are estimates (%.2e from 1)"
      % np.abs(sums - 1).max())
vc = hemirad.view_factors(closed, view_factor_rays=2048, seed=1, view_factor_closure=True)
sums = np.asarray(vc.matrix.sum(axis=1)).ravel()
g = vc.matrix.multiply(vc.area[:, None]).tocsr()
check(np.abs(sums - 1).max() < 1e-10, "closure: every row sums to 1 (%.1e)" % np.abs(sums - 1).max())
check(abs(g - g.T).max() / g.max() < 1e-12, "closure keeps reciprocity")
ratio = vc.matrix.data / vf.matrix.data
check(abs(np.abs(ratio - 1).max() - vc.largest_correction) < 1e-12 and vc.largest_correction < 0.1,
      "the largest correction reported (%.3g) is the largest applied" % vc.largest_correction)

# --- the filter's ports ------------------------------------------------------
for mode in ("WithRadiosity", "Only"):
    settings = hemirad.options.resolve({"view_factor_mode": mode, "view_factor_rays": 2048,
                                        "seed": 1}, "test")
    out, _, table, _ = pipeline.run_filter(closed, settings)
    names = [table.GetColumnName(c) for c in range(table.GetNumberOfColumns())]
    check(names == ["i", "j", "F", "StdError"], "%s: port 2 columns %s" % (mode, names))
    f_table, _ = from_table(table, closed.GetNumberOfCells())
    check(abs(f_table - vf.matrix).max() == 0, "%s: the table is the matrix, to the bit" % mode)
    has_radiosity = out.GetCellData().GetArray("Radiosity") is not None
    check(has_radiosity == (mode == "WithRadiosity"), "%s: Radiosity array present: %s"
          % (mode, has_radiosity))

# --- the command line ---------------------------------------------------------
def view_factors_cli(tmp, mesh, name, rays, matrix="F.mtx"):
    """`pvpython -m hemirad` on `mesh` (written to tmp/name) with --view-factors
    tmp/matrix (and `rays` a row, seed 1, unless rays is None): the finished
    process and the matrix's path."""
    scene = os.path.join(tmp, name)
    pipeline.write_vtp(mesh, scene)
    mtx = os.path.join(tmp, matrix)
    env = dict(os.environ, PYTHONPATH=os.path.join(build_dir(), "python"))
    options = [] if rays is None else ["--view-factor-rays", str(rays), "--seed", "1"]
    p = subprocess.run([PVPYTHON, "-m", "hemirad", scene, "--view-factors", mtx] + options,
                       capture_output=True, text=True, env=env, timeout=300)
    return p, mtx


with tempfile.TemporaryDirectory() as tmp:
    p, mtx = view_factors_cli(tmp, closed, "box.vtp", 2048)
    check(p.returncode == 0 and "view factors: 54 cells" in p.stdout,
          "--view-factors: exit %d, %s" % (p.returncode, (p.stdout + p.stderr).strip()[-300:]))
    if p.returncode == 0:
        read = scipy.io.mmread(mtx).tocsr()
        check(abs(read - vf.matrix).max() == 0, "the .mtx file is the matrix, to the bit")
        check(not os.path.exists(os.path.join("out", "box.vtu")), "Only: no radiosity file")
        rows = np.loadtxt(mtx[:-4] + ".patches.csv", delimiter=",", skiprows=1)
        check(rows.shape == (54, 6) and np.allclose(rows[:, 2], vf.row_sum, rtol=0, atol=1e-15),
              "F.patches.csv: a row per cell with its row sum")
    p, _ = view_factors_cli(tmp, closed, "box.vtp", None, "F.txt")
    check(p.returncode == 2 and "must be a .mtx file" in p.stderr, "--view-factors X.txt refused")

# --- vertex and line cells: every per-cell output by input cell id ---------------
# The filter's output drops them (they come first: input cells 0-2 here), but
# the matrix names cells by input id; the per-cell arrays, the areas and the
# .patches.csv's cell column were by output cell (24 values for 27 rows).
mixed = box(1.0, 2, verts=[(0,), (5,)], lines=[(0, 1)])
with warnings.catch_warnings():
    warnings.simplefilter("ignore", hemirad.HemiRadWarning)  # "Ignored 2 vertex cells ..."
    vm = hemirad.view_factors(mixed, view_factor_rays=1024, seed=1)
vp = hemirad.view_factors(box(1.0, 2), view_factor_rays=1024, seed=1)
per_cell = ("row_sum", "row_sum_std_error", "sky", "back_face", "area")
check(vm.matrix.shape == (27, 27) and all(len(getattr(vm, a)) == 27 for a in per_cell),
      "27 input cells: a 27 x 27 matrix and 27 values in each of %s (%s)"
      % (", ".join(per_cell), [len(getattr(vm, a)) for a in per_cell]))
check(list(getattr(vm, "cell_id", [])) == list(range(3, 27)), "cell_id: output cell k is input cell k + 3")
check(abs(vm.matrix[3:, 3:] - vp.matrix).max() == 0 and vm.matrix[:3].nnz == 0 and
      vm.matrix[:, :3].nnz == 0, "the quads' factors are those of the box alone, shifted by 3")
if vm.matrix.shape == (27, 27) and len(vm.row_sum) == 27 and len(vm.area) == 27:
    sums = np.asarray(vm.matrix.sum(axis=1)).ravel()
    check(np.allclose(sums, vm.row_sum, rtol=0, atol=1e-12) and np.all(vm.row_sum[:3] == 0),
          "row_sum[i] is the matrix's row i (0 for the vertex and line cells)")
    check(np.array_equal(vm.area, [0.0] * 3 + [0.25] * 24) and
          np.array_equal(vm.sky[3:], vp.sky) and np.array_equal(vm.back_face[3:], vp.back_face),
          "area, sky and back_face by input cell id (0 for the vertex and line cells)")
    g = vm.matrix.multiply(vm.area[:, None]).tocsr()
    check(abs(g - g.T).max() / g.max() < 1e-12, "reciprocity with vf.area by input cell id")
with tempfile.TemporaryDirectory() as tmp:
    p, mtx = view_factors_cli(tmp, mixed, "mixed.vtp", 1024)
    check(p.returncode == 0, "--view-factors with vertex and line cells: exit %d, %s"
          % (p.returncode, (p.stdout + p.stderr).strip()[-300:]))
    if p.returncode == 0:
        read = scipy.io.mmread(mtx).tocsr()
        rows = np.loadtxt(mtx[:-4] + ".patches.csv", delimiter=",", skiprows=1)
        cell = rows[:, 0].astype(int)
        check(list(cell) == list(range(3, 27)), "F.patches.csv names the rows by input cell id")
        check(read.shape == (27, 27) and
              np.allclose(rows[:, 2], np.asarray(read.sum(axis=1)).ravel()[cell],
                          rtol=0, atol=1e-14) and np.all(rows[:, 1] == 0.25),
              "F.patches.csv joins the .mtx: its row sums are the .mtx's rows cell + 1")

# --- grey body: a convex body in a black enclosure -------------------------------
enclosure = box(4.0, 4)
sphere = vtkSphereSource()
sphere.SetRadius(0.5)
sphere.SetThetaResolution(16)
sphere.SetPhiResolution(16)
sphere.Update()
append = vtkAppendPolyData()
append.AddInputData(enclosure)
append.AddInputData(sphere.GetOutput())
append.Update()
mesh = append.GetOutput()
ne, n = enclosure.GetNumberOfCells(), mesh.GetNumberOfCells()
t1, t2, eps1 = 400.0, 300.0, 0.6
add_arrays(mesh, Temperature=np.r_[np.full(ne, t2), np.full(n - ne, t1)],
           Emissivity=np.r_[np.full(ne, 1.0), np.full(n - ne, eps1)],
           SurfaceId=np.r_[np.zeros(ne), np.ones(n - ne)])
q_exact = eps1 * SIGMA * (t1 ** 4 - t2 ** 4)
for label, extra in (("default estimator", {}),
                     ("plain shooting", {"estimator": "Shooting", "control_variate": False,
                                         "direct_light": False})):
    out, stats = hemirad.solve(mesh, rays=2_000_000, batches=32, seed=3, **extra)
    cd = out.GetCellData()
    q = vtk_to_numpy(cd.GetArray("NetRadiativeFlux"))[ne:]
    # q = E - eps H and B = E + (1 - eps) H: SE(q) = eps / (1 - eps) SE(B).
    se = vtk_to_numpy(cd.GetArray("RadiosityStdError"))[ne:, 0] * eps1 / (1 - eps1)
    if not extra:
        worst = np.abs(q / q_exact - 1).max()
        check(worst < 1e-12, "%s: q = eps sigma (T1^4 - T2^4) = %.3f W/m^2 on every patch "
              "to %.1e" % (label, q_exact, worst))
    else:
        z = (q - q_exact) / se
        check(np.all(se > 0) and np.abs(z).max() < 6,
              "%s: every patch within 6 SE of %.3f W/m^2 (max |z| %.2f)" % (label, q_exact,
                                                                          np.abs(z).max()))
    power = dict(zip(stats["NetPowerSurfaceId"], stats["SurfaceNetPower"]))
    left = stats["UnshotPower"][0] + stats["EscapedPower"][0] - stats["GatheringSurplusPower"][0]
    total = sum(power.values())
    check(abs(total - left) <= 1e-9 * stats["TotalEmittedPower"][0],
          "%s: the surfaces' net powers add up to %.4g W, what the balance leaves (%.4g W)"
          % (label, total, left))

# The same materials from a material file: the same result, to the bit.
plain = vtkAppendPolyData()
plain.AddInputData(enclosure)
plain.AddInputData(sphere.GetOutput())
plain.Update()
by_file = add_arrays(plain.GetOutput(), SurfaceId=np.r_[np.zeros(ne), np.ones(n - ne)])
grey_file = {"0": {"temperature": t2}, "1": {"temperature": t1, "emissivity": eps1}}
out_a, _ = hemirad.solve(mesh, rays=200_000, seed=4)
out_b, _ = hemirad.solve(by_file, rays=200_000, seed=4, materials=grey_file)
qa, qb = (vtk_to_numpy(o.GetCellData().GetArray("NetRadiativeFlux")) for o in (out_a, out_b))
check(np.array_equal(qa, qb), "a grey-body material file gives the arrays' result, to the bit")
for bad, words, what in (
        ({"0": {"temperature": 300}, "1": {"reflectance": 0.5}}, ["either", "not both"],
         "a material file mixing both kinds"),
        ({"1": {"temperature": 400}}, ["cells get no temperature", "cell 0"],
         "cells left without a temperature"),
        ({"*": {"emissivity": 1.5}}, ["emissivity", "(0, 1]"], "an emissivity of 1.5"),
        ({"*": {"temperature": [300, 300, 300]}}, ["temperature", "one number"],
         "a list as a temperature")):
    try:
        hemirad.solve(by_file, rays=1000, materials=bad)
        check(False, "%s: no error" % what)
    except (pipeline.PipelineError, ValueError) as e:
        check(all(w in str(e) for w in words), "%s: %s" % (what, e))

# --- errors -------------------------------------------------------------------
def rejected(mesh, expected, what, **options):
    try:
        hemirad.solve(mesh, rays=1000, **options)
        check(False, "%s: no error" % what)
    except pipeline.PipelineError as e:
        check(all(x in str(e) for x in expected), "%s: %s" % (what, e))


both = add_arrays(parallel_squares(1.0), Temperature=[300.0, 300.0])
rejected(both, ["cell 0", "Temperature", "Emission", "either"], "Temperature and Emission arrays")
grey = add_arrays(box(1.0, 1), Temperature=[300.0] * 6, Emissivity=[0.5, 0.5, 0.0, 0.5, 0.5, 0.5])
rejected(grey, ["cell 2", "Emissivity", "is 0", "(0, 1]"], "an emissivity of 0")
cold = add_arrays(box(1.0, 1), Temperature=[300.0, -1.0, 300, 300, 300, 300])
rejected(cold, ["cell 1", "Temperature", "is -1", ">= 0 K"], "a negative temperature")
no_t = add_arrays(box(1.0, 1), Emissivity=[0.5] * 6)
rejected(no_t, ["Emissivity", "Temperature (K)"], "an emissivity without temperatures")
try:
    hemirad.view_factors(closed, view_factor_patches=[1000])
    check(False, "a row id beyond the cells: no error")
except pipeline.PipelineError as e:
    check("cell 1000" in str(e), "a row id beyond the cells: %s" % e)
rows = hemirad.view_factors(closed, view_factor_patches=[3, 7], view_factor_rays=512)
computed = np.flatnonzero(rows.row_sum)
check(list(computed) == [3, 7] and not rows.reciprocal and
      set(rows.matrix.tocoo().row) == {3, 7}, "view_factor_patches computes those rows alone")

finish()
