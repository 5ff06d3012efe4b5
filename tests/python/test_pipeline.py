"""The batch pipeline (pvpython -m hemirad): readers, VTU export, PNG, summary."""
import os
import shutil
import subprocess
import tempfile

import numpy as np

from hemirad import pipeline, vtkCornellBoxSource
from hemirad.__main__ import ProgressBar, parser
from testing import cell_array, check, field, finish, png_pixels, polydata, xvfb_run
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkFiltersCore import vtkCellDataToPointData
from vtkmodules.vtkIOGeometry import vtkOBJWriter, vtkSTLWriter
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.vtkIOLegacy import vtkPolyDataWriter
from vtkmodules.vtkIOPLY import vtkPLYWriter
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter, vtkXMLUnstructuredGridReader, vtkXMLUnstructuredGridWriter
from vtkmodules.util.numpy_support import vtk_to_numpy

PVPYTHON = shutil.which("pvpython")
XVFB = shutil.which("xvfb-run")
work = tempfile.mkdtemp(prefix="hemirad-pipeline-")


def cli(*args):
    cmd = [PVPYTHON, "-m", "hemirad"] + [str(a) for a in args]
    p = subprocess.run(cmd, cwd=work, capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr


def read_vtu(path):
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


box = vtkCornellBoxSource()
box.SetResolution(4)
box.Update()
scene = box.GetOutput()
vtp = os.path.join(work, "box.vtp")
w = vtkXMLPolyDataWriter()
w.SetFileName(vtp)
w.SetInputData(scene)
w.SetDataModeToBinary()  # appended XML does not parse with Debian 12's expat (see pipeline.py)
w.Write()

# --- A .vtp through the CLI equals the filter run in-process, bit for bit. ---
code, out, err = cli(vtp, "-o", "res.vtu", "--rays", 100000, "--seed", 3, "--strategy", "Uniform")
check(code == 0 and "wrote res.vtu" in out, "CLI on a .vtp exits 0 (%s)" % err.strip()[-200:])
check("304 patches" in out and "energy balance error" in out and "iterations" in out,
      "CLI prints the summary line: %s" % out.strip().splitlines()[-1:])
grid = read_vtu(os.path.join(work, "res.vtu"))
direct, warnings = pipeline.solve(scene, rays=100000, seed=3, strategy="Uniform")
same = grid.GetNumberOfCells() == direct.GetNumberOfCells() == 304
for name in ("Radiosity", "Irradiance", "RadiosityStdError", "Emission", "Reflectance",
             "SurfaceId", "TransportRays"):
    a, b = cell_array(grid, name), cell_array(direct, name)
    same = same and a is not None and np.array_equal(a, b)
check(same, "the VTU reads back with the same arrays, bitwise, as the in-process solve")
for name in ("TotalEmittedPower", "AbsorbedPower", "EscapedPower", "UnshotPower",
             "EnergyBalanceError", "Iterations", "TransportRays", "SolveSeconds", "Strategy", "Seed"):
    check(field(grid, name) is not None, "VTU field data has %s" % name)
check(field(grid, "Seed") == 3 and field(grid, "Strategy") == "Uniform", "VTU field data values")

# --- Every supported format is read (materials only survive in VTK formats). ---
writers = {".stl": vtkSTLWriter, ".ply": vtkPLYWriter, ".obj": vtkOBJWriter, ".vtk": vtkPolyDataWriter}
for ext, cls in writers.items():
    path = os.path.join(work, "box" + ext)
    wr = cls()
    wr.SetFileName(path)
    wr.SetInputData(scene)
    wr.Write()
    code, out, err = cli(path, "-o", "box%s.vtu" % ext.replace(".", "_"), "--rays", 2000)
    check(code == 0 and os.path.isfile(os.path.join(work, "box%s.vtu" % ext.replace(".", "_"))),
          "reads %s (%s)" % (ext, (err.strip().splitlines() or [""])[-1]))
    if ext == ".vtk":
        check("304 patches" in out, ".vtk keeps the 304 quads")
    else:
        check("no patch emits" in err, "%s has no Emission array: a warning says so" % ext)
ug = os.path.join(work, "box_ug.vtu")
wr = vtkXMLUnstructuredGridWriter()
wr.SetFileName(ug)
wr.SetInputData(pipeline.to_unstructured_grid(scene))
wr.SetDataModeToBinary()
wr.Write()
code, out, err = cli(ug, "-o", "ug_out.vtu", "--rays", 20000)
check(code == 0 and "304 patches" in out, "an unstructured grid is solved on its surface")

# --- Errors: a clear message and a non-zero exit, no traceback. ---
code, out, err = cli(os.path.join(work, "missing.vtp"), "-o", "x.vtu")
check(code == 2 and "no such file" in err and "Traceback" not in err, "missing file: clear error")
code, out, err = cli(os.path.join(work, "box.xyz"), "-o", "x.vtu")
check(code == 2 and "extension" in err, "unknown extension: clear error")
appended = os.path.join(work, "appended.vtp")
w.SetFileName(appended)
w.SetDataModeToAppended()
w.Write()
code, out, err = cli(appended, "-o", "x.vtu")
if code != 0:  # this machine's expat cannot parse it: the message must say what to do
    check(code == 2 and "binary or ascii data mode" in err,
          "appended XML: the error explains the fix (%s)" % err.strip()[-300:])
empty = os.path.join(work, "empty.vtp")
w.SetFileName(empty)
w.SetInputData(polydata([(0, 0, 0), (1, 0, 0)], [], verts=[(0,), (1,)]))  # nothing to solve
w.SetDataModeToBinary()
w.Write()
code, out, err = cli(empty, "-o", "empty_out.vtu")
check(code == 0 and read_vtu(os.path.join(work, "empty_out.vtu")).GetNumberOfCells() == 0,
      "only vertex cells: exit 0 and an empty VTU (%s)" % err.strip()[-200:])
check("Ignored 2 vertex cells: " in err, "only vertex cells: the warning says they were ignored")
# An input the filter rejects: the filter's message alone, one line, without
# the executive's "returned failure for request: vtkInformation" dump.
bad = vtkPolyData()
bad.DeepCopy(scene)
bad_reflectance = bad.GetCellData().GetArray("Reflectance")
bad_reflectance.SetComponent(25, 0, 1.5)
w.SetFileName(os.path.join(work, "bad.vtp"))
w.SetInputData(bad)
w.Write()
code, out, err = cli(os.path.join(work, "bad.vtp"), "-o", "x.vtu", "--rays", 1000)
check(code == 2 and "cell 25: Reflectance array" in err and "vtkInformation" not in err and
      "vtkExecutive" not in err and len(err.strip().splitlines()) == 1,
      "a rejected input is one line, no executive dump (%s)" % err.strip()[-300:])
# Material arrays the filter cannot use: a name of one's own that no cell
# array has is refused, listing the cell arrays; the default names given as
# point data are a warning each.
code, out, err = cli(vtp, "-o", "x.vtu", "--rays", 1000, "--reflectance-array", "Nope")
check(code == 2 and "ReflectanceArrayName is 'Nope' but the input has no cell array of that "
      "name (its cell arrays: 'Reflectance', 'Emission', 'SurfaceId')" in err and
      len(err.strip().splitlines()) == 1, "--reflectance-array Nope is refused (%s)" % err.strip()[-300:])
to_points = vtkCellDataToPointData()
to_points.SetInputData(scene)
to_points.Update()
on_points = vtkPolyData()
on_points.DeepCopy(to_points.GetOutput())
for name in ("Emission", "Reflectance"):
    on_points.GetCellData().RemoveArray(name)
w.SetFileName(os.path.join(work, "on_points.vtp"))
w.SetInputData(on_points)
w.Write()
code, out, err = cli(os.path.join(work, "on_points.vtp"), "-o", "x.vtu", "--rays", 1000)
check(code == 0 and "warning: 'Emission' is a point array, not a cell array, so it is not used "
      "(no patch emits); convert it with Point Data to Cell Data" in err and
      "warning: 'Reflectance' is a point array" in err,
      "Emission and Reflectance point arrays: a warning each (%s)" % err.strip()[-400:])
# STL stores float32: a 0.3 m box at x = 1e6 is rounded to 1/16 m (10% of an
# edge), which the warning says; the same box at the origin gets none.
corners = [(x, y, z) for z in (0, 0.3) for y in (0, 0.3) for x in (0, 0.3)]
faces = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
for shift, warned in ((0.0, False), (1e6, True)):
    stl = os.path.join(work, "box03_%g.stl" % shift)
    sw = vtkSTLWriter()
    sw.SetFileName(stl)
    sw.SetInputData(polydata([(x + shift, y, z) for x, y, z in corners], faces))
    sw.SetFileTypeToBinary()
    sw.Write()
    code, out, err = cli(stl, "-o", "x.vtu", "--rays", 1000)
    check(code == 0 and ("The points are single precision (float32) and reach 1000000.31 from "
                         "the origin, where float32 resolves only 0.0625" in err) == warned,
          "a float32 STL box at x = %g: %s" % (shift, "a precision warning" if warned else
                                                "no precision warning") + " (%s)" % err.strip()[-300:])
code, out, err = cli(vtp, "-o", "x.vtu", "--seed", "-5")
check(code == 2 and "--seed is -5; it must be an integer in [0, 2^63 - 1]" in err,
      "a negative seed is refused, not clamped")
code, out, err = cli(vtp, "-o", "x.vtu", "--batches", "1")
check(code == 2 and "--batches is 1" in err, "batches out of range is refused")
code, out, err = cli(vtp, "-o", "vs.vtu", "--rays", 50000, "--strategy", "VisibleSurface",
                     "--max-level", 2)
check(code == 0 and "strategy VisibleSurface" in out, "CLI runs --strategy VisibleSurface (%s)"
      % (out.strip().splitlines() or [""])[-1])
code, out, err = cli("--help")
check(code == 0 and "--rays" in out and "--seed" in out, "--help lists the options")
for action in parser()._actions:
    if not action.option_strings or action.dest == "help":
        continue
    flag = action.option_strings[-1] if action.dest in ("render", "no_render") else \
        action.option_strings[0]
    check(all(o in out for o in action.option_strings) and "default" in (action.help or ""),
          "--help lists %s with its default" % "/".join(action.option_strings))
    if action.default not in (None, False) and not isinstance(action.default, bool):
        shown = "%g" % action.default if isinstance(action.default, float) else str(action.default)
        check(("default %s" % shown) in action.help,
              "%s: the help's default (%s) is the real default %r" % (flag, action.help[-40:],
                                                                     action.default))
for option, unit in (("--emission-array", "W/m^2"), ("--exposure", "stops"),
                     ("--white-point", "W/m^2"),
                     ("--glyph-scale", "sqrt of its area"), ("--materials", "W/m^2")):
    action = [a for a in parser()._actions if option in a.option_strings][0]
    check(unit in action.help, "%s gives its unit (%s)" % (option, unit))

# --- The Hemispheres port as a .vtu; --plot; the progress bar. ---
code, out, err = cli(vtp, "-o", "g.vtu", "--rays", 50000, "--strategy", "VisibleSurface",
                     "--glyphs", "glyphs.vtu", "--glyph-patches", "5,100")
gl = read_vtu(os.path.join(work, "glyphs.vtu")) if code == 0 else None
check(gl is not None and gl.GetNumberOfCells() > 0 and
      set(cell_array(gl, "PatchId").tolist()) == {5, 100} and cell_array(gl, "Density") is not None,
      "--glyphs writes the hemispheres of patches 5 and 100 with Density (%s)" % err.strip()[-200:])
check("wrote glyphs.vtu (2 hemispheres)" in out, "--glyphs says what it wrote")
code, out, err = cli(vtp, "-o", "u.vtu", "--rays", 20000, "--strategy", "Uniform",
                     "--glyphs", "uglyphs.vtu")
check(code == 0 and "glyph file is empty" in err and
      read_vtu(os.path.join(work, "uglyphs.vtu")).GetNumberOfCells() == 0,
      "--glyphs with Uniform: an empty file and a warning saying why")
code, out, err = cli(vtp, "-o", "x.vtu", "--glyphs", "g.vtp")
check(code == 2 and "must be a .vtu" in err, "--glyphs needs a .vtu name")
code, out, err = cli(vtp, "-o", "p.vtu", "--rays", 20000, "--plot", "plot.png")
has_history = field(read_vtu(os.path.join(work, "p.vtu")), "ConvergenceHistory") is not None
if has_history:
    ok = code == 0 and os.path.isfile(os.path.join(work, "plot.png"))
    if ok:
        r = vtkPNGReader()
        r.SetFileName(os.path.join(work, "plot.png"))
        r.Update()
        ok = vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).astype(float).std() > 10
    check(ok and "wrote plot.png" in out, "--plot writes a (non-blank) plot from the solve's "
          "history (%s)" % err.strip()[-200:])
else:
    check(code == 2 and "no ConvergenceHistory field array" in err and
          os.path.isfile(os.path.join(work, "p.vtu")) and "patches" in out,
          "--plot without the filter's history: exit 2, a message saying what is missing, "
          "the VTU and the summary still written (%s)" % err.strip()[-200:])
# The plot itself, from a history of the documented form (pipeline.plot_convergence).
hist = polydata([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [(0, 1, 2)])
rows = [(b, k, 1000.0 * (8 * b + k), 0.01 * (8 * b + k), 0.5 ** k) for b in range(2) for k in range(8)]
from vtkmodules.util.numpy_support import numpy_to_vtk  # noqa: E402
for name, data in (("ConvergenceHistory", rows), ("BatchHistory", [(0, 8000, 0.08, np.nan),
                                                                   (1, 16000, 0.16, 0.01)])):
    arr = numpy_to_vtk(np.array(data, dtype=float), deep=1)
    arr.SetName(name)
    hist.GetFieldData().AddArray(arr)
plot = os.path.join(work, "synthetic_plot.png")
pipeline.plot_convergence(hist, plot)
if os.path.isfile(plot):
    r = vtkPNGReader()
    r.SetFileName(plot)
    r.Update()
    px = vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).astype(float)
    check(px.std() > 10, "plot_convergence draws a history of the documented form")
else:
    check(False, "plot_convergence wrote no file")
pdf = os.path.join(work, "synthetic_plot.pdf")
pipeline.plot_convergence(hist, pdf)
check(os.path.isfile(pdf) and open(pdf, "rb").read(4) == b"%PDF",
      "plot_convergence writes the format its extension names (.pdf)")
try:
    pipeline.plot_convergence(hist, os.path.join(work, "plot.jpg"))
    check(False, "plot_convergence to a .jpg: no error (it wrote PNG data)")
except pipeline.PipelineError as e:
    check(str(e) == "cannot write '%s': a plot is a .png, .pdf or .svg file"
          % os.path.join(work, "plot.jpg") and not os.path.exists(os.path.join(work, "plot.jpg")),
          "plot_convergence to a .jpg: %s" % e)


def history_of(batches):
    """A scene whose ConvergenceHistory has `batches` batches of 6 iterations."""
    data = polydata([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [(0, 1, 2)])
    rows = [(b, k, 1000.0 * (6 * b + k), 0.01 * (6 * b + k), 0.5 ** k)
            for b in range(batches) for k in range(6)]
    arr = numpy_to_vtk(np.array(rows, dtype=float), deep=1)
    arr.SetName("ConvergenceHistory")
    data.GetFieldData().AddArray(arr)
    return data


# The legend names every batch (it named the first 3 of 8), or one entry covers them all.
from hemirad import render  # noqa: E402
for batches, want in ((8, ["batch %d" % i for i in range(1, 9)]),
                      (16, ["batch %d" % i for i in range(1, 17)]),
                      (64, ["batches 1-64, one line each"])):
    fig = render.convergence_figure(history_of(batches))
    names = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    lines = fig.axes[0].get_lines()
    check(names == want and len(lines) == batches,
          "%d batches: %d lines, legend %s" % (batches, len(lines), names[:3] + ["..."]))
    colours = {(line.get_color(), line.get_linestyle()) for line in lines}
    check(len(colours) == (batches if batches <= 16 else 1),
          "%d batches: each named line has its own colour and style" % batches)
try:
    pipeline.plot_convergence(scene, plot)
    check(False, "plot_convergence without a history raises")
except pipeline.PipelineError as e:
    check("ConvergenceHistory" in str(e), "plot_convergence without a history says so")


class Tty:
    def __init__(self):
        self.text = ""

    def isatty(self):
        return True

    def write(self, t):
        self.text += t

    def flush(self):
        pass


tty = Tty()
bar = ProgressBar(tty)
for k in range(0, 101, 10):
    bar(k / 100.0, "Shooting, batch 1 of 8")
bar.done()
check(tty.text.count("\r[") == 11 and "[#########################] 100% Shooting" in tty.text
      and tty.text.endswith("\n"), "the progress bar draws 0..100% on a terminal")
quiet = Tty()
quiet.isatty = lambda: False
bar = ProgressBar(quiet)
bar(0.5, "x")
bar.done()
check(quiet.text == "", "no progress bar when stderr is not a terminal")

# --- The Cornell box demo with its PNG (under xvfb-run). ---
check(XVFB is not None, "xvfb-run is installed")
p = subprocess.run(xvfb_run(XVFB) + [PVPYTHON, "-m", "hemirad",
                    "--rays", "300000", "--strategy", "Uniform"], cwd=work, capture_output=True,
                   text=True, timeout=300)
png = os.path.join(work, "out", "cornell_box.png")
check(p.returncode == 0 and os.path.isfile(png) and os.path.isfile(os.path.join(work, "out", "cornell_box.vtu")),
      "the demo writes out/cornell_box.vtu and out/cornell_box.png (%s)" % p.stderr.strip()[-200:])
if os.path.isfile(png):
    r = vtkPNGReader()
    r.SetFileName(png)
    r.Update()
    img = r.GetOutput()
    nx, ny, _ = img.GetDimensions()
    px = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(ny, nx, -1)[::-1, :, :3].astype(float)
    check(px.std() > 20, "the image is not blank (std %.1f)" % px.std())
    mid = slice(int(0.3 * ny), int(0.7 * ny))
    left = px[mid, int(0.02 * nx):int(0.15 * nx)].reshape(-1, 3).mean(0)
    right = px[mid, int(0.85 * nx):int(0.98 * nx)].reshape(-1, 3).mean(0)
    top = px[int(0.02 * ny):int(0.2 * ny), int(0.35 * nx):int(0.65 * nx)].reshape(-1, 3).mean(0)
    check(left[0] > 1.5 * left[1] and left[0] > 1.5 * left[2], "left wall reddish %s" % left.round())
    check(right[1] > 1.2 * right[0] and right[1] > 1.5 * right[2], "right wall greenish %s" % right.round())
    check(top.mean() > 0.8 * px.mean() + 20, "ceiling near the light bright %s vs mean %.0f" % (top.round(), px.mean()))


# --render (and the old --png) on a user mesh, with the hemispheres drawn.

p = subprocess.run(xvfb_run(XVFB) + [PVPYTHON, "-m", "hemirad", vtp,
                    "-o", "r.vtu", "--rays", "50000", "--strategy", "VisibleSurface",
                    "--render", "r.png", "--glyphs", "rg.vtu", "--render-glyphs"],
                   cwd=work, capture_output=True, text=True, timeout=300)
rpng = os.path.join(work, "r.png")
check(p.returncode == 0 and os.path.isfile(rpng) and "wrote r.png" in p.stdout,
      "--render PNG with --render-glyphs (%s)" % p.stderr.strip()[-200:])
if os.path.isfile(rpng):
    px = png_pixels(rpng).astype(float)
    check(px.std() > 20 and (px.sum(axis=2) > 30).mean() > 0.05,
          "the rendered user mesh is not blank (std %.1f)" % px.std())
p = subprocess.run(xvfb_run(XVFB) + [PVPYTHON, "-m", "hemirad", vtp,
                    "-o", "old.vtu", "--rays", "20000", "--png", "old.png"],
                   cwd=work, capture_output=True, text=True, timeout=300)
check(p.returncode == 0 and os.path.isfile(os.path.join(work, "old.png")),
      "the old --png flag still renders")
p = subprocess.run(xvfb_run(XVFB) + [PVPYTHON, "-m", "hemirad", vtp,
                    "-o", "dark.vtu", "--rays", "20000", "--render", "dark.png", "--exposure", "-2"],
                   cwd=work, capture_output=True, text=True, timeout=300)
dark, old = os.path.join(work, "dark.png"), os.path.join(work, "old.png")
if os.path.isfile(dark) and os.path.isfile(old):
    d, b = png_pixels(dark).astype(float), png_pixels(old).astype(float)
    lit = b.sum(axis=2) > 30
    check(d[lit].mean() < 0.8 * b[lit].mean(),
          "--exposure -2 renders darker (%.0f vs %.0f)" % (d[lit].mean(), b[lit].mean()))
else:
    check(False, "--exposure -2 renders (%s)" % p.stderr.strip()[-200:])
code, out, err = cli(vtp, "-o", "x.vtu", "--render-glyphs")
check(code == 2 and "--render PNG" in err, "--render-glyphs without --render is refused")

shutil.rmtree(work, ignore_errors=True)
finish()
