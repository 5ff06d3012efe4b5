#!/usr/bin/env python3
"""Markdown sections of RESULTS.md for the VTK-only baseline, the
micro-kernels and the geometry checks' cost, from the files bench/run.sh
wrote:

    python3 bench/sections_extra.py OUT_DIR        (markdown on stdout)

OUT_DIR/vtk_baseline.csv    (hemirad_bench_vtk_baseline)
OUT_DIR/micro_kernels.json  (hemirad_bench_micro_kernels --benchmark_out_format=json)
OUT_DIR/geometry_checks.csv (hemirad_bench_geometry_checks)

A missing file gives a line saying so, not an error, so that the other
sections of RESULTS.md are still written. Standard library only.
"""
import csv
import json
import os
import sys

TARGET = 50.0  # issue 4: at least 50x the throughput of the VTK-only baseline


def vtk_baseline(path):
    print("## HemiRad against a VTK-only ray caster")
    print()
    if not os.path.exists(path):
        print(f"(no {os.path.basename(path)}: hemirad_bench_vtk_baseline did not run)")
        print()
        return
    with open(path) as f:
        rows = list(csv.DictReader(f))
    print("What a VTK user would write without HemiRad (`hemirad_bench_vtk_baseline`): the same")
    print("stochastic Jacobi shooting (Uniform: uniform points, cosine directions, the engine's")
    print("rays per iteration) with first hits from a VTK locator's `IntersectWithLine`,")
    print("**single-threaded**, against the engine (Uniform, default settings) at 1 and 2 threads on")
    print("the same triangles and the same transport rays. Ratio = engine / VTK rays per second.")
    print("RMSE: area-weighted relative RMSE against the furnace's B = E / (1 - rho), both at the")
    print("same rays (they should agree within noise); missed: rays the locator found no hit for")
    print("(must be 0 in the closed furnace; the Cornell box is open at the front).")
    print()
    print("| scene | triangles | locator | rays | VTK Mrays/s | engine 1t | engine 2t "
          "| ratio 1t | ratio 2t | missed | RMSE VTK | RMSE engine |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['scene']} | {r['triangles']} | {r['locator']} | {r['rays']} "
              f"| {float(r['baseline_mrays_s']):.3f} | {r['engine_1t_mrays_s']} "
              f"| {r['engine_2t_mrays_s']} | {r['ratio_1t']} | {r['ratio_2t']} "
              f"| {float(r['missed_fraction']):.1%} | {r['baseline_rmse'] or '-'} "
              f"| {r['engine_rmse'] or '-'} |")
    print()
    # The target, over the locators that find every hit, both ways: the
    # engine's default (all cores, 2 here) against the serial VTK loop a user
    # would write, and 1 thread against 1 thread.
    correct = [r for r in rows if r["locator"] != "vtkModifiedBSPTree"]
    for col, what in (("ratio_2t", "the engine at 2 threads against the serial VTK loop"),
                      ("ratio_1t", "1 thread against 1 thread")):
        if not correct:
            break
        worst = min(correct, key=lambda r: float(r[col]))
        ratio = float(worst[col])
        verdict = "met" if ratio >= TARGET else "**not met**"
        print(f"- Target (at least {TARGET:.0f}x the VTK-only baseline), {what}: {verdict};"
              f" the smallest ratio is {ratio:.0f}x ({worst['locator']}, {worst['scene']},"
              f" {worst['triangles']} triangles, {worst['rays']} rays).")
    print()
    print("vtkModifiedBSPTree (this VTK, 9.2.20230111 in ParaView 5.11) misses about 10% of the")
    print("first hits in the closed furnace and crashes inside `IntersectWithLine` from 384")
    print("triangles on, so it runs on the smallest scene only and is left out of the verdict;")
    print("vtkOBBTree (0.4 ms a ray at 3k triangles) runs up to 1000 triangles.")
    print()


def fmt_time(ns):
    if ns >= 1e6:
        return f"{ns / 1e6:.2f} ms"
    if ns >= 1e3:
        return f"{ns / 1e3:.1f} µs"
    return f"{ns:.1f} ns"


UNIT_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
SKIP = {"name", "family_index", "per_family_instance_index", "run_name", "run_type", "repetitions",
        "repetition_index", "threads", "iterations", "real_time", "cpu_time", "time_unit", "label",
        "items_per_second", "bytes_per_second", "aggregate_name", "aggregate_unit"}


def micro_kernels(path):
    print("## Micro-kernels (Google Benchmark)")
    print()
    if not os.path.exists(path):
        print(f"(no {os.path.basename(path)}: hemirad_bench_micro_kernels did not run)")
        print()
        return
    with open(path) as f:
        data = json.load(f)
    ctx = data.get("context", {})
    print("`hemirad_bench_micro_kernels` (bench/micro_kernels.cpp): CPU time per call, one thread.")
    print("Leaves: large = a level-0 quarter, horizon = the level-3 leaf with the lowest largest")
    print("cosine (thin, along the horizon), small = a level-5 leaf at the pole. Hemisphere")
    print("builds and HemisphereSampler: one floor patch of a Cornell-like room (16 x 16 patches a")
    print("wall, two boxes), MaxLevel 3. Load average during the run: "
          f"{', '.join(f'{x:.1f}' for x in ctx.get('load_avg', []))}"
          f"{'; the Debian library is a debug build, which adds a little to every call' if ctx.get('library_build_type') == 'debug' else ''}.")
    print()
    print("| kernel | case | CPU time / call | items/s | counters |")
    print("|---|---|---|---|---|")
    for b in data.get("benchmarks", []):
        if b.get("run_type") == "aggregate":
            continue
        ns = b["cpu_time"] * UNIT_NS.get(b.get("time_unit", "ns"), 1.0)
        items = b.get("items_per_second")
        counters = ", ".join(
            f"{k} {v:.3g}" for k, v in b.items() if k not in SKIP and isinstance(v, (int, float)))
        name = b["name"].replace("BM_", "")
        print(f"| {name} | {b.get('label', '')} | {fmt_time(ns)} "
              f"| {f'{items / 1e6:.1f} M' if items else ''} | {counters} |")
    print()


def geometry_checks(path):
    print("## The geometry checks' cost (issue 15)")
    print()
    if not os.path.exists(path):
        print(f"(no {os.path.basename(path)}: hemirad_bench_geometry_checks did not run)")
        print()
        return
    with open(path) as f:
        rows = list(csv.DictReader(f))
    print("What the suspicious-geometry warnings (README, Inputs) cost, as a share of the solve")
    print("that makes them, both timed in one process (`hemirad_bench_geometry_checks`,")
    print("bench/geometry_checks.cpp; rerun: `build/bin/hemirad_bench_geometry_checks 1e5,1e6 3 >")
    print("bench/results/geometry_checks.csv`, then `python3 bench/sections_extra.py bench/results`).")
    print("Default settings, Uniform; rays: the budget (`Rays`); solve s: the solve's own time, the")
    print("median of 3 solves. *checks*: the call the solve makes at its end")
    print("(`detail::geometryWarnings`: the tallies' verdicts and, when more than half of the")
    print("emitted power escaped, 16 back-side probe rays from each of at most 256 patches and at")
    print("most 1% of the solve's transport rays, 16 patches at least; serial), timed on its own")
    print("right after each solve with its energy totals; the warnings it gives are checked to be")
    print("the solve's. *tally*: what the checks keep during the solve, the per-ray sum of the")
    print("weights that met a front face and the per-batch copies of the two per-patch sums, run")
    print("over records of real rays of the scene as the estimate step walks them (in cache, as in")
    print("the solve, and streamed from memory: they agree within noise, the loop is bound by its")
    print("chain of additions, not by memory); with ControlVariate on (the default)")
    print("the per-ray sum is the control variate's own and predates the checks, so this is their")
    print("cost only with ControlVariate off. Scenes: the closed furnace (nothing escapes: no")
    print("probe), the furnace turned inside out (everything escapes: probes and its warnings) and")
    print("a lit ground open to the sky (most light escapes: probes, no warning). The inside-out")
    print("furnace's batches end after their first iteration (all the light escapes at once), so")
    print("its solve traces about half its budget in a few milliseconds: there the probes are the")
    print("largest share (before the 1% cap, 4096 probe rays took 10% of its 1e5-ray solve). The")
    print("probes trace on the solve's threads (before 2026-12-24 they were serial, and their")
    print("share grew with the cores); the tally is serial.")
    print()
    print("| scene | triangles | patches | threads | rays | transport rays | solve s | probes "
          "| warnings | checks ms | checks % | tally ms | tally % | tally % streamed |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['scene']} | {r['triangles']} | {r['patches']} | {r['threads']} | {r['rays']} "
              f"| {r['transport_rays']} | {r['solve_s']} | {r['probes']} | {r['warnings']} "
              f"| {r['checks_ms']} | {r['checks_share_pct']} | {r['tally_ms']} "
              f"| {r['tally_share_pct']} | {r['tally_cold_share_pct']} |")
    print()
    for rays in sorted({int(r["rays"]) for r in rows}):
        at = [r for r in rows if int(r["rays"]) == rays]
        checks = max(at, key=lambda r: float(r["checks_share_pct"]))
        tally = max(at, key=lambda r: float(r["tally_share_pct"]))
        cold = max(at, key=lambda r: float(r["tally_cold_share_pct"]))
        threads = checks["threads"] + (" thread" if checks["threads"] == "1" else " threads")
        print(f"- {rays:,} rays: the checks take at most {checks['checks_share_pct']}% of the solve"
              f" ({checks['scene']}, {threads}, {checks['checks_ms']} ms of {checks['solve_s']} s);"
              f" the tally at most {tally['tally_share_pct']}% ({tally['scene']}),"
              f" {cold['tally_cold_share_pct']}% streamed ({cold['scene']}).")
    print()


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: sections_extra.py OUT_DIR")
    out = sys.argv[1]
    vtk_baseline(os.path.join(out, "vtk_baseline.csv"))
    micro_kernels(os.path.join(out, "micro_kernels.json"))
    geometry_checks(os.path.join(out, "geometry_checks.csv"))


if __name__ == "__main__":
    main()
