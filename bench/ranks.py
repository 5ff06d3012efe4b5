"""Scaling with MPI ranks on this machine: the Cornell box solved by
`mpiexec -n K pvbatch --symmetric pvbatch_main.py` with one thread per rank,
K = 1 and 2, the gathered .vtu read back for SolveSeconds (the solve alone,
without pvbatch's start-up) and compared with the K = 1 result.

    pvpython bench/ranks.py [--quick] [--out DIR]     -> DIR/ranks.csv, DIR/ranks.md

The solve time of a rank includes its share of the rays, the per-iteration
sums over the ranks and waiting for the slowest rank.
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

from targets import write_rows

HERE = os.path.dirname(os.path.abspath(__file__))
BUILD = os.environ.get("HEMIRAD_BUILD", os.path.join(HERE, "..", "build"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    from hemirad import pipeline
    from vtkmodules.util.numpy_support import vtk_to_numpy
    resolution, rays = (4, 400000) if args.quick else (16, 8000000)
    script = os.path.abspath(os.path.join(BUILD, "python", "hemirad", "pvbatch_main.py"))
    # pvpython is itself an MPI singleton: its Open MPI variables would confuse
    # the mpiexec of a child.
    env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}
    env["PYTHONPATH"] = os.path.abspath(os.path.join(BUILD, "python"))
    rows, first = [], None
    with tempfile.TemporaryDirectory() as tmp:
        for ranks in (1, 2):
            out = os.path.join(tmp, "r%d.vtu" % ranks)
            cmd = ["mpiexec", "--allow-run-as-root", "--oversubscribe", "-n", str(ranks), "pvbatch",
                   "--symmetric", script, "--resolution", str(resolution), "--rays", str(rays),
                   "--threads", "1", "--strategy", "Uniform", "--seed", "3", "--no-png", "-o", out]
            p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               universal_newlines=True, timeout=1800)
            if p.returncode != 0:
                print(p.stdout)
                raise SystemExit("%s exited %d" % (" ".join(cmd), p.returncode))
            res = pipeline.read_surface(out)
            seconds = pipeline.field_value(res, "SolveSeconds")
            B = vtk_to_numpy(res.GetCellData().GetArray("Radiosity"))
            if first is None:
                first = (seconds, B)
            diff = float(np.max(np.abs(B - first[1]) / np.maximum(np.abs(first[1]), 1e-300)))
            rows.append(dict(ranks=ranks, threads_per_rank=1, patches=B.shape[0], rays=rays,
                             solve_seconds=seconds, speedup=first[0] / seconds,
                             max_relative_difference=diff))
            print("  ranks %s" % rows[-1], flush=True)
    write_rows(os.path.join(args.out, "ranks.csv"), rows)
    lines = ["Cornell box, resolution %d (%d patches), %g rays, Uniform, one thread per rank "
             "(`pvpython bench/ranks.py`): solve time of the gathered result and its largest "
             "relative difference from the 1-rank run." % (resolution, rows[0]["patches"], rays), "",
             "| ranks | solve s | speed-up | max relative difference |", "|---|---|---|---|"]
    for r in rows:
        lines.append("| %d | %.2f | %.2f | %.1e |" % (r["ranks"], r["solve_seconds"], r["speedup"],
                                                   r["max_relative_difference"]))
    with open(os.path.join(args.out, "ranks.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())
