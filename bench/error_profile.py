"""Where the error is: the area-weighted relative MSE of a scene split over
groups of patches (by SurfaceId), for Uniform and for hemisphere strategies,
at one budget, the mean over seeds. Shows which patches carry the error,
and so which shooters' sampling could reduce it.

    pvpython bench/error_profile.py [SCENE] [--rays N] [--out FILE.md]

Scenes from bench/scenes.py; references from the cache of strategies.py
(computed if missing).
"""
import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import scenes  # noqa: E402
import strategies  # noqa: E402
from hemirad import pipeline  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

# Surface-id groups (first id, last id, name) of the scenes built by scenes.py.
GROUPS = {
    "open_scene": [(0, 0, "ground"), (1, 1, "light"), (2, 6, "block"), (7, 10 ** 9, "cluster")],
    "room_opening": [(0, 5, "room walls"), (6, 6, "light"), (7, 7, "outside ground"),
                     (8, 10 ** 9, "outside boxes")],
    "wall_clutter": [(0, 5, "room walls"), (6, 6, "light"), (7, 8, "middle wall"),
                     (9, 10 ** 9, "clutter")],
    "flat_wall_vs_clutter": [(0, 5, "room walls"), (6, 6, "light"), (7, 7, "flat panel"),
                             (8, 10 ** 9, "cube rack")],
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scene", nargs="?", default="open_scene", choices=sorted(GROUPS))
    ap.add_argument("--rays", type=int, default=1600000)
    ap.add_argument("--strategies", default="Uniform,Auto,VisibleSurface")
    ap.add_argument("--out")
    ap.add_argument("--cache", default=os.path.join(HERE, "results", "cache"))
    args = ap.parse_args()
    build = dict((n, b) for n, b, _ in scenes.all_scenes(False))[args.scene]
    pd = build()
    ref, area, _, _ = strategies.best_cached_reference(args.scene, pd, args.cache, 2000000)
    sid = vtk_to_numpy(pd.GetCellData().GetArray("SurfaceId"))
    r = ref.mean(1)
    lit = r > 0
    w = np.where(lit, area, 0.0) / area[lit].sum()
    groups = [(name, (sid >= lo) & (sid <= hi)) for lo, hi, name in GROUPS[args.scene]]
    lines = ["Error profile of %s at %g rays (mean of 3 seeds): area-weighted relative MSE, "
             "split over groups of patches." % (args.scene, args.rays), "",
             "| strategy | MSE | " + " | ".join("%s (%d patches)" % (n, m.sum()) for n, m in groups) + " |",
             "|---|---|" + "---|" * len(groups)]
    for strat in args.strategies.split(","):
        total, parts = 0.0, np.zeros(len(groups))
        for seed in (1, 2, 3):
            out, _ = pipeline.solve(pd, rays=args.rays, seed=seed, threshold=1e-5, strategy=strat)
            B = vtk_to_numpy(out.GetCellData().GetArray("Radiosity")).mean(1)
            e2 = w * np.where(lit, (B - r) / np.where(lit, r, 1.0), 0.0) ** 2
            total += e2.sum() / 3
            parts += np.array([e2[m].sum() for _, m in groups]) / 3
        lines.append("| %s | %.2e | %s |" % (strat, total, " | ".join(
            "%.2e (%.0f%%)" % (p, 100 * p / total) for p in parts)))
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    sys.exit(main())
