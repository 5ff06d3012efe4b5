"""A batch sweep over the sampling strategies on one scene, one CSV row each.

    PYTHONPATH=build/python pvpython python/examples/strategy_sweep.py --rays 500000 --csv out/sweep.csv
    PYTHONPATH=build/python pvpython python/examples/strategy_sweep.py --scene room.vtp --materials room.json

Columns: strategy, rays, seed, patches, iterations, seconds, transport and
subdivision rays, unshot fraction, energy balance error, and the mean
relative standard error of Radiosity (area-weighted, from the batch spread:
lower is better for the same rays), and the filter's warnings (e.g. when
the subdivision used the whole ray budget).
"""
import argparse
import csv
import os

import numpy as np

import hemirad
from hemirad import pipeline
from hemirad.options import OPTIONS
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkFiltersVerdict import vtkCellSizeFilter

p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
p.add_argument("--scene", help="mesh file (default: the Cornell box, resolution 4)")
p.add_argument("--materials", help="JSON material file for --scene")
p.add_argument("--rays", type=OPTIONS["rays"].word_type(), default=500000,
               help="rays per solve, also as 5e5 or 500k (default 500k)")
p.add_argument("--seed", type=OPTIONS["seed"].word_type(), default=0, help="random seed (default 0)")
p.add_argument("--strategies", default=",".join(pipeline.STRATEGIES),
               help="comma-separated strategies (default: all)")
p.add_argument("--csv", default="out/strategy_sweep.csv", help="output CSV (default out/strategy_sweep.csv)")
args = p.parse_args()

if args.scene:
    mesh = pipeline.read_surface(args.scene)
else:
    box = hemirad.vtkCornellBoxSource()
    box.SetResolution(4)
    box.Update()
    mesh = box.GetOutput()
sizes = vtkCellSizeFilter()
sizes.SetInputData(mesh)
sizes.ComputeAreaOn()
sizes.Update()
area = vtk_to_numpy(sizes.GetOutput().GetCellData().GetArray("Area"))

columns = ["strategy", "rays", "seed", "patches", "iterations", "seconds", "transport_rays",
           "subdivision_rays", "unshot_fraction", "energy_balance_error", "mean_relative_std_error",
           "warnings"]
os.makedirs(os.path.dirname(os.path.abspath(args.csv)), exist_ok=True)
with open(args.csv, "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(columns)
    for strategy in args.strategies.split(","):
        sol = hemirad.solve(mesh, strategy=strategy, rays=args.rays, seed=args.seed,
                            materials=args.materials)
        out, s = sol
        b = vtk_to_numpy(out.GetCellData().GetArray("Radiosity")).sum(axis=1)
        e = vtk_to_numpy(out.GetCellData().GetArray("RadiosityStdError")).sum(axis=1)
        lit = b > 0
        rel = float((area[lit] * e[lit] / b[lit]).sum() / area[lit].sum()) if lit.any() else 0.0
        row = [strategy, args.rays, args.seed, out.GetNumberOfCells(), s["Iterations"],
               "%.4f" % s["SolveSeconds"], s["TransportRays"], s["SubdivisionRays"],
               "%.3e" % (sum(s["UnshotPower"]) / max(sum(s["TotalEmittedPower"]), 1e-300)),
               "%.3e" % s["EnergyBalanceError"], "%.5f" % rel, " | ".join(sol.warnings)]
        w.writerow(row)
        print(", ".join(str(v) for v in row))
print("wrote " + args.csv)
