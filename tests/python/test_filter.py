"""vtkHemisphereRadiosity and vtkCornellBoxSource through the Python wrapping."""
import math

import numpy as np

from hemirad import vtkCornellBoxSource, vtkHemisphereRadiosity
from testing import Messages, cell_array, check, field, finish, parallel_squares, polydata


def run(data, **props):
    f = vtkHemisphereRadiosity()
    f.SetInputData(data)
    f.SetStrategy(0)  # Uniform unless a test asks otherwise (also the default)
    for k, v in props.items():
        getattr(f, "Set" + k)(v)
    msgs = Messages(f)
    f.Update()
    return f.GetOutput(), msgs, f


# --- The Cornell box: finite, positive, colour bleeding where expected. -------
box = vtkCornellBoxSource()
box.SetResolution(8)
box.Update()
cb = box.GetOutput()
check(cb.GetNumberOfCells() == 19 * 64, "Cornell box has 19 x 8^2 patches")
out, msgs, _ = run(cb, Rays=1000000, Seed=1)
check(not msgs.errors and not msgs.warnings, "Cornell box solve: no errors or warnings %s"
      % (msgs.errors + msgs.warnings))
B = cell_array(out, "Radiosity")
se = cell_array(out, "RadiosityStdError")
sid = cell_array(out, "SurfaceId")
check(B.shape == (1216, 3) and np.isfinite(B).all(), "Radiosity: 1216 finite RGB tuples")
for name, comps in (("Irradiance", 3), ("Emission", 3), ("Reflectance", 3),
                    ("RadiosityStdError", 3), ("SurfaceId", 1), ("TransportRays", 1),
                    ("SubdivisionRays", 1), ("VisualComplexity", 1)):
    a = out.GetCellData().GetArray(name)
    check(a is not None and a.GetNumberOfComponents() == comps,
          "%s present with %d components" % (name, comps))
# Everything outside the blocks' footprints is lit: positive radiosity.
centres = np.array([np.mean([cb.GetPoint(cb.GetCell(i).GetPointId(k)) for k in range(4)], 0)
                    for i in range(cb.GetNumberOfCells())])
walls = np.isin(sid, [1, 2, 3, 4, 5, 6, 7, 8])
check((B[walls] > 0).all(), "every wall, ceiling and light patch has positive radiosity")
rel = se[walls] / np.maximum(B[walls], 1e-12)
check(np.isfinite(se).all() and (se[walls] > 0).all() and (rel < 0.5).all()
      and np.median(rel) < 0.05,
      "standard errors finite and positive on walls, all below 50%%, median %.3f below 5%%"
      % np.median(rel))
# Colour bleeding: white surfaces near the red wall (x ~ 0.55) are redder, and
# near the green wall (x = 0) greener, than white surfaces in the middle (the
# light itself is yellowish, so absolute R/G says nothing). Measured: 2.3,
# 1.2 and about 1.6; the thresholds are far from the noise (SE ~1%).
def rg(mask):
    return B[mask, 0].sum() / B[mask, 1].sum()
white = np.isin(sid, [0, 1, 2, 3, 4, 5])
near_red = white & (centres[:, 0] > 0.45)
near_green = white & (centres[:, 0] < 0.10)
middle = white & (centres[:, 0] > 0.22) & (centres[:, 0] < 0.34)
check(rg(near_red) > 1.2 * rg(middle), "white near the red wall is reddish: R/G %.3f vs %.3f"
      % (rg(near_red), rg(middle)))
check(rg(near_green) < 0.9 * rg(middle), "white near the green wall is greenish: R/G %.3f vs %.3f"
      % (rg(near_green), rg(middle)))
check(B[sid == 7][:, 0].mean() > 3 * B[sid == 7][:, 1].mean(), "the red wall is red")
check(B[sid == 6][:, 1].mean() > 1.5 * B[sid == 6][:, 0].mean(), "the green wall is green")
# Field data: energy balance to 1e-9; totals consistent.
emitted = field(out, "TotalEmittedPower")
check(abs(emitted[0] - 53.407 * 0.130 * 0.105) < 1e-9, "emitted power = E x light area")
check(field(out, "EnergyBalanceError") < 1e-9, "EnergyBalanceError < 1e-9")
parts = [sum(c) for c in zip(field(out, "AbsorbedPower"), field(out, "EscapedPower"),
                             field(out, "UnshotPower"))]
surplus = field(out, "GatheringSurplusPower")
check(all(abs(p - e - s) < 1e-9 * e for p, e, s in zip(parts, emitted, surplus)),
      "absorbed + escaped + unshot = emitted + gathering surplus per channel")
check(all(abs(s) < 0.01 * e for s, e in zip(surplus, emitted)),
      "the gathering surplus is below 1% of the emitted power")
check(field(out, "Strategy") == "Uniform" and field(out, "Converged") == 1
      and field(out, "Partial") == 0, "Strategy, Converged and Partial field data")
check(field(out, "TransportRays") == cell_array(out, "TransportRays").sum() <= 1000000,
      "TransportRays: field = sum of cells <= budget")

# --- Determinism: 1 and 2 threads, bitwise. --------------------------------
one, _, _ = run(cb, Rays=200000, Seed=3, NumberOfThreads=1)
two, _, _ = run(cb, Rays=200000, Seed=3, NumberOfThreads=2)
check(np.array_equal(cell_array(one, "Radiosity"), cell_array(two, "Radiosity"))
      and np.array_equal(cell_array(one, "RadiosityStdError"), cell_array(two, "RadiosityStdError")),
      "1 and 2 threads give bitwise-identical Radiosity and RadiosityStdError")

# --- Form factor through the filter: parallel unit squares, F = 0.199825. ---
F = 0.199825
rays = 400000
out, msgs, _ = run(parallel_squares(), Rays=rays, Seed=5)
H = cell_array(out, "Irradiance")[1, 0]
check(abs(H - F) < 6 * math.sqrt(F * (1 - F) / rays), "receiver irradiance %.5f = F within 6 sigma" % H)

# --- Materials: grey arrays, defaults, renamed arrays. ----------------------
sq = parallel_squares()
sq.GetCellData().GetArray("Reflectance").SetName("rho")
out, msgs, _ = run(sq, Rays=1000, ReflectanceArrayName="rho")
check(np.allclose(cell_array(out, "Reflectance"), 0.0), "a renamed 1-component reflectance array is used")
sq.GetCellData().GetArray("rho").SetValue(1, 1.5)
out, msgs, _ = run(sq, Rays=1000, ReflectanceArrayName="rho")
check(any("array 'rho' channel 0 is 1.5" in e for e in msgs.errors),
      "a bad value in a renamed array is reported with the array's name: %s" % msgs.errors[-1:])
sq.GetCellData().GetArray("rho").SetValue(1, 0.0)
out, msgs, _ = run(sq, Rays=1000, DefaultReflectance=0.25)
check(np.allclose(cell_array(out, "Reflectance"), 0.25), "without a reflectance array: DefaultReflectance")

# --- Cell types: triangles, quads, concave polygons, strips; verts/lines dropped.
pts = [(0, 0, 0), (2, 0, 0), (2, 2, 0), (1, 0.5, 0), (0, 2, 0),  # concave pentagon (arrow)
       (0, 0, 1), (0, 2, 1), (2, 0, 1), (2, 2, 1)]                 # strip above, facing down
data = polydata(pts, [(0, 1, 2, 3, 4)], strips=[(5, 6, 7, 8)], verts=[(0,)], lines=[(0, 1)],
                reflectance=[0.5, 0.5, 0.5, 0.5], emission=[0.0, 0.0, 1.0, 0.0])
out, msgs, _ = run(data, Rays=20000)
check(out.GetNumberOfCells() == 2 and out.GetNumberOfVerts() == 0 and out.GetNumberOfLines() == 0,
      "vertex and line cells are dropped from the output")
check(any("Ignored 1 vertex cell and 1 line cell: " in w for w in msgs.warnings),
      "one warning counts the dropped cells of each kind")
B = cell_array(out, "Radiosity")
check(np.isfinite(B).all() and B[1, 0] > 0, "the strip (receiver) is lit by the concave polygon")
# The concave pentagon's area is 2.5 m^2 (shoelace); a fan from its first
# vertex would cover 3.5 m^2, so the emitted power checks the triangulation.
check(abs(field(out, "TotalEmittedPower")[0] - 2.5) < 1e-9,
      "concave polygon area (2.5 m^2) from its triangulation: emitted %.6f"
      % field(out, "TotalEmittedPower")[0])

# --- Hemisphere strategies through the filter: same answer as Uniform. -----
# Per patch, z = (B_s - B_u) / sqrt(se_s^2 + se_u^2) is ~ Student t (7 dof,
# variance 1.4) for unbiased estimators: the mean of z over 1216 patches is
# within 0.2 (6 sigma) of 0 and the mean of z^2 below 2.5.
ref, _, _ = run(cb, Rays=2000000, Seed=11)
Bu, su = cell_array(ref, "Radiosity"), cell_array(ref, "RadiosityStdError")
for strategy, name in ((1, "LocalDensity"), (2, "GlobalDensity"), (3, "GlobalDensityDynamic"),
                       (4, "VisibleSurface"), (5, "VisibleSurfaceNeighbours"),
                       (6, "VisibleSurfaceDynamic"), (7, "Auto")):
    for sub in (0, 1):
        out, msgs, _ = run(cb, Rays=2000000, Seed=12, Strategy=strategy, Subdivision=sub)
        label = "%s/%s" % (name, ("Regular", "Adaptive")[sub])
        check(not msgs.errors and field(out, "Strategy") == name, label + ": runs, Strategy field")
        Bs, ss = cell_array(out, "Radiosity"), cell_array(out, "RadiosityStdError")
        lit = (su[:, 1] > 0) & (ss[:, 1] > 0)
        z = (Bs[lit, 1] - Bu[lit, 1]) / np.sqrt(ss[lit, 1] ** 2 + su[lit, 1] ** 2)
        check(abs(z.mean()) < 0.2 and (z ** 2).mean() < 2.5,
              "%s agrees with Uniform: mean z %.3f, mean z^2 %.2f over %d patches"
              % (label, z.mean(), (z ** 2).mean(), lit.sum()))
        sub_rays = cell_array(out, "SubdivisionRays")
        probes = "Global" not in name  # GlobalDensity counts centroids, traces no probe
        check(field(out, "SubdivisionRays") == sub_rays.sum() and (sub_rays.sum() > 0) == probes
              and field(out, "SubdivisionRays") + field(out, "TransportRays") <= 2000000,
              label + ": subdivision rays counted per patch and within the budget")
        vc = cell_array(out, "VisualComplexity")
        check(((vc == 0) | (vc >= 4)).all() and vc.max() >= 4,
              label + ": subdivided patches have >= 4 leaves")
        check(field(out, "EnergyBalanceError") < 1e-9, label + ": energy balance")

# --- Orientation of star-shaped polygons: a 5-point star listed counter-
# clockwise seen from +z must face +z (a corner-sum normal would flip it).
import math as _m
star = []
for k in range(10):
    r = 1.0 if k % 2 == 0 else 0.4
    a = _m.pi / 2 + k * _m.pi / 5
    star.append((r * _m.cos(a), r * _m.sin(a), 0.0))
pts = star + [(-2, -2, 0.5), (-2, 2, 0.5), (2, 2, 0.5), (2, -2, 0.5)]
data = polydata(pts, [tuple(range(10)), (10, 11, 12, 13)], reflectance=[0.0, 0.0],
                emission=[1.0, 0.0])
out, msgs, _ = run(data, Rays=20000)
H = cell_array(out, "Irradiance")[1, 0]
check(H > 0.05, "a star polygon emits towards its normal side: receiver irradiance %.4f" % H)


# --- RadiosityColor: Radiosity tone-mapped to sRGB bytes. --------------------
def srgb_bytes(linear):
    c = np.clip(linear, 0.0, 1.0)
    e = np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)
    return np.floor(255.0 * e + 0.5).astype(int)  # round half away from zero (c >= 0)


# Two squares facing away from each other, reflectance 0: B = E exactly.
pts = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, -1), (0, 1, -1), (1, 1, -1), (1, 0, -1)]
grey = polydata(pts, [(0, 1, 2, 3), (4, 5, 6, 7)], reflectance=[0.0, 0.0], emission=[1.0, 0.5])
out, msgs, _ = run(grey, Rays=1000, WhitePoint=1.0)
col = cell_array(out, "RadiosityColor")
check(out.GetCellData().GetArray("RadiosityColor").GetDataTypeAsString() == "unsigned char"
      and col.shape == (2, 3), "RadiosityColor: unsigned char RGB per cell")
# sRGB(1) = 1 -> 255; sRGB(0.5) = 1.055 * 0.5^(1/2.4) - 0.055 = 0.7354 -> 188.
check((col[0] == 255).all() and (col[1] == 188).all(),
      "WhitePoint 1: B = 1 -> 255, B = 0.5 -> 188 (got %s)" % col.tolist())
out, _, _ = run(grey, Rays=1000, WhitePoint=1.0, Exposure=-1.0)
col = cell_array(out, "RadiosityColor")
# Exposure -1 halves: 0.5 -> 188, 0.25 -> sRGB 0.5371 -> 137.
check((col[0] == 188).all() and (col[1] == 137).all(),
      "Exposure -1 stop: B = 1 -> 188, B = 0.5 -> 137 (got %s)" % col.tolist())
out, _, _ = run(grey, Rays=1000)
col = cell_array(out, "RadiosityColor")
# Every patch emits: the white point is the 90th percentile over all of them,
# 0.5 + 0.9 x (1 - 0.5) = 0.95; B = 1 saturates, 0.5 / 0.95 = 0.526 -> sRGB 0.752 -> 192.
check(abs(field(out, "RadiosityColorWhitePoint") - 0.95) < 1e-12 and (col[0] == 255).all()
      and (col[1] == srgb_bytes(0.5 / 0.95)).all() and srgb_bytes(0.5 / 0.95) == 192,
      "automatic white point 0.95 (90th percentile): %s" % col.tolist())
# White balance: a yellowish light looks white, a grey one is unchanged.
warm = polydata(pts, [(0, 1, 2, 3), (4, 5, 6, 7)], reflectance=[0.0, 0.0],
                emission=[[2.0, 1.0, 0.5], [0.0, 0.0, 0.0]])
out, _, _ = run(warm, Rays=1000, WhitePoint=2.0)
col = cell_array(out, "RadiosityColor")
y = 0.2126 * 2 + 0.7152 * 1 + 0.0722 * 0.5
check((col[0] == srgb_bytes(y / 2.0)).all(), "WhiteBalance: the light's own colour is grey "
      "of its luminance (%s, expected %d)" % (col[0].tolist(), srgb_bytes(y / 2.0)))
out, _, _ = run(warm, Rays=1000, WhitePoint=2.0, WhiteBalance=False)
col = cell_array(out, "RadiosityColor")
check(col[0].tolist() == srgb_bytes(np.array([2.0, 1.0, 0.5]) / 2.0).tolist() == [255, 188, 137],
      "WhiteBalance off: (2, 1, 0.5) W/m^2 / 2 -> %s" % col[0].tolist())

# The Cornell box: every byte follows the documented mapping; the look.
out, msgs, _ = run(cb, Rays=1000000, Seed=1)
B, E = cell_array(out, "Radiosity"), cell_array(out, "Emission")
col = cell_array(out, "RadiosityColor")
power = (E * 0.130 * 0.105 / 64).sum(axis=0)  # every light patch has the same area
balance = power / (power @ [0.2126, 0.7152, 0.0722])
Y = (B / balance) @ [0.2126, 0.7152, 0.0722]
W = np.percentile(Y[E.sum(axis=1) == 0], 90)
check(abs(field(out, "RadiosityColorWhitePoint") - W) < 1e-9 * W,
      "Cornell box white point = 90th percentile of the balanced luminance (%.4f)" % W)
check(np.array_equal(col, srgb_bytes(B / balance / W)),
      "Cornell box: every RadiosityColor byte = sRGB(clamp(B / balance / W))")
mean = {s: col[sid == s].mean(axis=0) for s in range(9)}
check((col[sid == 8] == 255).all(), "the light is white")
# Convergence history as field data (the CLI's --plot reads it).
hist = out.GetFieldData().GetArray("ConvergenceHistory")
bh = out.GetFieldData().GetArray("BatchHistory")
h = np.array([hist.GetTuple(i) for i in range(hist.GetNumberOfTuples())])
b = np.array([bh.GetTuple(i) for i in range(bh.GetNumberOfTuples())])
check(h.shape[1] == 5 and list(np.unique(h[:, 0])) == list(range(8))
      and h[-1, 2] == field(out, "TransportRays") and (np.diff(h[:, 2]) > 0).all()
      and (h[h[:, 0] == 7][-1, 4] <= 1e-3) and field(out, "Iterations") == h[:, 1].max(),
      "ConvergenceHistory: (batch, iteration, rays, seconds, unshot) per iteration, %d rows"
      % len(h))
check(b.shape == (8, 4) and b[0, 3] == 0 and b[-1, 3] > 0 and b[-1, 1] == h[-1, 2],
      "BatchHistory: one row per batch, relative error %.4f after 8 batches" % b[-1, 3])
check(mean[7][0] > 2 * mean[7][1] and mean[6][1] > 1.5 * mean[6][0],
      "the left wall is red %s, the right wall green %s" % (mean[7].round(), mean[6].round()))
check(abs(mean[4][0] - mean[4][2]) < 0.2 * mean[4][1] and mean[4].min() > 100,
      "the white walls look light grey, not yellow: back wall %s" % mean[4].round())
finish()
