"""Run time against error for every strategy, against a reference solution.

    pvpython bench/strategies.py [--quick] [--out DIR]

For each scene: a reference radiosity from bench/reference_solver.cpp
(form factors from stratified rays + Gauss-Seidel; cached in DIR/cache),
then every strategy at several ray budgets and seeds. Writes
DIR/strategies.csv, DIR/rmse_vs_time_<scene>.png and DIR/strategies.md (the
tables RESULTS.md includes). The reference's own error must be at least 10x
below every error it judges: where the smallest median RMSE of a scene is
not 12x above it, the reference is solved again with 2^k times the rays
(cached too), and any error still below 10x is flagged.
"""
import argparse
import csv
import hashlib
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

from hemirad import pipeline
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

import scenes as scene_lib
from targets import interp_time, write_rows

HERE = os.path.dirname(os.path.abspath(__file__))
BUILD = os.environ.get("HEMIRAD_BUILD", os.path.join(HERE, "..", "build"))

# (label, Strategy, Subdivision, Allocation). The visible-surface criteria
# and Auto are adaptive by definition (they ignore Subdivision).
CONFIGS = [
    ("Uniform", "Uniform", "Adaptive", "Projected"),
    ("LocalDensity/Regular", "LocalDensity", "Regular", "Projected"),
    ("LocalDensity/Adaptive", "LocalDensity", "Adaptive", "Projected"),
    ("GlobalDensity/Regular", "GlobalDensity", "Regular", "Projected"),
    ("GlobalDensity/Adaptive", "GlobalDensity", "Adaptive", "Projected"),
    ("GlobalDensityDynamic/Regular", "GlobalDensityDynamic", "Regular", "Projected"),
    ("GlobalDensityDynamic/Adaptive", "GlobalDensityDynamic", "Adaptive", "Projected"),
    ("VisibleSurface", "VisibleSurface", "Adaptive", "Projected"),
    ("VisibleSurfaceNeighbours", "VisibleSurfaceNeighbours", "Adaptive", "Projected"),
    ("VisibleSurfaceDynamic", "VisibleSurfaceDynamic", "Adaptive", "Projected"),
    ("Auto", "Auto", "Adaptive", "Projected"),
    # The paper's allocation as written (equal rays per leaf / by score).
    ("LocalDensity/Regular/PerLeaf", "LocalDensity", "Regular", "PerLeaf"),
    ("VisibleSurface/PerLeaf", "VisibleSurface", "Adaptive", "PerLeaf"),
]
QUICK_CONFIGS = ["Uniform", "LocalDensity/Regular", "VisibleSurface", "Auto"]


def write_vtp(pd, path):
    w = vtkXMLPolyDataWriter()
    w.SetFileName(path)
    w.SetInputData(pd)
    w.SetDataModeToBinary()
    w.Write()


# Rays per patch of the small reference solve whose output keys the cache.
KEY_RAYS = 64


def reference_behaviour(vtp):
    """The output of a small reference solve of the scene (KEY_RAYS rays per
    patch, seed 1), timing left out: it changes exactly when what computes the
    reference (reader, scene builder, Scene's geometry and visibility, the
    reference solver) changes its numbers, and not when their source is only
    edited or reformatted."""
    exe = os.path.join(BUILD, "bin", "hemirad_reference")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "key.csv")
        subprocess.run([exe, vtp, out, str(KEY_RAYS), "1"], check=True, stdout=subprocess.DEVNULL)
        with open(out, "rb") as f:
            text = f.read()
    return re.sub(rb", seconds [0-9.e+-]+", b"", text)


def reference_key(name, pd, cache):
    """Write the scene to the cache; the key of the scene, of the reference
    solver's source and of its behaviour (reference_behaviour)."""
    os.makedirs(cache, exist_ok=True)
    vtp = os.path.join(cache, name + ".vtp")
    write_vtp(pd, vtp)
    digest = hashlib.sha1()
    for path in (vtp, os.path.join(HERE, "reference_solver.cpp")):
        with open(path, "rb") as f:
            digest.update(f.read())
    digest.update(reference_behaviour(vtp))
    return vtp, digest.hexdigest()[:10]


def reference(name, pd, cache, rays_per_patch):
    """Reference B (cells x 3), patch areas and the reference's relative RMS
    standard error, cached under a key of the scene and of the sources that
    compute it."""
    return cached_reference(name, *reference_key(name, pd, cache), cache, rays_per_patch)


def cached_reference(name, vtp, key, cache, rays_per_patch):
    """reference() once the scene is written and keyed."""
    out = os.path.join(cache, "%s_ref_%d_%s.csv" % (name, rays_per_patch, key))
    if not os.path.isfile(out):
        exe = os.path.join(BUILD, "bin", "hemirad_reference")
        subprocess.run([exe, vtp, out, str(rays_per_patch), "1"], check=True)
    with open(out) as f:
        header = f.readline()
    rms_se = float(header.split("relative_rms_se")[1].split(",")[0])
    data = np.loadtxt(out, delimiter=",", skiprows=2)
    order = np.argsort(data[:, 0])
    return data[order, 2:5], data[order, 1], rms_se


def best_cached_reference(name, pd, cache, min_rays):
    """The cached reference of this scene with the most rays (at least
    min_rays; computed with min_rays if there is none): reference()'s
    result and the rays per patch."""
    vtp, key = reference_key(name, pd, cache)
    prefix, suffix = name + "_ref_", "_" + key + ".csv"
    cached = [int(f[len(prefix):-len(suffix)]) for f in os.listdir(cache)
              if f.startswith(prefix) and f.endswith(suffix) and f[len(prefix):-len(suffix)].isdigit()]
    rays = max([min_rays] + cached)
    return cached_reference(name, vtp, key, cache, rays) + (rays,)


def metrics(B, ref, area):
    """Errors of one run against the reference, over the patches the
    reference lights (B > 0): area-weighted relative RMSE of the luminance
    (mean of RGB) and of each channel, the 95th percentile of the patches'
    relative luminance error, and the area-weighted mean signed relative
    error (bias: for an unbiased estimator its median over seeds is ~0)."""
    lum, rl = B.mean(1), ref.mean(1)
    lit = rl > 0
    w = area[lit] / np.sum(area[lit])
    rel = (lum[lit] - rl[lit]) / rl[lit]
    out = dict(rmse=math.sqrt(np.sum(w * rel ** 2)), p95=float(np.percentile(np.abs(rel), 95)),
               bias=float(np.sum(w * rel)))
    for c, name in enumerate("rgb"):
        lc = ref[:, c] > 0
        wc = area[lc] / np.sum(area[lc])
        out["rmse_" + name] = math.sqrt(np.sum(wc * ((B[lc, c] - ref[lc, c]) / ref[lc, c]) ** 2))
    return out


# The reference's own error must be at least this many times below the
# smallest error it judges (the issue asks 10x; 12x leaves room for the noise
# of the next run's errors).
REFERENCE_MARGIN = 12.0


def summarize(scene, label, rays, runs, ref, area, ref_se, ref_rays):
    """One table row: the median over seeds of each metric against `ref`."""
    ms = []
    for run in runs:
        m = metrics(run["B"], ref, area)
        m.update(seconds=run["seconds"], transport_rays=run["transport_rays"],
                 subdivision_rays=run["subdivision_rays"])
        ms.append(m)
    row = dict(scene=scene, strategy=label, rays=rays, patches=len(area))
    for key in ms[0]:
        row[key] = statistics.median(m[key] for m in ms)
    row.update(efficiency=1.0 / (row["rmse"] ** 2 * row["seconds"]), reference_se=ref_se,
               reference_rays=int(ref_rays or 0), judged=int(row["rmse"] >= 10 * ref_se))
    return row


def time_to(rows, target):
    """Seconds the rows' (seconds, rmse) curve needs to reach `target`
    (targets.interp_time: log-log between the budgets that bracket it)."""
    return interp_time([(r["seconds"], r["rmse"]) for r in rows], target)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    ap.add_argument("--report-only", action="store_true",
                    help="tables and plots from DIR/strategies.csv, no solves")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    budgets = [100000, 400000] if args.quick else [100000, 400000, 1600000, 6400000]
    seeds = [1, 2] if args.quick else [1, 2, 3, 4, 5]
    ref_rays = 200000 if args.quick else 2000000
    configs = [c for c in CONFIGS if not args.quick or c[0] in QUICK_CONFIGS]
    if args.report_only:
        return report_only(args, budgets, seeds, ref_rays, configs)
    rows = []
    cache = os.path.join(args.out, "cache")
    for name, build, exact in scene_lib.all_scenes(args.quick):
        pd = build()
        scene_rays = ref_rays
        if exact is not None:
            ref, area, ref_se = analytic_reference(pd, exact)
        else:
            ref, area, ref_se, scene_rays = best_cached_reference(name, pd, cache, ref_rays)
        print("%s: %d patches, reference relative RMS SE %.2g" % (name, len(area), ref_se), flush=True)
        runs = {}
        for label, strategy, subdivision, allocation in configs:
            for rays in budgets:
                for seed in seeds:
                    out, _ = pipeline.solve(pd, rays=rays, seed=seed, threshold=1e-5,
                                            strategy=strategy, subdivision=subdivision,
                                            allocation=allocation, max_level=3)
                    B = vtk_to_numpy(out.GetCellData().GetArray("Radiosity")).astype(float)
                    runs.setdefault((label, rays), []).append(dict(
                        B=B, seconds=pipeline.field_value(out, "SolveSeconds"),
                        transport_rays=pipeline.field_value(out, "TransportRays"),
                        subdivision_rays=pipeline.field_value(out, "SubdivisionRays")))
                row = summarize(name, label, rays, runs[(label, rays)], ref, area, ref_se,
                                exact is None and scene_rays)
                print("  %-30s %8d rays  rmse %.4f  p95 %.4f  bias %+.4f  %.3f s" % (
                    label, rays, row["rmse"], row["p95"], row["bias"], row["seconds"]), flush=True)
        # The reference must be at least 10x more accurate than every error it
        # judges: if the smallest median RMSE is not (with a margin, 12x), solve
        # the reference again with 2^k times the rays (cached like the first).
        while exact is None:
            smallest = min(summarize(name, l, b, r, ref, area, ref_se, scene_rays)["rmse"]
                           for (l, b), r in runs.items())
            if smallest >= REFERENCE_MARGIN * ref_se:
                break
            need = (REFERENCE_MARGIN * ref_se / smallest) ** 2
            scene_rays *= 2 ** max(1, math.ceil(math.log2(need)))
            ref, area, ref_se = reference(name, pd, cache, scene_rays)
            print("  smallest RMSE %.4f: reference again with %d rays per patch, relative RMS SE %.2g"
                  % (smallest, scene_rays, ref_se), flush=True)
        for label, _, _, _ in configs:
            for rays in budgets:
                rows.append(summarize(name, label, rays, runs[(label, rays)], ref, area, ref_se,
                                      exact is None and scene_rays))
    write_rows(os.path.join(args.out, "strategies.csv"), rows)
    plot(rows, args.out, configs)
    table(rows, args.out, budgets, seeds, ref_rays, configs)


def report_only(args, budgets, seeds, ref_rays, configs):
    """Tables and plots again from DIR/strategies.csv, without solving."""
    with open(os.path.join(args.out, "strategies.csv")) as f:
        rows = []
        for r in csv.DictReader(f):
            rows.append({k: (v if k in ("scene", "strategy") else float(v)) for k, v in r.items()})
    plot(rows, args.out, configs)
    table(rows, args.out, budgets, seeds, ref_rays, configs)


def analytic_reference(pd, exact):
    """The furnace: B = exact on every patch, no reference error."""
    from vtkmodules.vtkFiltersVerdict import vtkCellSizeFilter
    f = vtkCellSizeFilter()
    f.SetInputData(pd)
    f.ComputeAreaOn()
    f.Update()
    area = vtk_to_numpy(f.GetOutput().GetCellData().GetArray("Area")).astype(float)
    return np.full((pd.GetNumberOfCells(), 3), exact), area, 0.0


def plot(rows, out, configs):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    for scene in sorted({r["scene"] for r in rows}):
        fig, ax = plt.subplots(figsize=(7, 5))
        for i, (label, _, _, _) in enumerate(configs):
            pts = [(r["seconds"], r["rmse"]) for r in rows if r["scene"] == scene and r["strategy"] == label]
            if pts:
                ax.loglog(*zip(*pts), marker="o", label=label, color=plt.cm.tab20(i % 20),
                          linestyle="--" if "PerLeaf" in label else "-",
                          linewidth=2.5 if label == "Uniform" else 1.2)
        for level in TARGETS:
            ax.axhline(level, color="grey", linewidth=0.5)
        ax.set_xlabel("solve time (s)")
        ax.set_ylabel("relative RMSE of radiosity (area-weighted)")
        ax.set_title(scene)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "rmse_vs_time_%s.png" % scene), dpi=110)
        plt.close(fig)


TARGETS = (0.05, 0.02, 0.01)


def table(rows, out, budgets, seeds, ref_rays, configs):
    lines = ["Median over seeds %s; reference: at least %d stratified rays per patch, more where "
             "its own error was not 12x below the smallest RMSE (per scene below; furnace: analytic)."
             % (seeds, ref_rays),
             "Efficiency = 1 / (RMSE^2 x seconds), shown relative to Uniform at the same budget "
             "(> 1: better than Uniform). * marks an RMSE below 10x the reference's own error.", ""]
    speedups = []
    for scene in [s for s in dict.fromkeys(r["scene"] for r in rows)]:
        srows = [r for r in rows if r["scene"] == scene]
        ref_se = srows[0]["reference_se"]
        ref_rays_scene = int(srows[0].get("reference_rays", 0))
        lines += ["### %s (%d patches, reference %s, relative RMS SE %.2g)" % (
            scene, srows[0]["patches"],
            "%.3g rays per patch" % ref_rays_scene if ref_rays_scene else "analytic", ref_se), "",
                  "| strategy | " + " | ".join("%g rays: RMSE, s, eff." % b for b in budgets) +
                  " | at %g rays: p95, bias, RMSE R/G/B | time to 5%% / 2%% / 1%% (Uniform's / its) |" % budgets[-1],
                  "|---|" + "---|" * (len(budgets) + 2)]
        uni = [r for r in srows if r["strategy"] == "Uniform"]
        for label, _, _, _ in configs:
            mine = [r for r in srows if r["strategy"] == label]
            cells = []
            for b in budgets:
                r = next(x for x in mine if x["rays"] == b)
                u = next(x for x in uni if x["rays"] == b)
                cells.append("%.4f%s, %.2f, %.2f" % (r["rmse"], "" if r["judged"] else "*", r["seconds"],
                                                     r["efficiency"] / u["efficiency"]))
            last = mine[-1]
            cells.append("%.3f, %+.4f, %.3f/%.3f/%.3f" % (last["p95"], last["bias"], last["rmse_r"],
                                                          last["rmse_g"], last["rmse_b"]))
            ratios = []
            for level in TARGETS:
                tu, tm = time_to(uni, level), time_to(mine, level)
                ratios.append("%.2f" % (tu / tm) if tu and tm else "-")
                if tu and tm:
                    speedups.append((scene, label, level, tu / tm))
            cells.append(" / ".join(ratios))
            lines.append("| %s | %s |" % (label, " | ".join(cells)))
        lines.append("")
    lines += ["Time-to-error ratios: '-' where the budgets do not bracket the level for both "
              "(interpolated log-log between the two budgets around it).", ""]
    best = {}
    for scene, label, level, ratio in speedups:
        if label != "Uniform" and level == 0.02 and ratio > best.get(scene, ("", 0))[1]:
            best[scene] = (label, ratio)
    if best:
        lines += ["Best strategy to 2% RMSE, as a speed-up over Uniform (> 1: sooner):", ""]
        lines += ["- %s: %s, %.2fx" % (scene, lab, ratio) for scene, (lab, ratio) in best.items()]
        lines.append("")
    autos = [(scene, level, ratio) for scene, label, level, ratio in speedups
             if label == "Auto" and (scene.startswith("furnace") or scene.startswith("cornell"))]
    if autos:
        worst = min(autos, key=lambda x: x[2])
        lines += ["Auto against Uniform on the furnace and the Cornell box: worst time-to-error "
                  "ratio %.2f (%s, %g RMSE); the target is at least 0.91 (no more than 10%% slower)."
                  % (worst[2], worst[0], worst[1]), ""]
    with open(os.path.join(out, "strategies.md"), "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
