"""Scaling with the mesh and the threads, and the matrix method as a peer.

    pvpython bench/scaling.py [--quick] [--out DIR]

1. hemirad_bench_scaling (one process per Cornell box resolution and
   strategy): scene build time, time per transport ray at 1 and 2 threads,
   peak engine memory per patch. Writes DIR/scaling.csv.
2. The deterministic matrix method (hemirad_reference: form factors from k
   stratified rays per patch, Gauss-Seidel) against Monte Carlo shooting
   (Uniform) with the same total rays on the Cornell box at growing
   resolutions: wall time and each method's own error estimate (the
   matrix's from two independent halves, the shooter's RadiosityStdError
   from its batches), both as area-weighted relative RMS. The matrix needs
   patches^2 doubles and its rays grow as patches x k. Writes DIR/matrix.csv.
Both tables go to DIR/scaling.md; the plot to DIR/scaling.png.
"""
import argparse
import csv
import io
import math
import os
import re
import subprocess
import sys
import tempfile
import time

import numpy as np

from hemirad import pipeline
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkFiltersVerdict import vtkCellSizeFilter

from targets import write_rows

HERE = os.path.dirname(os.path.abspath(__file__))
BIN = os.path.join(os.environ.get("HEMIRAD_BUILD", os.path.join(HERE, "..", "build")), "bin")


def run_scaling(resolutions, strategies, rays):
    header = subprocess.run([os.path.join(BIN, "hemirad_bench_scaling"), "--header"],
                            check=True, capture_output=True, text=True).stdout
    lines = [header.strip()]
    for r in resolutions:
        for s, max_res in strategies:
            if r > max_res:
                continue
            out = subprocess.run([os.path.join(BIN, "hemirad_bench_scaling"), str(r), str(rays), s],
                                 check=True, capture_output=True, text=True).stdout.strip()
            print("  scaling " + out, flush=True)
            lines.append(out)
    return list(csv.DictReader(io.StringIO("\n".join(lines) + "\n")))


def relative_rms(values, reference, area):
    lit = reference > 0
    w = area[lit] / area[lit].sum()
    return math.sqrt(np.sum(w * (values[lit] / reference[lit]) ** 2))


def run_matrix(resolutions, per_patch, tmp):
    rows = []
    for r in resolutions:
        pd = pipeline.cornell_box(r)
        vtp = os.path.join(tmp, "cornell_r%d.vtp" % r)
        from strategies import write_vtp
        write_vtp(pd, vtp)
        n = pd.GetNumberOfCells()
        t = time.time()
        out = subprocess.run([os.path.join(BIN, "hemirad_reference"), vtp, os.path.join(tmp, "ref.csv"),
                              str(per_patch), "1"], check=True, capture_output=True, text=True).stdout
        matrix_s = time.time() - t  # the whole program: read, form factors, solve, write
        matrix_se = float(re.search(r"relative RMS standard error ([0-9.eE+-]+)", out).group(1))
        rays = n * per_patch
        res, _ = pipeline.solve(pd, rays=rays, seed=1, threshold=1e-6, strategy="Uniform")
        B = vtk_to_numpy(res.GetCellData().GetArray("Radiosity")).mean(1)
        se = vtk_to_numpy(res.GetCellData().GetArray("RadiosityStdError")).mean(1)
        f = vtkCellSizeFilter()
        f.SetInputData(pd)
        f.ComputeAreaOn()
        f.Update()
        area = vtk_to_numpy(f.GetOutput().GetCellData().GetArray("Area")).astype(float)
        row = dict(resolution=r, patches=n, rays=rays, matrix_seconds=matrix_s, matrix_se=matrix_se,
                   matrix_mib=n * n * 8 / 2 ** 20,
                   mc_seconds=pipeline.field_value(res, "SolveSeconds"),
                   mc_se=relative_rms(se, B, area))
        print("  matrix %s" % row, flush=True)
        rows.append(row)
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    if args.quick:
        resolutions, rays, strategies = [3, 8], 200000, [("Uniform", 99), ("VisibleSurface", 99)]
        mres, per_patch = [2, 4], 2000
    else:
        # 1e3 to 1e6 triangles. At 1e6 the probe share (half of the rays
        # over the patches) is below the five initial probes: the hemisphere
        # strategies would be Uniform there, so they stop at 1e5.
        resolutions, rays = [5, 16, 51, 162], 4000000
        strategies = [("Uniform", 999), ("Auto", 51), ("VisibleSurface", 51), ("LocalDensity", 51)]
        mres, per_patch = [2, 4, 8, 16], 20000
    scaling = run_scaling(resolutions, strategies, rays)
    with tempfile.TemporaryDirectory() as tmp:
        matrix = run_matrix(mres, per_patch, tmp)
    for name, rows in (("scaling", scaling), ("matrix", matrix)):
        write_rows(os.path.join(args.out, name + ".csv"), rows)
    plot(scaling, matrix, args.out)
    report(scaling, matrix, rays, per_patch, args.out)


def plot(scaling, matrix, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.5))
    for s in dict.fromkeys(r["strategy"] for r in scaling):
        rs = [r for r in scaling if r["strategy"] == s]
        a.loglog([int(r["triangles"]) for r in rs], [float(r["ns_per_ray_2t"]) for r in rs], marker="o", label=s)
    a.set_xlabel("triangles")
    a.set_ylabel("ns per transport ray (2 threads, incl. subdivision)")
    a.grid(True, which="both", alpha=0.3)
    a.legend(fontsize=8)
    p = [r["patches"] for r in matrix]
    b.loglog(p, [r["matrix_seconds"] for r in matrix], marker="s", label="matrix method")
    b.loglog(p, [r["mc_seconds"] for r in matrix], marker="o", label="Monte Carlo shooting (Uniform)")
    b.set_xlabel("patches (Cornell box; same total rays for both)")
    b.set_ylabel("seconds")
    b.grid(True, which="both", alpha=0.3)
    b.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "scaling.png"), dpi=110)
    plt.close(fig)


def report(scaling, matrix, rays, per_patch, out):
    L = ["Cornell box at growing resolutions, %g transport rays (threshold 0: the whole budget; "
         "subdivision probes come out of it), one process per row (`hemirad_bench_scaling`). "
         "Time per ray includes the subdivision. Engine memory: resident high-water mark above the "
         "process before the scene build." % rays, "",
         "| resolution | triangles | patches | strategy | build s | ns/ray 1 thread | ns/ray 2 threads "
         "| 2 threads / 1 | engine MiB | bytes per patch |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in scaling:
        L.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["resolution"], r["triangles"], r["patches"], r["strategy"], r["build_s"],
            r["ns_per_ray_1t"], r["ns_per_ray_2t"], r["speedup_2t"], r["engine_peak_mib"],
            r["bytes_per_patch"]))
    L += ["", "The matrix method (`hemirad_reference`, %d stratified rays per patch, then "
          "Gauss-Seidel) against Monte Carlo shooting with the same total rays; each method's error "
          "is its own estimate (area-weighted relative RMS standard error)." % per_patch, "",
          "| patches | rays | matrix s | matrix error | matrix F MiB | shooting s | shooting error "
          "| matrix s / shooting s |", "|---|---|---|---|---|---|---|---|"]
    for r in matrix:
        L.append("| %d | %d | %.2f | %.4f | %.1f | %.2f | %.4f | %.1f |" % (
            r["patches"], r["rays"], r["matrix_seconds"], r["matrix_se"], r["matrix_mib"],
            r["mc_seconds"], r["mc_se"], r["matrix_seconds"] / r["mc_seconds"]))
    L.append("")
    with open(os.path.join(out, "scaling.md"), "w") as f:
        f.write("\n".join(L))


if __name__ == "__main__":
    sys.path.insert(0, HERE)
    sys.exit(main())
