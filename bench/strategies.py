"""Run time against error for every strategy, against a reference solution.

    pvpython bench/strategies.py [--quick] [--out DIR]

For each scene: a reference radiosity from bench/reference_solver.cpp
(form factors from stratified rays + Gauss-Seidel; cached in DIR/cache),
then every strategy at several ray budgets and seeds. Writes
DIR/strategies.csv, DIR/rmse_vs_time_<scene>.png and DIR/strategies.md (the
tables RESULTS.md includes). Errors are judged only where they are at least
10x the reference's own standard error (flagged otherwise).
"""
import argparse
import csv
import hashlib
import math
import os
import statistics
import subprocess
import sys
import time

import numpy as np

from hemirad import pipeline
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

HERE = os.path.dirname(os.path.abspath(__file__))
BUILD = os.environ.get("HEMIRAD_BUILD", os.path.join(HERE, "..", "build"))

# (label, Strategy, Subdivision)
CONFIGS = [
    ("Uniform", "Uniform", "Adaptive"),
    ("LocalDensity/Regular", "LocalDensity", "Regular"),
    ("LocalDensity/Adaptive", "LocalDensity", "Adaptive"),
    ("GlobalDensity/Regular", "GlobalDensity", "Regular"),
    ("GlobalDensityDynamic/Regular", "GlobalDensityDynamic", "Regular"),
    ("VisibleSurface", "VisibleSurface", "Adaptive"),
    ("VisibleSurfaceNeighbours", "VisibleSurfaceNeighbours", "Adaptive"),
    ("VisibleSurfaceDynamic", "VisibleSurfaceDynamic", "Adaptive"),
    ("Auto", "Auto", "Adaptive"),
]


def quads_scene(quads):
    """vtkPolyData from (corners, rho, emission, surface) quads."""
    pd = vtkPolyData()
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    polys = vtkCellArray()
    rho, emi, sid = vtkDoubleArray(), vtkDoubleArray(), vtkDoubleArray()
    for a, name in ((rho, "Reflectance"), (emi, "Emission"), (sid, "SurfaceId")):
        a.SetName(name)
    rho.SetNumberOfComponents(3)
    emi.SetNumberOfComponents(3)
    for corners, r, e, s in quads:
        ids = [pts.InsertNextPoint(*c) for c in corners]
        polys.InsertNextCell(4, ids)
        rho.InsertNextTuple3(*r)
        emi.InsertNextTuple3(*e)
        sid.InsertNextValue(s)
    pd.SetPoints(pts)
    pd.SetPolys(polys)
    for a in (rho, emi, sid):
        pd.GetCellData().AddArray(a)
    return pd


def grid(p0, p1, p3, m):
    """m x m quads spanning the parallelogram p0, p1, p0 + (p1 - p0) + (p3 - p0), p3."""
    p0, p1, p3 = map(np.asarray, (p0, p1, p3))
    u, v = (p1 - p0) / m, (p3 - p0) / m
    for j in range(m):
        for i in range(m):
            a = p0 + i * u + j * v
            yield [tuple(a), tuple(a + u), tuple(a + u + v), tuple(a + v)]


def wall_clutter(m=6, clutter=6):
    """The paper's figure 5 in a room: a light on the ceiling, a wall in the
    middle of the floor hiding a cluster of small boxes' faces behind it."""
    white, black = (0.7, 0.7, 0.7), (0.0, 0.0, 0.0)
    quads, sid = [], 0
    room = [  # normals inwards: counter-clockwise seen from inside
        ((0, 0, 0), (0, 0, 2), (2, 0, 0)),   # floor y = 0
        ((0, 2, 0), (2, 2, 0), (0, 2, 2)),   # ceiling y = 2
        ((0, 0, 2), (0, 2, 2), (2, 0, 2)),   # back z = 2
        ((0, 0, 0), (2, 0, 0), (0, 2, 0)),   # front z = 0
        ((0, 0, 0), (0, 2, 0), (0, 0, 2)),   # left x = 0
        ((2, 0, 0), (2, 0, 2), (2, 2, 0)),   # right x = 2
    ]
    for p0, p1, p3 in room:
        for q in grid(p0, p1, p3, m):
            quads.append((q, white, black, sid))
        sid += 1
    light = ((0.8, 1.999, 0.2), (0.8, 1.999, 0.6), (1.2, 1.999, 0.2))  # facing down
    for q in grid(*light, 2):
        quads.append((q, (0.78,) * 3, (20.0, 20.0, 20.0), sid))
    sid += 1
    # The wall across the room at z = 1, both faces, 1.2 high.
    for p0, p1, p3 in (((0.2, 0, 1.0), (0.2, 1.2, 1.0), (1.8, 0, 1.0)),
                       ((0.2, 0, 1.0), (1.8, 0, 1.0), (0.2, 1.2, 1.0))):
        for q in grid(p0, p1, p3, m):
            quads.append((q, white, black, sid))
        sid += 1
    # Clutter behind the wall: small squares facing the light, each its own surface.
    for j in range(clutter):
        for i in range(clutter):
            x, z, y = 0.4 + i * 0.2, 1.2 + j * 0.12, 0.05 + 0.1 * ((i + j) % 3)
            q = [(x, y, z), (x, y, z + 0.08), (x + 0.15, y, z + 0.08), (x + 0.15, y, z)]
            quads.append((q, (0.6, 0.5, 0.4), black, sid))
            sid += 1
    return quads_scene(quads)


def scenes(quick):
    yield "cornell_r4", pipeline.cornell_box(4)
    if not quick:
        yield "wall_clutter", wall_clutter()


def write_vtp(pd, path):
    w = vtkXMLPolyDataWriter()
    w.SetFileName(path)
    w.SetInputData(pd)
    w.SetDataModeToBinary()
    w.Write()


def reference(name, pd, cache, rays_per_patch):
    """Reference B (cells x 3) and its relative RMS standard error, cached
    under a key of the scene and of the sources that compute it."""
    os.makedirs(cache, exist_ok=True)
    vtp = os.path.join(cache, name + ".vtp")
    write_vtp(pd, vtp)
    digest = hashlib.sha1()
    for path in (vtp, os.path.join(HERE, "reference_solver.cpp"),
                 os.path.join(HERE, "..", "core", "src", "scene.cpp")):
        with open(path, "rb") as f:
            digest.update(f.read())
    out = os.path.join(cache, "%s_ref_%d_%s.csv" % (name, rays_per_patch, digest.hexdigest()[:10]))
    if not os.path.isfile(out):
        exe = os.path.join(BUILD, "bin", "hemirad_reference")
        subprocess.run([exe, vtp, out, str(rays_per_patch), "1"], check=True)
    with open(out) as f:
        header = f.readline()
    rms_se = float(header.split("relative_rms_se")[1].split(",")[0])
    data = np.loadtxt(out, delimiter=",", skiprows=2)
    order = np.argsort(data[:, 0])
    return data[order, 2:5], data[order, 1], rms_se


def rmse(B, ref, area):
    lum, rl = B.mean(1), ref.mean(1)
    lit = rl > 0
    return math.sqrt(np.sum(area[lit] * ((lum[lit] - rl[lit]) / rl[lit]) ** 2) / np.sum(area[lit]))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    budgets = [100000, 400000] if args.quick else [100000, 400000, 1600000, 6400000]
    seeds = [1, 2] if args.quick else [1, 2, 3]
    ref_rays = 200000 if args.quick else 2000000
    rows = []
    for name, pd in scenes(args.quick):
        ref, area, ref_se = reference(name, pd, os.path.join(args.out, "cache"), ref_rays)
        print("%s: %d patches, reference relative RMS SE %.2g" % (name, len(area), ref_se))
        for label, strategy, subdivision in CONFIGS:
            for rays in budgets:
                errs, secs, trans, sub = [], [], [], []
                for seed in seeds:
                    t = time.time()
                    out, _ = pipeline.solve(pd, rays=rays, seed=seed, threshold=1e-5,
                                            strategy=strategy, subdivision=subdivision,
                                            max_level=3)
                    B = vtk_to_numpy(out.GetCellData().GetArray("Radiosity"))
                    errs.append(rmse(B, ref, area))
                    secs.append(pipeline.field_value(out, "SolveSeconds"))
                    trans.append(pipeline.field_value(out, "TransportRays"))
                    sub.append(pipeline.field_value(out, "SubdivisionRays"))
                e, s = statistics.median(errs), statistics.median(secs)
                rows.append(dict(scene=name, strategy=label, rays=rays, rmse=e, seconds=s,
                                 transport_rays=statistics.median(trans),
                                 subdivision_rays=statistics.median(sub),
                                 efficiency=1.0 / (e * e * s), reference_se=ref_se,
                                 judged=int(e >= 10 * ref_se)))
                print("  %-30s %8d rays  rmse %.4f  %.3f s%s" % (
                    label, rays, e, s, "" if e >= 10 * ref_se else "  (below 10x reference SE)"))
    with open(os.path.join(args.out, "strategies.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    plot(rows, args.out)
    table(rows, args.out, budgets, seeds, ref_rays)


def plot(rows, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    for scene in sorted({r["scene"] for r in rows}):
        fig, ax = plt.subplots(figsize=(7, 5))
        for label, _, _ in CONFIGS:
            pts = [(r["seconds"], r["rmse"]) for r in rows if r["scene"] == scene and r["strategy"] == label]
            if pts:
                ax.loglog(*zip(*pts), marker="o", label=label)
        ax.set_xlabel("solve time (s)")
        ax.set_ylabel("relative RMSE of radiosity (area-weighted)")
        ax.set_title(scene)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "rmse_vs_time_%s.png" % scene), dpi=110)
        plt.close(fig)


def table(rows, out, budgets, seeds, ref_rays):
    lines = ["Median over seeds %s; reference: %d stratified rays per patch." % (seeds, ref_rays),
             "Efficiency = 1 / (RMSE^2 x seconds), shown relative to Uniform at the same budget "
             "(> 1: better than Uniform). * marks an RMSE below 10x the reference's own error.", ""]
    for scene in sorted({r["scene"] for r in rows}):
        ref_se = next(r["reference_se"] for r in rows if r["scene"] == scene)
        lines += ["### %s (reference relative RMS SE %.2g)" % (scene, ref_se), "",
                  "| strategy | " + " | ".join("%g rays: RMSE, s, eff." % b for b in budgets) + " |",
                  "|---|" + "---|" * len(budgets)]
        for label, _, _ in CONFIGS:
            cells = []
            for b in budgets:
                r = next(x for x in rows if x["scene"] == scene and x["strategy"] == label and x["rays"] == b)
                u = next(x for x in rows if x["scene"] == scene and x["strategy"] == "Uniform" and x["rays"] == b)
                cells.append("%.4f%s, %.2f, %.2f" % (r["rmse"], "" if r["judged"] else "*", r["seconds"],
                                                     r["efficiency"] / u["efficiency"]))
            lines.append("| %s | %s |" % (label, " | ".join(cells)))
        lines.append("")
    with open(os.path.join(out, "strategies.md"), "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
