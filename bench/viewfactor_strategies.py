"""Do the hemisphere strategies help view factors? (issue 16, item 1)

    PYTHONPATH=build/python pvpython bench/viewfactor_strategies.py [--quick] [--seeds N]
        [--rays N] [--out DIR]

The subdivision's stratification is meant to help small, distant patches.
Per bench scene (bench/scenes.py: the ones with small patches), every
strategy with both estimators at the same rays per patch (the strategy's
probe rays counted on top), against a reference of Uniform + Bidirectional
with 32x the rays (its standard errors are printed: its error is about
1/sqrt(32) of a run's and is not subtracted):

- mse: sum over pairs of A_i (F_ij - ref)^2 / sum A_i, mean over the seeds;
- small: the same over the factors *to* the smallest patches (the 20% of
  patches of smallest area), the case the subdivision is meant for;
- ratio: a configuration's mse over Uniform + Bidirectional's at equal rays
  per patch (below 1: better), and the same in mse x (view-factor rays +
  probe rays), which charges the probes;
- seconds: the view-factor time (probes included), mean over the seeds.

Writes DIR/viewfactor_strategies.csv and .md (default bench/results).
"""
import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hemirad  # noqa: E402
import scenes  # noqa: E402

STRATEGIES = ["Uniform", "LocalDensity", "GlobalDensity", "VisibleSurface", "Auto"]
ESTIMATORS = ["Bidirectional", "Shooting"]
SCENES = [("wall_clutter", scenes.wall_clutter), ("flat_wall_vs_clutter", scenes.flat_wall_vs_clutter),
          ("room_opening", scenes.room_opening), ("open_scene", scenes.open_scene)]


def errors(vf, ref, small):
    """(mse over all pairs, mse over the pairs into `small` columns), area-weighted by row."""
    d = (vf.matrix - ref.matrix).tocoo()
    w = ref.area[d.row] * d.data ** 2
    into = small[d.col]
    total = ref.area.sum()
    return w.sum() / total, w[into].sum() / total


def run(mesh, rays, seed, strategy, estimator):
    start = time.time()
    vf = hemirad.view_factors(mesh, view_factor_rays=rays, seed=seed, strategy=strategy,
                              estimator=estimator)
    return vf, time.time() - start


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="one scene, 2 seeds, fewer rays")
    p.add_argument("--seeds", type=int, default=3)
    p.add_argument("--rays", type=int, default=1024, help="rays per patch of the runs")
    p.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                 "results"))
    a = p.parse_args()
    chosen = SCENES[:1] if a.quick else SCENES
    seeds = 2 if a.quick else a.seeds
    rays = 256 if a.quick else a.rays
    rows = []
    for name, make in chosen:
        mesh = make()
        ref, ref_s = run(mesh, 32 * rays, 999, "Uniform", "Bidirectional")
        area = ref.area
        small = area <= np.quantile(area, 0.2)
        ref_se = np.sqrt((ref.area[ref.std_error.tocoo().row] * ref.std_error.tocoo().data ** 2)
                         .sum() / area.sum())
        print("%s: %d patches, reference %.1f s, its RMS standard error %.3g"
              % (name, len(area), ref_s, ref_se), flush=True)
        base = None
        for estimator in ESTIMATORS:
            for strategy in STRATEGIES:
                mse, mse_small, secs, probes = [], [], [], []
                for seed in range(seeds):
                    vf, s = run(mesh, rays, seed, strategy, estimator)
                    e_all, e_small = errors(vf, ref, small)
                    mse.append(e_all)
                    mse_small.append(e_small)
                    secs.append(s)
                    probes.append(vf.stats.get("ViewFactorRays", 0))
                row = {"scene": name, "patches": len(area), "strategy": strategy,
                       "estimator": estimator, "mse": np.mean(mse), "small": np.mean(mse_small),
                       "seconds": np.mean(secs)}
                if base is None:
                    base = row
                row["ratio"] = row["mse"] / base["mse"]
                row["ratio_small"] = row["small"] / base["small"]
                row["ratio_time"] = row["mse"] * row["seconds"] / (base["mse"] * base["seconds"])
                rows.append(row)
                print("  %-14s %-13s mse %.3g (x%.2f)  small %.3g (x%.2f)  %.2f s (mse x time x%.2f)"
                      % (strategy, estimator, row["mse"], row["ratio"], row["small"],
                         row["ratio_small"], row["seconds"], row["ratio_time"]), flush=True)
    write(a.out, rows, rays, seeds, a)


def write(out, rows, rays, seeds, a):
    os.makedirs(out, exist_ok=True)
    keys = ["scene", "patches", "strategy", "estimator", "mse", "ratio", "small", "ratio_small",
            "seconds", "ratio_time"]
    with open(os.path.join(out, "viewfactor_strategies.csv"), "w") as f:
        f.write(",".join(keys) + "\n")
        for r in rows:
            f.write(",".join(str(r[k]) for k in keys) + "\n")
    cmd = "PYTHONPATH=build/python pvpython bench/viewfactor_strategies.py" + (
        " --quick" if a.quick else " --seeds %d --rays %d" % (seeds, rays))
    with open(os.path.join(out, "viewfactor_strategies.md"), "w") as f:
        f.write("# View factors: strategies and estimators at equal rays per patch\n\n")
        f.write("`%s` (%d rays per patch, %d seeds; reference: Uniform + Bidirectional, 32x the "
                "rays). Ratios are to Uniform + Bidirectional on the same scene (below 1: "
                "better); `small` is the error of the factors into the 20%% smallest patches; "
                "`x time` charges the time (probes included).\n\n" % (cmd, rays, seeds))
        f.write("| scene | patches | strategy | estimator | MSE | ratio | small MSE | ratio "
                "(small) | seconds | ratio (MSE x time) |\n|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write("| %s | %d | %s | %s | %.3g | %.2f | %.3g | %.2f | %.2f | %.2f |\n" % (
                r["scene"], r["patches"], r["strategy"], r["estimator"], r["mse"], r["ratio"],
                r["small"], r["ratio_small"], r["seconds"], r["ratio_time"]))
    print("wrote %s/viewfactor_strategies.{csv,md}" % out)


if __name__ == "__main__":
    main()
