"""The Cornell box with hemirad.solve: solve, write a VTU, optionally render a PNG.

    PYTHONPATH=build/python pvpython python/examples/cornell_box.py --rays 2000000 --out out/
    (add --render; without a display: xvfb-run -a pvpython ...)
"""
import argparse
import os
import sys

import hemirad
from hemirad import pipeline, render
from hemirad.options import OPTIONS

p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
p.add_argument("--rays", type=OPTIONS["rays"].word_type(), default=2000000,
               help="rays, also as 2e6, 2M or 500k (default 2M)")
p.add_argument("--resolution", type=int, default=8, help="patches per face edge (default 8)")
p.add_argument("--strategy", default="Uniform", help="sampling strategy (default Uniform)")
p.add_argument("--seed", type=OPTIONS["seed"].word_type(), default=0, help="random seed (default 0)")
p.add_argument("--out", default="out", help="output directory (default out)")
p.add_argument("--render", action="store_true", help="also write cornell_box.png (needs a display)")
args = p.parse_args()
if args.render:  # before the solve: without a display VTK would abort (SIGABRT)
    try:
        render.check_display(os.path.join(args.out, "cornell_box.png"))
    except pipeline.PipelineError as e:
        sys.exit("error: %s" % e)

box = hemirad.vtkCornellBoxSource()
box.SetResolution(args.resolution)
box.Update()

out, stats = hemirad.solve(box.GetOutput(), strategy=args.strategy, rays=args.rays,
                           seed=args.seed)
vtu = os.path.join(args.out, "cornell_box.vtu")
pipeline.write_vtu(out, vtu)
print("wrote " + vtu)
if args.render:
    png = os.path.join(args.out, "cornell_box.png")
    try:
        pipeline.render_png(out, png, camera=pipeline.CORNELL_CAMERA)
    except pipeline.PipelineError as e:  # no display, or the PNG cannot be written
        sys.exit("error: %s" % e)
    print("wrote " + png)
# Every field-data value is in stats.
unshot = sum(stats["UnshotPower"]) / sum(stats["TotalEmittedPower"])
print("%d patches, %d iterations, %.2f s, unshot %.1e of emitted, energy balance error %.1e"
      % (out.GetNumberOfCells(), stats["Iterations"], stats["SolveSeconds"], unshot,
         stats["EnergyBalanceError"]))
