"""The filter's memory estimate (field MemoryEstimate) against the measured
peak resident memory, every strategy, meshes from 1e3 to 1e6 triangles.

    PYTHONPATH=build/python nice taskset -c 1 pvpython bench/memory.py [--quick]
        [--rays-per-patch N] [--out DIR]

One pvpython process per row (a fresh heap each time): the Cornell box at
resolution r (vtkCornellBoxSource; 2 triangles a patch), the filter with
default settings but Rays = N x patches (memory, not accuracy: the
subdivision's probes take at most half of Rays, so N sets how far the
hemispheres can be split), Seed 1, MemoryLimit far above the estimate.

Two measures, both from the child's /proc/self/status:
- solve: the peak resident memory while the filter runs (VmHWM, reset just
  before Update through /proc/self/clear_refs) minus the resident memory
  just before (VmRSS: pvpython, VTK and the input mesh). It holds the
  engine (scene, Embree's index, the solver, the hemispheres), the filter's
  copies of the input and its output arrays: what MemoryEstimate is meant
  to bound.
- absolute: the process's peak resident memory over its whole life.
ratio = estimate / solve (above 1: the estimate is the larger).

Rows whose estimate is above --skip-above MiB (default 12288: half of this
24 GiB machine, which is shared), or whose leaves reach the sampler's cap
(the solve would fail once past it), are run at the highest lower MaxLevel
that fits (or not at all) and listed as skipped at the default.
Writes DIR/memory.csv and DIR/memory.md (default bench/results).
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PVPYTHON = shutil.which("pvpython") or "pvpython"
STRATEGIES = ["Uniform", "LocalDensity", "GlobalDensity", "GlobalDensityDynamic",
              "VisibleSurface", "VisibleSurfaceNeighbours", "VisibleSurfaceDynamic", "Auto"]
MAX_LEAVES = 20000000  # HemisphereOptions::maxLeaves
# Cornell box resolutions: 950, 9728, 98838 and 997272 triangles.
RESOLUTIONS = [5, 16, 51, 162]
FIELDS = ["resolution", "triangles", "patches", "strategy", "max_level", "rays", "leaves", "estimate_mib",
          "solve_mib", "absolute_mib", "ratio", "seconds"]


def status_kib(key):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key):
                return int(line.split()[1])
    raise RuntimeError("no %s in /proc/self/status" % key)


def child(resolution, strategy, rays_per_patch, max_level):
    """One row, printed as JSON on stdout (max_level None: the default)."""
    import time

    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy

    from hemirad import vtkCornellBoxSource, vtkHemisphereRadiosity
    box = vtkCornellBoxSource()
    box.SetResolution(resolution)
    box.Update()
    mesh = box.GetOutput()
    sizes = np.diff(vtk_to_numpy(mesh.GetPolys().GetOffsetsArray()))
    patches = mesh.GetNumberOfCells()
    f = vtkHemisphereRadiosity()
    f.SetInputData(mesh)
    f.SetStrategy(STRATEGIES.index(strategy))
    f.SetRays(max(1, rays_per_patch * patches))
    f.SetSeed(1)
    f.SetMemoryLimit(1 << 40)
    if max_level is not None:
        f.SetMaxLevel(max_level)
    before = status_kib("VmRSS:")
    peak_before = status_kib("VmHWM:")
    with open("/proc/self/clear_refs", "w") as c:
        c.write("5")  # VmHWM := VmRSS
    start = time.time()
    f.Update()
    seconds = time.time() - start
    peak = status_kib("VmHWM:")
    out = f.GetOutput()
    fd = out.GetFieldData()
    est = fd.GetArray("MemoryEstimate")
    vc = out.GetCellData().GetArray("VisualComplexity")
    row = dict(resolution=resolution, triangles=int(np.sum(sizes - 2)), patches=patches,
               strategy=strategy, max_level=f.GetMaxLevel(), rays=f.GetRays(),
               leaves=int(vtk_to_numpy(vc).sum()) if vc is not None else 0,
               estimate_mib=est.GetValue(0) if est is not None else None,
               solve_mib=(peak - before) / 1024.0, absolute_mib=max(peak, peak_before) / 1024.0,
               seconds=seconds)
    print(json.dumps(row))


def run_child(resolution, strategy, rays_per_patch, max_level):
    cmd = [PVPYTHON, os.path.abspath(__file__), "--child", str(resolution), strategy,
           "--rays-per-patch", str(rays_per_patch)]
    if max_level is not None:
        cmd += ["--max-level", str(max_level)]
    p = subprocess.run(cmd, capture_output=True, text=True)
    lines = [l for l in p.stdout.splitlines() if l.startswith("{")]
    if p.returncode != 0 or not lines:
        raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd), p.returncode, p.stderr[-2000:]))
    return json.loads(lines[-1])


def estimate_of(resolution, strategy, rays_per_patch, max_level=None):
    """The estimate alone, MiB, and its leaves: a run refused at once
    (MemoryLimit 1 MiB) says them in its message."""
    import re

    from vtkmodules.vtkCommonCore import vtkCommand

    from hemirad import vtkCornellBoxSource, vtkHemisphereRadiosity
    from hemirad.errors import collect
    box = vtkCornellBoxSource()
    box.SetResolution(resolution)
    box.Update()
    f = vtkHemisphereRadiosity()
    f.SetInputData(box.GetOutput())
    f.SetStrategy(STRATEGIES.index(strategy))
    f.SetRays(max(1, rays_per_patch * box.GetOutput().GetNumberOfCells()))
    f.SetMemoryLimit(1)
    if max_level is not None:
        f.SetMaxLevel(max_level)
    texts = collect(f, vtkCommand.ErrorEvent)
    collect(f.GetExecutive(), vtkCommand.ErrorEvent)  # its report of the refusal, unprinted
    f.Update()
    text = " ".join(texts)
    m = re.search(r"would need about ([0-9.]+) MiB", text)
    # The memory refusal's leaves, or the sampler's cap refusal's.
    leaves = (re.search(r"for (?:up to|about) (\d+) leaves", text)
              or re.search(r"subdivision would need about (\d+) leaves", text))
    return (float(m.group(1)) if m else 0.0), (int(leaves.group(1)) if leaves else 0)


def table(rows, skipped, rays_per_patch, command):
    out = ["Rerun: `%s`" % command, "",
           "Cornell box (vtkCornellBoxSource) at growing resolutions, the filter with default "
           "settings, Rays = %d x patches, Seed 1, one pvpython process per row, pinned to one "
           "core (one thread). *solve*: peak resident memory while the filter runs minus the "
           "resident memory just before it (pvpython, VTK, the input mesh); *absolute*: the "
           "process's peak resident memory. ratio = estimate / solve." % rays_per_patch, "",
           "| triangles | patches | strategy | MaxLevel | leaves | estimate MiB | solve MiB "
           "| absolute MiB | ratio | seconds |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append("| %d | %d | %s | %d | %d | %.1f | %.1f | %.1f | %.2f | %.1f |"
                   % (r["triangles"], r["patches"], r["strategy"], r["max_level"], r["leaves"],
                      r["estimate_mib"],
                      r["solve_mib"], r["absolute_mib"], r["ratio"], r["seconds"]))
    if rows:
        lo = min(rows, key=lambda r: r["ratio"])
        hi = max(rows, key=lambda r: r["ratio"])
        out += ["", "estimate / solve peak from %.2f (%s, %d triangles) to %.2f (%s, %d triangles) "
                "over %d runs." % (lo["ratio"], lo["strategy"], lo["triangles"], hi["ratio"],
                                   hi["strategy"], hi["triangles"], len(rows))]
    for s in skipped:
        out.append("- skipped: %s" % s)
    return "\n".join(out) + "\n"


def runnable_level(resolution, strategy, a):
    """(MaxLevel to run at, None for the default; why the default is not
    run, None when it is). A row whose estimate is above --skip-above, or
    whose leaves reach the sampler's cap (refused by the filter, or the
    solve would stop once past it), runs at the highest lower MaxLevel that
    fits, or not at all (MaxLevel None, with a reason)."""
    from hemirad import vtkHemisphereRadiosity
    why = None
    default = vtkHemisphereRadiosity().GetMaxLevel()
    for candidate in range(default, -1, -1):
        est, leaves = estimate_of(resolution, strategy, a.rays_per_patch, candidate)
        reason = None
        if est > a.skip_above:
            reason = "estimate %.0f MiB, above %.0f MiB" % (est, a.skip_above)
        elif leaves >= MAX_LEAVES:
            reason = ("its leaves (%d) reach the sampler's cap of %d: the filter refuses it "
                      "('the hemisphere subdivision would need about ... leaves')"
                      % (leaves, MAX_LEAVES))
        if reason is None:
            return (None if candidate == default else candidate), why
        if why is None:
            why = "at the default MaxLevel %d, %s" % (default, reason)
    return None, why + "; at every lower MaxLevel too"


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--child", nargs=2, metavar=("RESOLUTION", "STRATEGY"), help=argparse.SUPPRESS)
    p.add_argument("--quick", action="store_true", help="the two smallest meshes only")
    p.add_argument("--rays-per-patch", type=int, default=16)
    p.add_argument("--max-level", type=int, default=None, help=argparse.SUPPRESS)
    p.add_argument("--resolutions", type=lambda s: [int(x) for x in s.split(",")],
                   default=RESOLUTIONS)
    p.add_argument("--strategies", type=lambda s: s.split(","), default=STRATEGIES)
    p.add_argument("--skip-above", type=float, default=12288.0, help="MiB")
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args()
    if a.child:
        child(int(a.child[0]), a.child[1], a.rays_per_patch, a.max_level)
        return 0
    resolutions = a.resolutions[:2] if a.quick else a.resolutions
    rows, skipped = [], []
    for r in resolutions:
        for s in a.strategies:
            level, why = runnable_level(r, s, a)
            if why:
                skipped.append("Cornell box resolution %d, %s: %s%s" % (
                    r, s, why, "" if level is None else "; run at MaxLevel %d instead" % level))
                print("skip", skipped[-1], flush=True)
                if level is None:
                    continue
            row = run_child(r, s, a.rays_per_patch, level)
            if row["estimate_mib"] is None:
                raise RuntimeError("no MemoryEstimate in the output of %s at resolution %d"
                                   % (s, r))
            row["ratio"] = row["estimate_mib"] / row["solve_mib"]
            print(json.dumps(row), flush=True)
            rows.append(row)
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "memory.csv"), "w") as f:
        f.write(",".join(FIELDS) + "\n")
        for row in rows:
            f.write(",".join(str(row[k]) for k in FIELDS) + "\n")
    argv = " ".join(sys.argv[1:])
    command = ("PYTHONPATH=build/python nice taskset -c 1 pvpython bench/memory.py %s" % argv).strip()
    with open(os.path.join(a.out, "memory.md"), "w") as f:
        f.write(table(rows, skipped, a.rays_per_patch, command))
    return 0


if __name__ == "__main__":
    sys.exit(main())
