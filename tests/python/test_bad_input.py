"""Bad input: a clear message naming the problem, never a crash or NaN."""
import math

import numpy as np

from hemirad import vtkCornellBoxSource, vtkHemisphereRadiosity
from testing import Messages, cell_array, check, field, finish, parallel_squares, polydata
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.util.numpy_support import numpy_to_vtk


def run(data, **props):
    f = vtkHemisphereRadiosity()
    f.SetInputData(data)
    f.SetRays(props.pop("Rays", 20000))
    for k, v in props.items():
        getattr(f, "Set" + k)(v)
    msgs = Messages(f)
    f.Update()
    return f.GetOutput(), msgs


def set_material(data, name, values):
    arr = numpy_to_vtk(np.asarray(values, dtype=float), deep=1)
    arr.SetName(name)
    data.GetCellData().AddArray(arr)
    return data


def rejected(data, *needles, what):
    out, msgs = run(data)
    text = " ".join(msgs.errors)
    check(len(msgs.errors) == 1 and all(n in text for n in needles),
          "%s: one error naming %s (got: %s)" % (what, ", ".join(needles),
                                                  text.strip().splitlines()[-1] if text else ""))
    check(out.GetNumberOfCells() == 0, "%s: no output cells" % what)


rejected(set_material(parallel_squares(), "Reflectance", [0.5, 1.0]),
         "cell 1", "Reflectance", "is 1", "[0, 1)", what="reflectance 1")
rejected(set_material(parallel_squares(), "Reflectance", [[0.5, 0.5, 0.5], [0.2, -0.1, 0.2]]),
         "cell 1", "Reflectance array 'Reflectance' channel 1 is -0.1", what="negative reflectance")
rejected(set_material(parallel_squares(), "Emission", [-1.0, 0.0]),
         "cell 0", "Emission", "is -1", what="negative emission")
rejected(set_material(parallel_squares(), "Emission", [float("nan"), 0.0]),
         "cell 0", "Emission", "nan", what="NaN emission")
rejected(set_material(parallel_squares(), "Emission", [float("inf"), 0.0]),
         "cell 0", "Emission", "inf", what="infinite emission")
rejected(set_material(parallel_squares(), "Reflectance", [[0.1, 0.2], [0.1, 0.2]]),
         "Reflectance", "2 components", "1 (grey) or 3 (RGB)", what="2-component reflectance")
short = parallel_squares()
short.GetCellData().GetArray("Reflectance").SetNumberOfTuples(1)
rejected(short, "Reflectance", "1 tuples for 2 cells", what="reflectance array shorter than the cells")
bad = parallel_squares()
bad.GetPoints().SetPoint(6, 1.0, float("nan"), 1.0)
rejected(bad, "point 6", "non-finite", what="NaN point")

# Every rejection names the array, the cell, the value and what is accepted
# (issue #5 part 6); the cases above check most of the values, these the rest.
def rejected_with(data, needles, what, **props):
    out, msgs = run(data, **props)
    text = " ".join(msgs.errors)
    check(len(msgs.errors) == 1 and all(n in text for n in needles),
          "%s: one error with %s (got: %s)" % (what, " | ".join(needles),
                                                text.strip().splitlines()[-1:]))
    check(out.GetNumberOfCells() == 0, "%s: no output cells" % what)


rejected_with(set_material(parallel_squares(), "Reflectance", [[0.5] * 3, [0.2, 0.2, float("nan")]]),
              ["cell 1: Reflectance array 'Reflectance' channel 2 is nan", "must be in [0, 1)"],
              "NaN reflectance")
rejected_with(set_material(parallel_squares(), "Reflectance", [float("inf"), 0.5]),
              ["cell 0: Reflectance array 'Reflectance' channel 0 is inf", "[0, 1)"],
              "infinite reflectance")
rejected_with(set_material(parallel_squares(), "Reflectance", [0.5, 1.5]),
              ["cell 1: Reflectance array 'Reflectance' channel 0 is 1.5", "[0, 1)",
               "would create energy"], "reflectance above 1")
rejected_with(set_material(parallel_squares(), "E", [[1, 1, 1], [0, float("-inf"), 0]]),
              ["cell 1: Emission array 'E' channel 1 is -inf", "must be finite and >= 0"],
              "-inf emission in a renamed RGB array", EmissionArrayName="E")
rejected_with(set_material(parallel_squares(), "Emission", [1e300, 0.0]),
              ["cell 0: Emission array 'Emission' channel 0 is 1e+300", "at most 1e100"],
              "huge emission")
rejected_with(set_material(parallel_squares(), "Emission", [1.0, 1e-200]),
              ["cell 1: Emission array 'Emission' channel 0 is 1e-200",
               "0 or at least 1e-100"], "emission whose square underflows")
# Several bad cells: the lowest id is named (the filter orders patches by a
# key of their own, not by cell id), and the others are counted.
source = vtkCornellBoxSource()
source.Update()
box = vtkPolyData()
box.DeepCopy(source.GetOutput())
reflectance = box.GetCellData().GetArray("Reflectance")
for cell in (57, 3, 21):
    reflectance.SetTuple3(cell, 0.5, 1.25, 0.5)
rejected_with(box, ["cell 3: Reflectance array 'Reflectance' channel 1 is 1.25",
                    "(and 2 other cells with a bad material)"],
              "three bad cells: the lowest named, the rest counted")
rejected_with(set_material(parallel_squares(), "Emission", [-1.0, 0.0]),
              ["cell 0: Emission array 'Emission' channel 0 is -1", "must be finite and >= 0"],
              "negative emission: what is accepted")
bad = parallel_squares()
bad.GetPoints().SetPoint(6, 1.0, float("inf"), 1.0)
rejected_with(bad, ["point 6 (of cell 1) has a non-finite coordinate (1, inf, 1)",
                    "every coordinate must be finite"], "infinite point, with its cell")
bad = parallel_squares()
bad.GetPoints().SetPoint(2, float("nan"), 1.0, 0.0)
rejected_with(bad, ["point 2 (of cell 0) has a non-finite coordinate (nan, 1, 0)"],
              "NaN point, with its cell")
rejected_with(set_material(parallel_squares(), "SurfaceId", [0.0, 2.5]),
              ["cell 1: SurfaceId array 'SurfaceId' is 2.5", "must be an integer"],
              "fractional SurfaceId")
rejected_with(set_material(parallel_squares(), "sid", [float("nan"), 1.0]),
              ["cell 0: SurfaceId array 'sid' is nan", "must be an integer"],
              "NaN SurfaceId in a renamed array", SurfaceIdArrayName="sid")

# Zero-area cells: a warning naming the first one, the rest is solved.
pts = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (0, 1, 1), (1, 1, 1), (1, 0, 1),
       (0, 0, 0.5), (0.5, 0, 0.5), (1, 0, 0.5)]
data = polydata(pts, [(0, 1, 2, 3), (4, 5, 6, 7), (8, 9, 10), (8, 8, 9)],
                reflectance=[0.0, 0.0, 0.5, 0.5], emission=[1.0, 0.0, 2.0, 0.0])
out, msgs = run(data)
check(not msgs.errors and any("2 cells have zero area" in w and "cell 2" in w for w in msgs.warnings),
      "zero-area cells: a warning with their count and the first cell (%s)" % msgs.warnings)
B = cell_array(out, "Radiosity")
check(out.GetNumberOfCells() == 4 and np.isfinite(B).all(), "zero-area cells: finite output for all cells")
check(np.allclose(B[2], 2.0) and np.allclose(cell_array(out, "Irradiance")[2:], 0.0),
      "zero-area cells: Radiosity = Emission, Irradiance 0")
check(abs(field(out, "TotalEmittedPower")[0] - 1.0) < 1e-12, "zero-area emitters emit nothing")

# No emitter: zero radiosity and a warning.
out, msgs = run(set_material(parallel_squares(), "Emission", [0.0, 0.0]))
check(not msgs.errors and any("no patch emits" in w for w in msgs.warnings),
      "no emitter: a warning")
check(np.array_equal(cell_array(out, "Radiosity"), np.zeros((2, 3))), "no emitter: zero radiosity")
check(field(out, "EnergyBalanceError") == 0.0, "no emitter: balance error 0")

# Empty input: empty output, no error, no warning.
out, msgs = run(vtkPolyData())
check(not msgs.errors and not msgs.warnings and out.GetNumberOfCells() == 0,
      "empty input: empty output without messages")

# Not converged: a warning that says why. The Cornell box (1216 patches) with
# 5000 rays cannot reach 1e-6: the budget runs out.
from hemirad import vtkCornellBoxSource
box = vtkCornellBoxSource()
box.Update()
out, msgs = run(box.GetOutput(), Rays=5000, ConvergenceThreshold=1e-6)
check(any("ConvergenceThreshold" in w and "Rays" in w for w in msgs.warnings),
      "budget spent before convergence: a warning naming Rays (%s)" % msgs.warnings)
check(field(out, "Converged") == 0 and np.isfinite(cell_array(out, "Radiosity")).all(),
      "not converged: Converged = 0, finite output")

finish()
