"""Smoke tests of python/examples/: each runs with few rays; its outputs exist and are sane.

    pvpython test_examples.py cornell_box|user_mesh_with_materials|strategy_sweep
"""
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

from hemirad import pipeline
from testing import cell_array, check, finish, source_dir, xvfb_run
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
from vtkmodules.util.numpy_support import vtk_to_numpy

name = sys.argv[1]
example = os.path.join(source_dir(), "python", "examples", name + ".py")
work = tempfile.mkdtemp(prefix="hemirad-example-")
PVPYTHON = shutil.which("pvpython")
XVFB = shutil.which("xvfb-run")


def run(*args, display=False):
    cmd = [PVPYTHON, example] + [str(a) for a in args]
    if display:
        cmd = xvfb_run(XVFB) + cmd
    p = subprocess.run(cmd, cwd=work, capture_output=True, text=True, timeout=300)
    check(p.returncode == 0, "%s exits 0 (%s)" % (name, p.stderr.strip()[-300:]))
    return p


def read_vtu(path):
    check(os.path.isfile(path), "%s exists" % os.path.basename(path))
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def sane(data, label):
    for a in ("Radiosity", "Irradiance", "RadiosityStdError"):
        v = cell_array(data, a)
        check(v is not None and np.isfinite(v).all() and (v >= 0).all(),
              "%s: %s finite and >= 0" % (label, a))


if name == "cornell_box":
    # Ray counts as the command line writes them (the options table's parse).
    p = run("--rays", "200k", "--resolution", 4, "--out", work, "--render", display=True)
    out = read_vtu(os.path.join(work, "cornell_box.vtu"))
    check(out.GetNumberOfCells() == 19 * 16, "cornell_box.vtu has 19 faces x 4 x 4 patches")
    sane(out, "cornell_box.vtu")
    b = cell_array(out, "Radiosity")
    e = cell_array(out, "Emission")
    check(b[e.sum(1) > 0].sum(1).min() > b[e.sum(1) == 0].sum(1).max(),
          "the light is brighter than every other patch")
    check("energy balance error" in p.stdout, "the example prints its statistics line")
    png = os.path.join(work, "cornell_box.png")
    check(os.path.isfile(png), "cornell_box.png exists")
    if os.path.isfile(png):
        r = vtkPNGReader()
        r.SetFileName(png)
        r.Update()
        px = vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).astype(float)
        check(px.std() > 20, "the PNG is not blank (std %.1f)" % px.std())
    # Without a display: one line and a non-zero exit (VTK's X window aborted: SIGABRT).
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    nodisplay = subprocess.run([PVPYTHON, example, "--rays", "1000", "--out", work, "--render"],
                               cwd=work, capture_output=True, text=True, timeout=300, env=env)
    lines = nodisplay.stderr.strip().splitlines()
    check(nodisplay.returncode == 1 and lines[-1:] == [
        "error: cannot render '%s': there is no display (DISPLAY is not set); run it under "
        "xvfb-run -a (./run.sh does when there is no display)"
        % os.path.join(work, "cornell_box.png")] and "Traceback" not in nodisplay.stderr,
        "--render without a display: exit 1 and one line (exit %d, %s)"
        % (nodisplay.returncode, lines[-1:]))
    bad = subprocess.run([PVPYTHON, example, "--rays", "1.5", "--out", work], cwd=work,
                         capture_output=True, text=True, timeout=300)
    check(bad.returncode == 2 and "argument --rays: '1.5' is not a whole number" in bad.stderr,
          "--rays 1.5 is refused: exit 2 and why (%s)" % bad.stderr.strip()[-200:])
elif name == "user_mesh_with_materials":
    run("--rays", 100000, "--n", 3, "--out", work)
    for f in ("room.obj", "room.json"):
        check(os.path.isfile(os.path.join(work, f)), "%s exists" % f)
    out = read_vtu(os.path.join(work, "room.vtu"))
    check(out.GetNumberOfCells() == 6 * 9 + 1, "room.vtu has 6 walls x 9 patches + the lamp")
    sane(out, "room.vtu")
    sid = cell_array(out, "SurfaceId")
    # Surfaces in usemtl order: floor 0, ceiling 1, red 2, green 3, white 4, lamp 5.
    check(sorted(set(sid.tolist())) == [0, 1, 2, 3, 4, 5], "six surfaces from the usemtl names")
    b, e, rho = (cell_array(out, a) for a in ("Radiosity", "Emission", "Reflectance"))
    lamp = sid == 5
    check(np.array_equal(b[lamp], e[lamp]) and np.allclose(e[lamp], [40, 32, 20]),
          "the lamp's radiosity is its emission (reflectance 0)")
    check(np.allclose(rho[sid == 2], [0.63, 0.06, 0.04]) and np.allclose(rho[sid == 0], 0.7),
          "materials by name and \"*\" for the rest")
    red = b[sid == 2].mean(0)
    check(red[0] > 3 * red[1], "the red wall's radiosity is red (%s)" % red)
else:
    csv_path = os.path.join(work, "sweep.csv")
    run("--rays", 30000, "--csv", csv_path)
    check(os.path.isfile(csv_path), "the CSV exists")
    with open(csv_path) as f:
        rows = list(csv.DictReader(f))
    check([r["strategy"] for r in rows] == list(pipeline.STRATEGIES),
          "one row per strategy, in order (%s)" % [r["strategy"] for r in rows])
    for r in rows:
        values = [float(r[k]) for k in r if k not in ("strategy", "warnings")]
        check(all(math.isfinite(v) and v >= 0 for v in values) and int(r["patches"]) == 304,
              "%s: every number finite and >= 0, 304 patches" % r["strategy"])
        check(int(r["transport_rays"]) + int(r["subdivision_rays"]) >= 30000 or r["warnings"],
              "%s: the rays are spent (or a warning says why not)" % r["strategy"])
        check(float(r["energy_balance_error"]) < 1e-9, "%s: energy balance" % r["strategy"])

shutil.rmtree(work, ignore_errors=True)
finish()
