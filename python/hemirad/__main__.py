"""Command line: pvpython -m hemirad [SCENE] [-o OUT.vtu] [options]."""
import argparse
import sys

from . import pipeline


def parser():
    p = argparse.ArgumentParser(
        prog="hemirad",
        description="Monte Carlo radiosity of a polygonal mesh. Without SCENE, solves the "
                    "Cornell box and writes out/cornell_box.vtu and out/cornell_box.png.")
    p.add_argument("scene", nargs="?",
                   help="mesh file: .vtp .vtu .vtk .stl .ply .obj (non-polygonal data: its surface)")
    p.add_argument("-o", "--output", help="result VTU (default out/<scene name>.vtu)")
    p.add_argument("--png", help="also render the result to this PNG (needs a display: "
                                 "./run.sh uses xvfb-run); default for the Cornell box: "
                                 "out/cornell_box.png")
    p.add_argument("--no-png", action="store_true", help="do not render the Cornell box PNG")
    p.add_argument("--exposure", type=float, default=None,
                   help="PNG brightness: colour = radiosity (W/m^2) x exposure before sRGB "
                        "encoding (default: automatic)")
    p.add_argument("--rays", type=int, default=1000000,
                   help="total transport rays of the solve (default 1000000); error ~ 1/sqrt(rays)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--threshold", type=float, default=1e-3,
                   help="stop when unshot power / emitted power falls below this (default 1e-3)")
    p.add_argument("--max-iterations", type=int, default=1000,
                   help="upper bound on shooting iterations per batch (default 1000)")
    p.add_argument("--batches", type=int, default=8,
                   help="independent solves for the standard error, 2..64 (default 8)")
    p.add_argument("--threads", type=int, default=0, help="threads, 0 = all cores (default 0)")
    p.add_argument("--two-sided", action="store_true",
                   help="treat every polygon as a thin two-sided sheet (default one-sided)")
    p.add_argument("--reflectance-array", default="Reflectance",
                   help="cell array with the reflectance, 1 or 3 components (default Reflectance)")
    p.add_argument("--emission-array", default="Emission",
                   help="cell array with the emitted exitance in W/m^2 (default Emission)")
    p.add_argument("--surface-array", default="SurfaceId",
                   help="integer cell array of surface ids (default SurfaceId)")
    p.add_argument("--default-reflectance", type=float, default=0.5,
                   help="reflectance where the input has no reflectance array (default 0.5)")
    p.add_argument("--resolution", type=int, default=8,
                   help="Cornell box only: subdivisions per face edge (default 8)")
    return p


def main(argv=None):
    args = parser().parse_args(argv)
    if args.output is None:
        import os
        name = os.path.splitext(os.path.basename(args.scene))[0] if args.scene else "cornell_box"
        args.output = os.path.join("out", name + ".vtu")
    if args.scene is None and args.png is None and not args.no_png:
        args.png = "out/cornell_box.png"
    try:
        return pipeline.run(args)
    except pipeline.PipelineError as e:
        print("error: %s" % e, file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
