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
    p.add_argument("-o", "--output",
                   help="result .vtu (default out/<scene name>.vtu); in a parallel run (pvbatch "
                        "--symmetric pvbatch_main.py) gathered on process 0, or .pvtu: one "
                        "piece per process")
    p.add_argument("--png", help="also render the result to this PNG (needs a display: "
                                 "./run.sh uses xvfb-run); default for the Cornell box: "
                                 "out/cornell_box.png")
    p.add_argument("--no-png", action="store_true", help="do not render the Cornell box PNG")
    p.add_argument("--exposure", type=float, default=None,
                   help="PNG brightness: colour = radiosity (W/m^2) x exposure before sRGB "
                        "encoding (default: automatic)")
    p.add_argument("--strategy", default="Uniform",
                   choices=["Uniform", "LocalDensity", "GlobalDensity", "GlobalDensityDynamic",
                            "VisibleSurface", "VisibleSurfaceNeighbours", "VisibleSurfaceDynamic",
                            "Auto"],
                   help="how rays are spread over each patch's hemisphere (default Uniform)")
    p.add_argument("--subdivision", default="Adaptive", choices=["Regular", "Adaptive"],
                   help="hemisphere subdivision of the non-uniform strategies (default Adaptive)")
    p.add_argument("--allocation", default="Projected", choices=["Projected", "PerLeaf"],
                   help="ray shares of the spherical triangles: Projected (times each one's mean "
                        "cosine) or PerLeaf (the paper's rule as written) (default Projected)")
    p.add_argument("--max-level", type=int, default=3,
                   help="deepest hemisphere subdivision level, 0..8 (default 3)")
    p.add_argument("--uniform-fraction", type=float, default=0.2,
                   help="fraction of rays spread as cosine sampling would, 0..1 (default 0.2)")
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


# (option, test, what is accepted): the filter would clamp silently.
CHECKS = [
    ("rays", lambda v: 1 <= v <= 2 ** 62, "an integer >= 1"),
    ("seed", lambda v: v >= 0, "an integer >= 0"),
    ("threshold", lambda v: 0 <= v < 1, "a number in [0, 1)"),
    ("max_iterations", lambda v: 1 <= v <= 16777215, "an integer in [1, 16777215]"),
    ("batches", lambda v: 2 <= v <= 64, "an integer in [2, 64]"),
    ("threads", lambda v: v >= 0, "an integer >= 0 (0: every core)"),
    ("default_reflectance", lambda v: 0 <= v < 1, "a number in [0, 1)"),
    ("resolution", lambda v: 1 <= v <= 1024, "an integer in [1, 1024]"),
    ("max_level", lambda v: 0 <= v <= 8, "an integer in [0, 8]"),
    ("uniform_fraction", lambda v: 0 <= v <= 1, "a number in [0, 1]"),
    ("exposure", lambda v: v is None or v > 0, "a number > 0"),
]


def main(argv=None):
    p = parser()
    args = p.parse_args(argv)
    for name, ok, accepted in CHECKS:
        value = getattr(args, name)
        if not ok(value):
            p.error("--%s is %s; it must be %s" % (name.replace("_", "-"), value, accepted))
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
