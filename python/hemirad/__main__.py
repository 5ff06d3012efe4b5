"""Command line: pvpython -m hemirad [SCENE] [-o OUT.vtu] [options]."""
import argparse
import sys

from . import pipeline


def _ids(text):
    try:
        ids = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError("'%s' is not a comma-separated list of cell ids" % text)
    if any(v < 0 for v in ids):
        raise argparse.ArgumentTypeError("cell ids are >= 0 (got '%s')" % text)
    return ids


def parser():
    p = argparse.ArgumentParser(
        prog="hemirad",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Monte Carlo radiosity of a polygonal mesh. Without SCENE, solves the "
                    "Cornell box and writes out/cornell_box.vtu and out/cornell_box.png.",
        epilog="Units: lengths are the mesh's; with metres, Emission, Radiosity and Irradiance "
               "are W/m^2 and powers W.\nExamples:\n"
               "  ./run.sh                                          Cornell box -> out/\n"
               "  ./run.sh room.obj --materials room.json -o out/room.vtu --render out/room.png\n"
               "  ./run.sh --strategy VisibleSurface --glyphs out/hemispheres.vtu --render-glyphs")
    g = p.add_argument_group("input and output")
    g.add_argument("scene", nargs="?",
                   help="mesh file: .vtp .vtu .vtk .stl .ply .obj, or a multiblock .vtm / "
                        "partitioned collection .vtpc (one surface per block); non-polygonal "
                        "data: its outer surface (default: the Cornell box)")
    g.add_argument("-o", "--output",
                   help="result .vtu (default out/<scene name>.vtu); in a parallel run (pvbatch "
                        "--symmetric pvbatch_main.py) gathered on process 0, or .pvtu: one "
                        "piece per process")
    g.add_argument("--materials", metavar="FILE.json",
                   help="JSON material file: surface names or ids -> reflectance and emission "
                        "(W/m^2), e.g. {\"floor\": {\"reflectance\": 0.7}, \"lamp\": "
                        "{\"emission\": [50, 40, 30]}} (default: none; see README)")
    g.add_argument("--prepare", metavar="FILE.vtp",
                   help="write the input mesh with its SurfaceId, SurfaceNames and (after "
                        "--materials) Reflectance and Emission arrays to this .vtp and stop "
                        "without solving: open it in ParaView and apply Hemisphere Radiosity "
                        "(default: none)")
    g.add_argument("--render", "--png", dest="render", metavar="PNG",
                   help="render the result to this PNG, unlit, tone-mapped radiosity (needs a "
                        "display: ./run.sh uses xvfb-run) (default: out/cornell_box.png for the "
                        "Cornell box, none otherwise)")
    g.add_argument("--no-render", "--no-png", dest="no_render", action="store_true",
                   help="do not render the Cornell box PNG (default: render it)")
    g.add_argument("--render-size", type=int, default=800, metavar="PIXELS",
                   help="width and height of the --render PNG in pixels (default 800)")
    g.add_argument("--exposure", type=float, default=0.0,
                   help="brightness of RadiosityColor (and so of the PNG) in stops: colour = "
                        "radiosity x 2^exposure / white point, sRGB-encoded; +1 is twice as "
                        "bright, -30..30 (default 0)")
    g.add_argument("--white-point", type=float, default=0.0,
                   help="radiosity (luminance, W/m^2) shown as white; 0: the 90th percentile of "
                        "the non-emitting patches (default 0)")
    g.add_argument("--no-white-balance", dest="white_balance", action="store_false",
                   help="keep the light's colour instead of dividing colours by the emitters' "
                        "mean colour (default: white balance on)")
    g.add_argument("--glyphs", metavar="FILE.vtu",
                   help="write the hemisphere glyphs (the Hemispheres port: leaves coloured "
                        "by Density) to this .vtu (default: none; empty for Uniform)")
    g.add_argument("--render-glyphs", action="store_true",
                   help="draw the hemisphere glyphs in the --render PNG (default off)")
    g.add_argument("--glyph-patches", type=_ids, default=None, metavar="ID,ID,...",
                   help="cell ids whose hemispheres are drawn (default: the --glyph-count "
                        "patches with the most leaves)")
    g.add_argument("--glyph-count", type=int, default=4,
                   help="number of hemispheres drawn without --glyph-patches (default 4)")
    g.add_argument("--glyph-scale", type=float, default=0.5,
                   help="glyph radius in units of sqrt(patch area) (default 0.5)")
    g.add_argument("--plot", metavar="PNG",
                   help="plot unshot power and the estimated error against iterations and "
                        "time, from the result's ConvergenceHistory and BatchHistory field data "
                        "(default: none)")
    s = p.add_argument_group("sampling")
    s.add_argument("--strategy", default="Auto", choices=list(pipeline.STRATEGIES),
                   help="how rays are spread over each patch's hemisphere; Auto chooses "
                        "Uniform or VisibleSurface per patch (default Auto)")
    s.add_argument("--subdivision", default="Adaptive", choices=["Regular", "Adaptive"],
                   help="hemisphere subdivision of the non-uniform strategies (default Adaptive)")
    s.add_argument("--allocation", default="Projected", choices=["Projected", "PerLeaf"],
                   help="ray shares of the spherical triangles: Projected (times each one's mean "
                        "cosine) or PerLeaf (the paper's rule as written) (default Projected)")
    s.add_argument("--max-level", type=int, default=3,
                   help="deepest hemisphere subdivision level, 0..8 (default 3)")
    s.add_argument("--uniform-fraction", type=float, default=0.2,
                   help="fraction of rays spread as cosine sampling would, 0..1 (default 0.2)")
    s.add_argument("--density-threshold", type=float, default=1.0,
                   help="LocalDensity/GlobalDensity with Adaptive: split a spherical triangle "
                        "whose density (patches per triangle) is above this (default 1)")
    v = p.add_argument_group("solver")
    v.add_argument("--rays", type=int, default=1000000,
                   help="total rays of the solve, transport and subdivision (default 1000000); "
                        "error ~ 1/sqrt(rays)")
    v.add_argument("--seed", type=int, default=0,
                   help="random seed; a seed gives bitwise the same result on any thread count "
                        "(default 0)")
    v.add_argument("--threshold", type=float, default=1e-3,
                   help="stop when unshot power / emitted power falls below this, [0, 1) "
                        "(default 0.001)")
    v.add_argument("--max-iterations", type=int, default=1000,
                   help="upper bound on shooting iterations per batch (default 1000)")
    v.add_argument("--batches", type=int, default=8,
                   help="independent solves for the standard error, 2..64 (default 8)")
    v.add_argument("--threads", type=int, default=0,
                   help="threads, 0 = all cores; never changes the result (default 0)")
    m = p.add_argument_group("materials and arrays")
    m.add_argument("--two-sided", action="store_true",
                   help="treat every polygon as a thin two-sided sheet (default one-sided)")
    m.add_argument("--reflectance-array", default="Reflectance",
                   help="cell array with the reflectance, 1 or 3 components, each in [0, 1) "
                        "(default Reflectance)")
    m.add_argument("--emission-array", default="Emission",
                   help="cell array with the emitted exitance in W/m^2, 1 or 3 components "
                        "(default Emission)")
    m.add_argument("--surface-array", default="SurfaceId",
                   help="integer cell array of surface ids (default SurfaceId)")
    m.add_argument("--default-reflectance", type=float, default=0.5,
                   help="reflectance, [0, 1), where the input has no reflectance array "
                        "and the material file sets none (default 0.5)")
    m.add_argument("--resolution", type=int, default=8,
                   help="Cornell box only: patches per face edge, 1..1024 (default 8)")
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
    ("exposure", lambda v: -30 <= v <= 30, "a number of stops in [-30, 30]"),
    ("white_point", lambda v: 0 <= v <= 1e300, "a number >= 0 (0: automatic)"),
    ("render_size", lambda v: 16 <= v <= 8192, "an integer in [16, 8192]"),
    ("density_threshold", lambda v: 0 <= v <= 1e9, "a number in [0, 1e9]"),
    ("glyph_count", lambda v: 0 <= v <= 100000, "an integer in [0, 100000]"),
    ("glyph_scale", lambda v: 0 <= v <= 1e6, "a number in [0, 1e6]"),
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
    if args.scene is None and args.render is None and not args.no_render:
        args.render = "out/cornell_box.png"
    if args.render_glyphs and not args.render:
        p.error("--render-glyphs draws into the --render PNG: give --render PNG")
    for name, ext in (("glyphs", ".vtu"), ("prepare", ".vtp")):
        value = getattr(args, name)
        if value and not value.lower().endswith(ext):
            p.error("--%s is '%s'; it must be a %s file" % (name, value, ext))
    try:
        return pipeline.run(args)
    except pipeline.PipelineError as e:
        print("error: %s" % e, file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
