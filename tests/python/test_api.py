"""hemirad.solve: the Python API without proxies (output, statistics dict, hemispheres)."""
import warnings
import numpy as np

import hemirad
from hemirad import api, pipeline, vtkCornellBoxSource
from testing import cell_array, check, field, finish, parallel_squares
from vtkmodules.vtkCommonDataModel import vtkPolyData

box = vtkCornellBoxSource()
box.SetResolution(4)
box.Update()
scene = box.GetOutput()

# --- Same answer, bitwise, as pipeline.solve with the same options. ---
out, stats = hemirad.solve(scene, strategy="VisibleSurface", rays=100000, seed=4, max_level=2)
ref, _ = pipeline.solve(scene, strategy="VisibleSurface", rays=100000, seed=4, max_level=2)
for name in ("Radiosity", "Irradiance", "RadiosityStdError", "TransportRays"):
    check(np.array_equal(cell_array(out, name), cell_array(ref, name)),
          "hemirad.solve %s = pipeline.solve's, bitwise" % name)

# --- stats holds every field-data value, with its type. ---
fd = out.GetFieldData()
names = [fd.GetAbstractArray(i).GetName() for i in range(fd.GetNumberOfArrays())]
check(set(stats) == set(names), "stats has every field array (%s)" % sorted(set(names) ^ set(stats)))
for name in names:
    v, f = stats[name], field(out, name)
    if isinstance(v, np.ndarray):  # several tuples (ConvergenceHistory, BatchHistory)
        a = fd.GetArray(name)
        same = np.array_equal(v.reshape(-1), [a.GetValue(j) for j in range(a.GetNumberOfValues())])
    else:
        same = v == (tuple(f) if isinstance(f, list) else f)
    check(same, "stats[%s] = %r is the field value %r" % (name, v, f))
check(isinstance(stats["Iterations"], int) and isinstance(stats["Seed"], int) and
      stats["Seed"] == 4 and stats["Strategy"] == "VisibleSurface",
      "integer fields are ints, the strategy is a string")
check(isinstance(stats["UnshotPower"], tuple) and len(stats["UnshotPower"]) == 3,
      "RGB fields are 3-tuples")
emitted = np.array(stats["TotalEmittedPower"]) + np.array(stats["GatheringSurplusPower"])
parts = sum(np.array(stats[k]) for k in ("AbsorbedPower", "EscapedPower", "UnshotPower"))
check(np.allclose(parts, emitted, rtol=1e-9) and stats["EnergyBalanceError"] < 1e-9 and
      np.all(np.array(stats["BackFacePower"]) <= np.array(stats["AbsorbedPower"])),
      "the statistics balance: absorbed (back faces included) + escaped + unshot = emitted + surplus")

# --- The Solution object: unpacks as (output, stats); hemispheres and warnings. ---
sol = hemirad.solve(scene, strategy="VisibleSurface", rays=100000, seed=4, max_level=2,
                    glyph_patch_ids=[3, 50])
check(sol.output is sol[0] and sol.stats is sol[1] and len(sol) == 2, "Solution is (output, stats)")
check(set(cell_array(sol.hemispheres, "PatchId").tolist()) == {3, 50},
      "Solution.hemispheres has the requested patches' glyphs")
uni = hemirad.solve(scene, strategy="Uniform", rays=20000)
check(uni.hemispheres.GetNumberOfCells() == 0 and uni.stats["Strategy"] == "Uniform",
      "Uniform: no hemispheres")
dark = hemirad.solve(parallel_squares(), strategy="Uniform", rays=1000)
check(dark.warnings == [], "no warnings for a lit scene")
unlit = parallel_squares()
unlit.GetCellData().RemoveArray("Emission")
with warnings.catch_warnings(record=True) as issued:
    warnings.simplefilter("always")
    unlit_solution = hemirad.solve(unlit, rays=1000)
check(any("no patch emits" in w for w in unlit_solution.warnings),
      "the filter's warnings are in Solution.warnings")
check([str(w.message) for w in issued if issubclass(w.category, hemirad.HemiRadWarning)] ==
      unlit_solution.warnings and all(w.filename == __file__ for w in issued),
      "each warning is issued through Python's warnings module, at the caller's line")

seen = []
hemirad.solve(scene, rays=20000, progress=lambda f, text: seen.append((f, text)))
check(len(seen) > 0 and all(0.0 <= f <= 1.0 for f, _ in seen) and
      any("batch" in (t or "").lower() for _, t in seen),
      "progress=callable gets fractions in [0, 1] and the phase text (%d calls)" % len(seen))

bright = hemirad.solve(scene, strategy="Uniform", rays=20000, seed=2)
dim = hemirad.solve(scene, strategy="Uniform", rays=20000, seed=2, exposure=-1)
cb, cd = cell_array(bright.output, "RadiosityColor"), cell_array(dim.output, "RadiosityColor")
check(np.array_equal(cell_array(bright.output, "Radiosity"), cell_array(dim.output, "Radiosity"))
      and cb is not None and (cd <= cb).all() and (cd < cb).any(),
      "exposure=-1 darkens RadiosityColor, Radiosity unchanged")

# --- Reproducible for a seed; a different seed differs. ---
a = cell_array(hemirad.solve(scene, rays=50000, seed=9).output, "Radiosity")
b = cell_array(hemirad.solve(scene, rays=50000, seed=9, threads=1).output, "Radiosity")
c = cell_array(hemirad.solve(scene, rays=50000, seed=10).output, "Radiosity")
check(np.array_equal(a, b) and not np.array_equal(a, c),
      "same seed: bitwise equal on 1 thread and all; another seed differs")

# --- Inputs and mistakes. ---
grid = pipeline.to_unstructured_grid(scene)
g = hemirad.solve(grid, strategy="Uniform", rays=20000).output
check(g.GetNumberOfCells() == 304, "an unstructured grid is solved on its surface")
try:
    hemirad.solve(scene, rays=1000, max_levle=2)
    check(False, "an unknown option raises")
except TypeError as e:
    check("max_levle" in str(e) and "max_level" in str(e), "an unknown option names itself and "
          "the options: %s" % str(e)[:120])
try:
    hemirad.solve(scene, strategy="Best")
    check(False, "an unknown strategy raises")
except pipeline.PipelineError as e:
    check("strategy is 'Best'; it must be one of Uniform" in str(e), "an unknown strategy: %s" % e)
try:
    hemirad.solve(None)
    check(False, "None raises")
except pipeline.PipelineError as e:
    check("no input" in str(e), "None: %s" % e)
bad = parallel_squares()
bad.GetCellData().GetArray("Reflectance").SetValue(1, 1.5)
try:
    hemirad.solve(bad, rays=1000)
    check(False, "a bad reflectance raises")
except pipeline.PipelineError as e:
    check("cell 1" in str(e) and "1.5" in str(e), "the filter's error names the cell: %s" % e)
before = vtkPolyData()
before.DeepCopy(scene)
hemirad.solve(scene, rays=1000, materials={"*": {"reflectance": 0.3}})
check(np.array_equal(cell_array(scene, "Reflectance"), cell_array(before, "Reflectance")),
      "materials= does not change the caller's mesh")

# --- Documentation. ---
for fn in (hemirad.solve, api.Solution, pipeline.solve, pipeline.read_surface,
           pipeline.field_values, pipeline.plot_convergence, hemirad.materials.apply):
    check(fn.__doc__ and len(fn.__doc__) > 40, "%s has a docstring" % fn.__name__)
for opt in api.OPTIONS:
    check(opt in hemirad.solve.__doc__, "hemirad.solve's docstring names %s" % opt)

finish()
