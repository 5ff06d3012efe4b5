#!/usr/bin/env python3
"""The issue's speed targets, each met or not, from the CSV files of one
bench/run.sh:

    python3 bench/targets.py OUT_DIR        (markdown on stdout)

engine_overhead.csv, scaling.csv, strategies.csv, paired.csv (the VTK-only
target is judged by sections_extra.py). The two strategy targets are judged
from paired.csv (equal-ray paired runs with a 95% interval) when it exists;
the curves of strategies.csv are shown beside them. Standard library only; a missing file gives a
line saying so.
"""
import csv
import math
import os
import sys

MIXED = ("wall_clutter", "flat_wall_vs_clutter", "room_opening", "open_scene")


def rows(out, name):
    path = os.path.join(out, name)
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return list(csv.DictReader(f))


def write_rows(path, rows):
    """rows (dicts with the same keys) as a CSV file, the keys as header."""
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def verdict(ok):
    return "met" if ok else "**not met**"


def interp_time(curve, err):
    """Seconds the (seconds, rmse) curve needs to reach `err`, log-log
    between the points around it; None outside the curve."""
    pts = sorted(curve)
    for (t0, e0), (t1, e1) in zip(pts, pts[1:]):
        if e0 >= err >= e1 and e0 > e1:
            a = (math.log(err) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return math.exp(math.log(t0) + a * (math.log(t1) - math.log(t0)))
    return None


def closed_scene(scene):
    return scene.startswith("furnace") or scene.startswith("cornell")


def judge(high, low, limit):
    """met when the whole 95% interval is at or below limit, not met when it
    is all above, otherwise unresolved (more seed pairs needed)."""
    if high <= limit:
        return "met"
    if low > limit:
        return "**not met**"
    return "**not resolved** (the 95% interval contains the limit)"


def judge_paired(paired):
    """The two strategy targets from paired.csv: time to equal error of the
    strategy over Uniform's, with its bootstrap 95% interval."""
    auto = [r for r in paired if r["strategy"] == "Auto" and closed_scene(r["scene"])]
    if auto:
        worst = max(auto, key=lambda r: float(r["high95"]))
        print("- Auto never more than 10%% slower than Uniform to any error level on the furnace and "
              "the Cornell box: %s; worst: Auto needs %.3f [95%%: %.3f, %.3f] of Uniform's time to "
              "equal error (%s, %s rays, Uniform's RMSE %.4f; at most 1.10 wanted), over %d paired "
              "points (%s seed pairs at the worst)." % (
                  judge(max(float(r["high95"]) for r in auto), max(float(r["low95"]) for r in auto), 1.10),
                  float(worst["time_to_error_ratio"]), float(worst["low95"]), float(worst["high95"]),
                  worst["scene"], worst["rays"], float(worst["uniform_rmse"]), len(auto), worst["seeds"]))
    mixed = [r for r in paired if r["scene"] in MIXED]
    if mixed:
        best = {}
        for r in mixed:
            if r["scene"] not in best or float(r["time_to_error_ratio"]) < float(best[r["scene"]]["time_to_error_ratio"]):
                best[r["scene"]] = r
        # 2x sooner: time to equal error at most 0.5 on every mixed scene.
        verdicts = [judge(float(r["high95"]), float(r["low95"]), 0.5) for r in best.values()]
        overall = ("met" if all(v == "met" for v in verdicts)
                   else "**not met**" if any(v == "**not met**" for v in verdicts)
                   else "**not resolved**")
        print("- On the mixed-complexity scenes the best hemisphere strategy reaches 2%% RMSE at least "
              "2x sooner than Uniform (paired, near 2%% RMSE): %s; best speed-ups %s." % (
                  overall, ", ".join("%s %.2fx [95%%: %.2f, %.2f] (%s, Uniform's RMSE %.4f)" % (
                      s, 1 / float(r["time_to_error_ratio"]), 1 / float(r["high95"]),
                      1 / float(r["low95"]), r["strategy"], float(r["uniform_rmse"]))
                      for s, r in best.items())))


def main(out):
    print("## Targets")
    print()
    eo = rows(out, "engine_overhead.csv")
    if eo:
        worst = max(eo, key=lambda r: float(r["overhead_ratio"]))
        share = 1.0 / float(worst["overhead_ratio"])
        print("- End-to-end throughput at least 85%% of the raw Embree loop: %s; worst %.0f%% (%s, %s "
              "thread%s)." % (verdict(share >= 0.85), 100 * share, worst["scene"], worst["threads"],
                              "" if worst["threads"] == "1" else "s"))
        speedups = []
        for scene in dict.fromkeys(r["scene"] for r in eo):
            one = next(r for r in eo if r["scene"] == scene and r["threads"] == "1")
            two = next(r for r in eo if r["scene"] == scene and r["threads"] == "2")
            speedups.append((float(two["engine_mrays_s"]) / float(one["engine_mrays_s"]),
                             float(two["raw_embree_mrays_s"]) / float(one["raw_embree_mrays_s"]), scene))
        e, raw, scene = min(speedups)
        print("- 2 threads at least 1.8x one thread: %s; engine %.2fx at worst (%s), where raw Embree "
              "gets %.2fx on the same machine in the same run (the ceiling the machine allows)."
              % (verdict(e >= 1.8), e, scene, raw))
    else:
        print("- (no engine_overhead.csv)")
    st = rows(out, "strategies.csv")
    paired = rows(out, "paired.csv") or []
    if paired:
        judge_paired(paired)
    if st:
        best = {}
        for scene in MIXED:
            srows = [r for r in st if r["scene"] == scene]
            if not srows:
                continue
            curves = {}
            for r in srows:
                curves.setdefault(r["strategy"], []).append((float(r["seconds"]), float(r["rmse"])))
            tu = interp_time(curves["Uniform"], 0.02)
            for label, c in curves.items():
                tm = interp_time(c, 0.02)
                if label != "Uniform" and tu and tm and tu / tm > best.get(scene, ("", 0.0))[1]:
                    best[scene] = (label, tu / tm)
        if best:
            worst = min(best.items(), key=lambda x: x[1][1])
            print("- (From the curves of strategies.csv.) On the mixed-complexity scenes the best hemisphere strategy reaches 2%% RMSE at least "
                  "2x sooner than Uniform: %s; best speed-ups %s." % (
                      verdict(worst[1][1] >= 2.0),
                      ", ".join("%s %.2fx (%s)" % (s, r, l) for s, (l, r) in best.items())))
        else:
            print("- Mixed scenes: no strategy's budgets bracket 2% RMSE together with Uniform's.")
        ratios = []
        for scene in dict.fromkeys(r["scene"] for r in st):
            if not closed_scene(scene):
                continue
            uni = [(float(r["seconds"]), float(r["rmse"])) for r in st
                   if r["scene"] == scene and r["strategy"] == "Uniform"]
            for r in st:
                if r["scene"] == scene and r["strategy"] == "Auto":
                    tu = interp_time(uni, float(r["rmse"]))
                    if tu:
                        ratios.append((tu / float(r["seconds"]), scene, r["rays"]))
        if ratios and not paired:
            w = min(ratios)
            print("- Auto never more than 10%% slower than Uniform to any error level on the furnace and "
                  "the Cornell box: %s; worst: Uniform reaches Auto's error in %.2f of Auto's time "
                  "(%s, %s rays; at least 0.91 wanted), over %d points inside Uniform's curve."
                  % (verdict(w[0] >= 0.91), w[0], w[1], w[2], len(ratios)))
    else:
        print("- (no strategies.csv)")
    sc = rows(out, "scaling.csv")
    if sc:
        uni = sorted((int(r["patches"]), float(r["bytes_per_patch"])) for r in sc if r["strategy"] == "Uniform")
        if len(uni) >= 2:
            (p0, b0), (p1, b1) = uni[-2], uni[-1]
            print("- Memory linear in patches: %s; Uniform %.0f then %.0f bytes per patch at %d and %d "
                  "patches (a fixed cost spread over few patches explains larger figures at small sizes)."
                  % (verdict(b1 <= 1.2 * b0), b0, b1, p0, p1))
    print()


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "results"))
