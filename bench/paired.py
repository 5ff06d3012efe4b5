"""Time to equal error, strategy against Uniform, from paired runs at equal rays.

    pvpython bench/paired.py [--quick] [--out DIR]

Reading a time-to-error ratio off two noisy RMSE-against-time curves (as
strategies.py does) cannot resolve a 10% difference. This script measures it
directly. Both estimators are unbiased, so at a fixed configuration their
mean squared error falls as 1/rays: a strategy that, at the same rays, has
mean squared error M_s in time T_s reaches any error level in

    t_s / t_Uniform = (T_s / T_Uniform) x (M_s / M_Uniform)

of Uniform's time (for budgets where the fixed costs are what they are at
that budget; each budget is reported on its own). For every seed, Uniform and
the strategy run back to back at the same rays, in alternating order (so a
drift of the machine's load hits both alike). The squared errors are against
the reference of strategies.py (its expected contribution, the square of its
relative RMS standard error, is subtracted; the furnace's is exact). The
ratio uses the mean of the squared errors (the unbiased estimate of each MSE)
and the median of the per-seed time ratios (robust against a busy machine);
its 95% interval comes from a bootstrap over the seed pairs (fixed generator
seed). Writes DIR/paired.csv and DIR/paired.md; targets.py judges the
issue's targets from DIR/paired.csv when it exists.
"""
import argparse
import csv
import os
import sys

import numpy as np

from hemirad import pipeline
from vtkmodules.util.numpy_support import vtk_to_numpy

import scenes as scene_lib
import strategies
from targets import write_rows

HERE = os.path.dirname(os.path.abspath(__file__))

# (scene, strategies compared with Uniform, budgets). The furnace and the
# Cornell box judge "Auto never more than 10% slower than Uniform to any
# error level" (budgets spanning about 4% to 0.4% RMSE); the mixed scenes
# judge "the best hemisphere strategy reaches 2% RMSE at least 2x sooner"
# at the budget where Uniform's RMSE is near 2%.
FULL = [
    ("furnace_8", ["Auto"], [100000, 400000, 1600000, 6400000]),
    ("cornell_r2", ["Auto"], [100000, 400000, 1600000, 6400000]),
    ("cornell_r4", ["Auto"], [100000, 400000, 1600000, 6400000]),
    ("wall_clutter", ["Auto", "VisibleSurface"], [800000]),
    ("flat_wall_vs_clutter", ["Auto", "VisibleSurface"], [800000]),
    ("room_opening", ["Auto", "VisibleSurface"], [1600000]),
    ("open_scene", ["Auto", "VisibleSurface"], [1600000]),
]
QUICK = [("furnace_4", ["Auto", "Uniform+Sobol+Bidirectional+Direct+Control"], [100000]),
         ("cornell_r4", ["Auto", "Uniform+Sobol+Bidirectional+Direct+Control"], [100000])]
# Issue 13: each variance-reduction option alone and combined, and the
# hemisphere strategies on top of them, against the pseudo-random shooting
# baseline ("Uniform"), on every bench scene at three budgets
# (--plan variance).
VARIANTS = ["Uniform+Sobol", "Uniform+Bidirectional", "Uniform+Direct", "Uniform+Control",
            "Uniform+Sobol+Bidirectional", "Uniform+Sobol+Bidirectional+Direct",
            "Uniform+Sobol+Bidirectional+Direct+Control",
            "Auto+Sobol+Bidirectional+Direct+Control",
            "VisibleSurface+Sobol+Bidirectional+Direct+Control"]
VARIANCE = [(name, VARIANTS, [100000, 400000, 1600000])
            for name in ("furnace_8", "sphere", "cornell_r2", "cornell_r4", "wall_clutter",
                         "flat_wall_vs_clutter", "room_opening", "open_scene")]
CONFIG = {c[0]: c[1:] for c in strategies.CONFIGS}
# Label suffixes: the point set, the estimator, direct light and the control
# variate (the baseline's are PseudoRandom, Shooting, neither).
OPTIONS = {"Sobol": ("points", "Sobol"), "Bidirectional": ("estimator", "Bidirectional"),
           "Direct": ("direct_light", True), "Control": ("control_variate", True)}


def solve_options(label):
    """hemirad.solve keywords of a label "Strategy[+Sobol][+Bidirectional][+Direct][+Control]"."""
    base, *extras = label.split("+")
    strategy, subdivision, allocation = CONFIG[base]
    kw = dict(strategy=strategy, subdivision=subdivision, allocation=allocation,
              points="PseudoRandom", estimator="Shooting", direct_light=False,
              control_variate=False)
    for e in extras:
        key, value = OPTIONS[e]
        kw[key] = value
    return kw
BOOTSTRAP = 2000


def seed_pairs(rays, quick):
    """Seed pairs at a budget: the per-seed MSE of a small scene spreads by
    tens of percent, so resolving 10% takes hundreds of pairs; cheap budgets
    get more (1e8 rays a point, 16 to 512 pairs)."""
    return 4 if quick else max(16, min(512, round(1e8 / rays)))


def solve(pd, label, rays, seed):
    out, _ = pipeline.solve(pd, rays=rays, seed=seed, threshold=1e-5, max_level=3,
                            **solve_options(label))
    B = vtk_to_numpy(out.GetCellData().GetArray("Radiosity")).astype(float)
    return B, pipeline.field_value(out, "SolveSeconds")


def ratio(t_s, t_u, m_s, m_u, idx=None):
    """Time-to-equal-error ratio of the seed pairs idx (all by default)."""
    if idx is None:
        idx = np.arange(len(t_s))
    return float(np.median(t_s[idx] / t_u[idx]) * np.mean(m_s[idx]) / np.mean(m_u[idx]))


def compare(name, pd, ref, area, ref_se, label, rays, seeds):
    t_u, t_s, m_u, m_s = [], [], [], []
    for k, seed in enumerate(seeds):
        order = ("Uniform", label) if k % 2 == 0 else (label, "Uniform")
        got = {}
        for lab in order:
            B, seconds = solve(pd, lab, rays, seed)
            got[lab] = (seconds, strategies.metrics(B, ref, area)["rmse"] ** 2 - ref_se ** 2)
        t_u.append(got["Uniform"][0])
        t_s.append(got[label][0])
        m_u.append(got["Uniform"][1])
        m_s.append(got[label][1])
    t_u, t_s, m_u, m_s = map(np.asarray, (t_u, t_s, m_u, m_s))
    rng = np.random.default_rng(20261212)
    boot = sorted(ratio(t_s, t_u, m_s, m_u, rng.integers(0, len(seeds), len(seeds)))
                  for _ in range(BOOTSTRAP))
    return dict(scene=name, strategy=label, rays=rays, seeds=len(seeds),
                uniform_rmse=float(np.sqrt(np.mean(m_u))), strategy_rmse=float(np.sqrt(np.mean(m_s))),
                mse_ratio=float(np.mean(m_s) / np.mean(m_u)), time_ratio=float(np.median(t_s / t_u)),
                time_to_error_ratio=ratio(t_s, t_u, m_s, m_u),
                low95=boot[int(0.025 * BOOTSTRAP)], high95=boot[int(0.975 * BOOTSTRAP) - 1],
                reference_se=ref_se)


def exponent(rays, rmse):
    """a of RMSE ~ rays^-a, least squares in log-log (None below 2 budgets)."""
    if len(rays) < 2 or min(rmse) <= 0:
        return None
    return float(-np.polyfit(np.log(rays), np.log(rmse), 1)[0])


EXACT = 1e-4  # an RMSE below 0.01% is exact but for the truncation at threshold 1e-5: no exponent


def exponent_lines(rows):
    """Per scene and variant, the convergence exponent of the baseline and of
    the variant over the budgets measured (Monte Carlo: a = 0.5; randomised
    quasi-Monte Carlo can do better on smooth integrands)."""
    series = {}
    for r in rows:
        series.setdefault((r["scene"], r["strategy"]), []).append(r)
    lines = ["", "Convergence exponent a of RMSE ~ rays^-a (least squares over the budgets; "
             "the reference's own error is subtracted from each MSE):", "",
             "| scene | variant | budgets | a baseline | a variant |", "|---|---|---|---|---|"]
    for (scene, label), rs in series.items():
        rs = sorted(rs, key=lambda r: r["rays"])
        rays = [r["rays"] for r in rs]
        a_u = exponent(rays, [r["uniform_rmse"] for r in rs])
        exact = max(r["strategy_rmse"] for r in rs) < EXACT
        a_s = None if exact else exponent(rays, [r["strategy_rmse"] for r in rs])
        if a_u is None or (a_s is None and not exact):
            continue
        lines.append("| %s | %s | %g-%g | %.2f | %s |" % (scene, label, rays[0], rays[-1], a_u,
                                                          "exact" if exact else "%.2f" % a_s))
    return lines


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    ap.add_argument("--seeds", type=int, default=None,
                    help="seed pairs per point (default: 1e8 / rays, 16 to 512; quick 4)")
    ap.add_argument("--scenes", help="comma-separated subset of the plan's scenes")
    ap.add_argument("--plan", choices=["strategies", "variance"], default="strategies",
                    help="strategies: hemisphere strategies against Uniform (issue 4); variance: "
                         "the point sets and estimators, alone and combined (issue 13)")
    ap.add_argument("--variants", help="comma-separated subset of the plan's labels")
    ap.add_argument("--name", default="paired", help="output files DIR/NAME.csv and DIR/NAME.md")
    ap.add_argument("--rays", help="comma-separated budgets instead of the plan's")
    ap.add_argument("--report-only", action="store_true", help="DIR/NAME.md again from DIR/NAME.csv")
    args = ap.parse_args()
    if args.report_only:
        with open(os.path.join(args.out, args.name + ".csv")) as f:
            rows = [{k: (v if k in ("scene", "strategy") else float(v)) for k, v in r.items()}
                    for r in csv.DictReader(f)]
        write_report(rows, args.out, args.name)
        return 0
    plan = QUICK if args.quick else (VARIANCE if args.plan == "variance" else FULL)
    if args.scenes:
        plan = [p for p in plan if p[0] in args.scenes.split(",")]
    if args.variants:
        keep = args.variants.split(",")
        plan = [(n, [l for l in labels if l in keep], b) for n, labels, b in plan]
    if args.rays:
        plan = [(n, l, [int(float(b)) for b in args.rays.split(",")]) for n, l, _ in plan]
    builders = {name: (build, exact) for name, build, exact in scene_lib.all_scenes(False)}
    builders.update({name: (build, exact) for name, build, exact in scene_lib.all_scenes(True)})
    cache = os.path.join(args.out, "cache")
    rows = []
    for name, labels, budgets in plan:
        build, exact = builders[name]
        pd = build()
        if exact is not None:
            ref, area, ref_se = strategies.analytic_reference(pd, exact)
        else:
            ref, area, ref_se, _ = strategies.best_cached_reference(name, pd, cache,
                                                                    200000 if args.quick else 2000000)
        for label in labels:
            for rays in budgets:
                seeds = list(range(101, 101 + (args.seeds or seed_pairs(rays, args.quick))))
                row = compare(name, pd, ref, area, ref_se, label, rays, seeds)
                rows.append(row)
                print("%-22s %-24s %8d rays: RMSE %.4f vs %.4f, MSE ratio %.3f, time ratio %.3f, "
                      "time to equal error %.3f [%.3f, %.3f]" % (
                          name, label, rays, row["strategy_rmse"], row["uniform_rmse"], row["mse_ratio"],
                          row["time_ratio"], row["time_to_error_ratio"], row["low95"], row["high95"]),
                      flush=True)
    write_rows(os.path.join(args.out, args.name + ".csv"), rows)
    write_report(rows, args.out, args.name)


def write_report(rows, out, name):
    """NAME.md: the table of the rows and the convergence exponents."""
    lines = ["Seed pairs per point in the table, Uniform and the strategy back to back at equal rays. "
             "Time to equal error = (time ratio) x (MSE ratio), both strategy / Uniform "
             "(< 1: the strategy is faster); 95% bootstrap interval over the seed pairs.", "",
             "| scene | strategy | rays | seed pairs | RMSE Uniform / strategy | MSE ratio | time ratio | "
             "time to equal error [95%] |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %s | %s | %g | %d | %.4f / %.4f | %.3f | %.3f | %.3f [%.3f, %.3f] |" % (
            r["scene"], r["strategy"], r["rays"], r["seeds"], r["uniform_rmse"], r["strategy_rmse"], r["mse_ratio"],
            r["time_ratio"], r["time_to_error_ratio"], r["low95"], r["high95"]))
    lines += exponent_lines(rows)
    with open(os.path.join(out, name + ".md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())
