"""Error bars that mean what they say, and TargetError (issue 17).

    pvpython bench/calibration.py [--quick] [--seeds N] [--scenes a,b] [--name calibration]

(--quick: cornell_r4, 4 seeds, the 5% target; for bench/run.sh --quick.)

Per bench scene, with the default settings, against the reference of
strategies.py (the furnace: exact):
- coverage: the fraction of (patch, channel) values within RadiosityError95
  of the reference (goal 95%), and within 1.96 RadiosityStdError (what a
  reader who assumes a normal distribution would use), over the seeds of
  fixed-budget runs at two budgets;
- EstimatedError against the true error measured the same way (area-weighted
  RMS over patches and channels of B - reference, over the area-weighted mean
  reference), as the ratio of their RMS over the seeds (goal within 10%);
- TargetError 5%, 2%, 1%: the true error reached (RMS over the seeds), the
  rays traced (every ray: pilot and set-aside batches included), and the rays
  a fixed budget needs for that same true error, from the two fixed budgets'
  errors (RMSE ~ rays^-a between them): their ratio (goal at most 1.3x).

The reference's own error is at least 12x below the errors judged
(strategies.REFERENCE_MARGIN); it is not subtracted (it adds under 0.4% to a
true error). Writes DIR/NAME.csv and DIR/NAME.md.
"""
import argparse
import math
import os
import sys

import numpy as np

from hemirad import pipeline
from vtkmodules.util.numpy_support import vtk_to_numpy

import scenes as scene_lib
import strategies
from targets import write_rows

HERE = os.path.dirname(os.path.abspath(__file__))
SCENES = ["sphere", "cornell_r4", "wall_clutter", "room_opening", "open_scene"]
FIXED = [400000, 1600000]
TARGETS = [0.05, 0.02, 0.01]


def run(pd, seed, **kw):
    out, _ = pipeline.solve(pd, seed=seed, threshold=1e-5, **kw)
    cd = out.GetCellData()
    get = lambda name: vtk_to_numpy(cd.GetArray(name)).astype(float)
    return dict(B=get("Radiosity"), se=get("RadiosityStdError"), e95=get("RadiosityError95"),
                estimated=pipeline.field_value(out, "EstimatedError"),
                traced=pipeline.field_value(out, "TracedRays"),
                reached=pipeline.field_value(out, "TargetReached"))


def true_error(B, ref, area):
    """As EstimatedError: sqrt(area-weighted mean of (B - ref)^2) / area-weighted mean ref."""
    w = area[:, None]
    return math.sqrt(np.sum(w * (B - ref) ** 2) / (3 * area.sum())) / (np.sum(w * ref) / (3 * area.sum()))


def fixed_rows(name, pd, ref, area, seeds):
    rows = []
    for rays in FIXED:
        cover95 = cover196 = values = 0
        est2 = true2 = 0.0
        for seed in seeds:
            r = run(pd, seed, rays=rays)
            err = np.abs(r["B"] - ref)
            cover95 += int(np.sum(err <= r["e95"]))
            cover196 += int(np.sum(err <= 1.96 * r["se"]))
            values += err.size
            est2 += r["estimated"] ** 2
            true2 += true_error(r["B"], ref, area) ** 2
        rows.append(dict(scene=name, kind="fixed", rays=rays, seeds=len(seeds),
                         coverage95=cover95 / values, coverage196=cover196 / values,
                         estimated=math.sqrt(est2 / len(seeds)), true=math.sqrt(true2 / len(seeds))))
        print("%-14s fixed %8d rays: coverage %.3f (1.96 SE: %.3f), EstimatedError %.4f, true %.4f"
              % (name, rays, rows[-1]["coverage95"], rows[-1]["coverage196"], rows[-1]["estimated"],
                 rows[-1]["true"]), flush=True)
    return rows


def needed_rays(fixed, error):
    """Rays a fixed budget needs for `error`, from the two fixed budgets' true errors."""
    (r0, e0), (r1, e1) = [(f["rays"], f["true"]) for f in fixed]
    a = math.log(e0 / e1) / math.log(r1 / r0)
    return r0 * (e0 / error) ** (1.0 / a), a


def target_rows(name, pd, ref, area, seeds, fixed, cap, targets):
    rows = []
    for target in targets:
        true2, traced, reached = 0.0, [], 0
        for seed in seeds:
            r = run(pd, seed, rays=cap, target_error=target)
            true2 += true_error(r["B"], ref, area) ** 2
            traced.append(r["traced"])
            reached += r["reached"]
        true = math.sqrt(true2 / len(seeds))
        need, a = needed_rays(fixed, true)
        rows.append(dict(scene=name, kind="target", target=target, seeds=len(seeds), true=true,
                         rays=float(np.mean(traced)), fixed_rays=need, exponent=a,
                         ratio=float(np.mean(traced)) / need, reached=reached / len(seeds)))
        print("%-14s target %.3f: true error %.4f, %d rays (fixed budget for it: %d, ratio %.2f), "
              "reached %d/%d" % (name, target, true, rows[-1]["rays"], need, rows[-1]["ratio"],
                                 reached, len(seeds)), flush=True)
    return rows


def report(rows, out, name):
    lines = ["Default settings; coverage over every (patch, channel) of every seed's run; errors "
             "as EstimatedError defines them (area-weighted RMS of B - reference over the "
             "area-weighted mean reference), RMS over the seeds.", "",
             "| scene | rays | seeds | coverage of RadiosityError95 | of 1.96 RadiosityStdError | "
             "EstimatedError | true error | ratio |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["kind"] == "fixed":
            lines.append("| %s | %g | %d | %.1f%% | %.1f%% | %.4f | %.4f | %.2f |" % (
                r["scene"], r["rays"], r["seeds"], 100 * r["coverage95"], 100 * r["coverage196"],
                r["estimated"], r["true"], r["estimated"] / r["true"]))
    lines += ["", "TargetError: rays traced (pilot and set-aside batches included) against the rays "
              "a fixed budget needs for the same true error (RMSE ~ rays^-a between the two fixed "
              "budgets).", "",
              "| scene | target | seeds | reached | true error | rays | fixed budget for it | a | ratio |",
              "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["kind"] == "target":
            lines.append("| %s | %g | %d | %.0f%% | %.4f | %.3g | %.3g | %.2f | %.2f |" % (
                r["scene"], r["target"], r["seeds"], 100 * r["reached"], r["true"], r["rays"],
                r["fixed_rays"], r["exponent"], r["ratio"]))
    with open(os.path.join(out, name + ".md"), "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    ap.add_argument("--seeds", type=int, default=12)
    ap.add_argument("--scenes", help="comma-separated subset of " + ",".join(SCENES))
    ap.add_argument("--cap", type=float, default=2e8, help="Rays of the TargetError runs (a cap)")
    ap.add_argument("--name", default="calibration")
    args = ap.parse_args()
    # --quick: the scene whose reference the quick paired.py run computed.
    names = args.scenes.split(",") if args.scenes else (["cornell_r4"] if args.quick else SCENES)
    builders = {n: (b, e) for n, b, e in scene_lib.all_scenes(False) + scene_lib.all_scenes(True)}
    seeds = list(range(301, 301 + (4 if args.quick else args.seeds)))
    rows = []
    for name in names:
        build, exact = builders[name]
        pd = build()
        if exact is not None:
            ref, area, _ = strategies.analytic_reference(pd, exact)
        else:
            ref, area, _, _ = strategies.best_cached_reference(
                name, pd, os.path.join(args.out, "cache"), 200000 if args.quick else 2000000)
        fixed = fixed_rows(name, pd, ref, area, seeds)
        rows += fixed
        rows += target_rows(name, pd, ref, area, seeds, fixed, int(args.cap),
                            TARGETS[:1] if args.quick else TARGETS)
    keys = sorted({k for r in rows for k in r})
    write_rows(os.path.join(args.out, args.name + ".csv"), [{k: r.get(k, "") for k in keys} for r in rows])
    report(rows, args.out, args.name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
