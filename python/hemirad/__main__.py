"""Command line: pvpython -m hemirad [SCENE] [-o OUT.vtu] [options].

Every setting of the engine's table (hemirad.options.SETTINGS) is a flag:
"--" + its keyword with '-' for '_' (--max-level), its help the table's doc
with its unit, range and default; a boolean that is on by default is turned
off with --no-<flag>. The other flags (input, output, pictures) are the
command line's own. run() is the pipeline for the parsed arguments.
"""
import argparse
import os
import re
import signal
import stat
import sys
import time
import warnings

from . import materials, options, pipeline
from .errors import HemiRadWarning, PipelineError
from .options import Option, OptionError
from .parallel import (any_process, gather_result, gather_table, local_rank, parallel_context,
                       patch_totals, piece_of, with_global_ids, write_pvtu)
from .readers import cornell_box, read_surface
from .render import CORNELL_CAMERA, check_display, plot_convergence, render_png

#: Older spellings of table flags, kept working.
ALIASES = {"glyph_patch_ids": ["--glyph-patches"]}

#: The command line's own numeric options, checked as the table's are.
CLI_OPTIONS = [
    Option("resolution", "integer", 8, "Cornell box only: patches per face edge",
           minimum=1, maximum=1024),
    Option("render_size", "integer", 800, "width and height of the --render PNG in pixels",
           minimum=16, maximum=8192),
]
_CLI = {o.keyword: o for o in CLI_OPTIONS}

EXAMPLES = """Units: lengths are the mesh's; with metres, Emission, Radiosity and Irradiance \
are W/m^2 and powers W.
Examples:
  ./run.sh                                          Cornell box -> out/
  ./run.sh room.obj --materials room.json -o out/room.vtu --render out/room.png
  ./run.sh --strategy VisibleSurface --glyphs out/hemispheres.vtu --render-glyphs
  ./run.sh --rays 1e7 --memory-limit 2048           counts as 1e7, 2M or 500k; MiB of memory
  ./run.sh box.vtp --view-factors out/F.mtx         view factors alone (Matrix Market)
  ./run.sh box.vtp --materials temps.json -o out/box.vtu   grey body: NetRadiativeFlux"""


# --- The parser -----------------------------------------------------------

def _escape(text):
    return text.replace("%", "%%")


def _add_option(group, opt, flags=None):
    """A flag (or --no-flag) for an Option, its help from the Option."""
    flags = flags or [opt.flag] + ALIASES.get(opt.keyword, [])
    if opt.kind == "boolean" and opt.default:
        group.add_argument("--no-" + opt.flag[2:], dest=opt.keyword, action="store_false",
                           help=_escape("turns off: " + opt.help()))
    elif opt.kind == "boolean":
        group.add_argument(*flags, dest=opt.keyword, action="store_true",
                           help=_escape(opt.help()))
    else:
        metavar = {"choice": "NAME", "ids": "ID,ID,...", "text": "NAME"}.get(opt.kind)
        group.add_argument(*flags, dest=opt.keyword, type=opt.word_type(), metavar=metavar,
                           default=None if opt.kind == "ids" else opt.default,
                           help=_escape(opt.help()))


def _strategies_text():
    rows = ["  %-26s %s" % (s["name"], s["doc"]) for s in options.STRATEGY_TABLE]
    return "Strategies (--strategy):\n" + "\n".join(rows)


def parser():
    """The argument parser: the command line's own flags, then every setting
    of the engine's table in its group."""
    p = argparse.ArgumentParser(
        prog="hemirad", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Monte Carlo radiosity of a polygonal mesh. Without SCENE, solves the "
                    "Cornell box and writes out/cornell_box.vtu and out/cornell_box.png.",
        epilog=_strategies_text() + "\n\n" + EXAMPLES)
    io = p.add_argument_group("input and output")
    pictures = p.add_argument_group("pictures")
    groups = {}
    for opt in options.SETTINGS:
        if opt.group not in groups:
            groups[opt.group] = p.add_argument_group(opt.group.lower())
    _add_io(io)
    for opt in options.SETTINGS:
        _add_option(groups[opt.group], opt)
    _add_materials(groups["Materials"])
    _add_pictures(pictures, groups["Glyphs"])
    # argparse takes '-1e3' (a negative number with an exponent) for an
    # option, so '--exposure -1e3' was "expected one argument": its matcher
    # of negative numbers (private, the same in Python 3.8-3.13) gets one
    # that knows exponents. No option of ours looks like a number.
    if hasattr(p, "_negative_number_matcher"):
        p._negative_number_matcher = _NEGATIVE_NUMBER
    return p


_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


def _add_io(g):
    g.add_argument("scene", nargs="?",
                   help="mesh file: .vtp .vtu .vtk .stl .ply .obj, or a multiblock .vtm / "
                        "partitioned collection .vtpc (one surface per block); non-polygonal "
                        "data: its outer surface (default: the Cornell box)")
    g.add_argument("-o", "--output",
                   help="result file: .vtu (an unstructured grid) or .vtp (polydata), the "
                        "format its extension names (default out/<scene name>.vtu); in a "
                        "parallel run (pvbatch --symmetric pvbatch_main.py) gathered on "
                        "process 0, or .pvtu: one piece per process")
    _add_option(g, _CLI["resolution"])
    g.add_argument("--view-factors", metavar="FILE.mtx",
                   help="compute the view factors and write F_ij to this Matrix Market file "
                        "(1-based input cell ids; SciPy, MATLAB, Julia read it) and per row the "
                        "cell, area, row sum and its standard error, sky and back-face factors "
                        "to FILE.patches.csv; without -o, no radiosity solve (default: none)")
    g.add_argument("--prepare", metavar="FILE.vtp",
                   help="write the input mesh with its SurfaceId, SurfaceNames and (after "
                        "--materials) Reflectance and Emission arrays to this .vtp and stop "
                        "without solving: open it in ParaView and apply Hemisphere Radiosity "
                        "(default: none)")


def _add_materials(g):
    g.add_argument(
        "--materials", metavar="FILE.json",
        help="JSON material file: surface names or ids -> reflectance and emission "
             "(W/m^2), e.g. {\"floor\": {\"reflectance\": 0.7}, \"lamp\": "
             "{\"emission\": [50, 40, 30]}} (default: none; see README)")


def _add_pictures(g, glyphs_group):
    g.add_argument("--render", "--png", dest="render", metavar="PNG",
                   help="render the result's RadiosityColor to this PNG, unlit, byte for byte "
                        "(the filter's tone map: --exposure, --white-point, "
                        "--no-white-balance); needs a display: ./run.sh uses xvfb-run "
                        "(default: out/cornell_box.png for the Cornell box, none otherwise)")
    g.add_argument("--no-render", "--no-png", dest="no_render", action="store_true",
                   help="do not render the Cornell box PNG (default: render it)")
    _add_option(g, _CLI["render_size"])
    g.add_argument("--plot", metavar="FILE",
                   help="plot unshot power and the estimated error against iterations and "
                        "time, from the result's ConvergenceHistory and BatchHistory field "
                        "data, to this .png, .pdf or .svg (default: none)")
    glyphs_group.add_argument(
        "--glyphs", metavar="FILE.vtu",
        help="write the hemisphere glyphs (the Hemispheres port: leaves coloured by Density) "
             "to this .vtu (default: none; empty for Uniform)")
    glyphs_group.add_argument("--render-glyphs", action="store_true",
                              help="draw the hemisphere glyphs in the --render PNG (default off)")


# --- Checks ---------------------------------------------------------------

def settings_of(args):
    """The solve's settings (options.resolve's dict) from parsed arguments;
    raises OptionError naming the flag, its value and its range."""
    given = {o.keyword: o.check(getattr(args, o.keyword), o.flag) for o in options.SETTINGS}
    for o in CLI_OPTIONS:
        setattr(args, o.keyword, o.check(getattr(args, o.keyword), o.flag))
    return options.resolve(given, "the command line")


def _complete(p, args, settings):
    """Default output and PNG names, the view-factor mode; refuses
    inconsistent flags."""
    if args.view_factors:
        if not args.view_factors.lower().endswith(".mtx"):
            p.error("--view-factors is '%s'; it must be a .mtx file" % args.view_factors)
        if settings["view_factor_mode"] == "Off":
            settings["view_factor_mode"] = "WithRadiosity" if args.output else "Only"
    if settings["view_factor_mode"] == "Only":
        if args.output or args.render or args.plot or args.glyphs:
            p.error("--view-factor-mode Only runs no radiosity solve: -o, --render, --plot and "
                    "--glyphs need WithRadiosity")
        args.no_render = True
        return
    if args.output is None:
        name = os.path.splitext(os.path.basename(args.scene))[0] if args.scene else "cornell_box"
        args.output = os.path.join("out", name + ".vtu")
    if args.scene is None and args.render is None and not args.no_render:
        args.render = "out/cornell_box.png"
    if args.render_glyphs and not args.render:
        p.error("--render-glyphs draws into the --render PNG: give --render PNG")
    for flag, value, extensions in (("-o", args.output, OUTPUTS),
                                    ("--render", args.render, (".png",)),
                                    ("--plot", args.plot, PLOTS),
                                    ("--glyphs", args.glyphs, (".vtu",)),
                                    ("--prepare", args.prepare, (".vtp",))):
        if value and not value.lower().endswith(extensions) and not _special_file(value):
            p.error("%s is '%s'; it must be a %s file" % (flag, value, _either(extensions)))


#: -o's formats, by extension: XML unstructured grid, XML polydata, parallel pieces.
OUTPUTS = (".vtu", ".vtp", ".pvtu")
#: --plot's formats (matplotlib writes them without Pillow).
PLOTS = (".png", ".pdf", ".svg")


def _either(extensions):
    return (", ".join(extensions[:-1]) + " or " if len(extensions) > 1 else "") + extensions[-1]


def _special_file(path):
    """Whether `path` exists and is neither a regular file nor a directory
    (/dev/null, a FIFO): written into as it is, whatever its name
    (hemirad.atomic), in the flag's first format."""
    try:
        mode = os.stat(path).st_mode
    except OSError:
        return False
    return not stat.S_ISREG(mode) and not stat.S_ISDIR(mode)


#: What pvpython and pvbatch make of a negative number of two or more
#: characters: '-10' -> '--10' (ParaView 5.11's vtkCLIOptions takes a word of
#: one dash and several letters or digits for a long option, with a warning
#: "'-10' is deprecated. Use '--10' instead"). No option of ours starts with
#: a digit or a point.
_MANGLED_NUMBER = re.compile(r"--\.?[0-9]")


def restore_negative_numbers(argv):
    """`argv` with each argument that looks like a negative number given a
    second dash by pvpython ('--10', '--1e3', '--.5', '--0.25': '--' and a
    number) given its one dash back; after a bare '--' nothing is changed
    (pvpython leaves those arguments alone too)."""
    out = []
    for i, word in enumerate(argv):
        if word == "--":
            return out + list(argv[i:])
        if _MANGLED_NUMBER.match(word):
            try:
                float(word[2:])
                word = word[1:]
            except ValueError:
                pass
        out.append(word)
    return out


def main(argv=None, interrupt=None):
    """Parses, checks and runs; returns the exit status (2: bad input or
    options, or a file that could not be written; 130: interrupted).
    `argv`: the arguments (default sys.argv[1:]), negative numbers that
    pvpython mangled restored (restore_negative_numbers). `interrupt`: the
    Interrupt to install (default: one for SIGINT)."""
    p = parser()
    args = p.parse_args(restore_negative_numbers(sys.argv[1:] if argv is None else argv))
    try:
        settings = settings_of(args)
    except OptionError as e:
        p.error(str(e))
    _complete(p, args, settings)
    interrupt = interrupt or Interrupt()
    interrupt.install()
    try:
        return run(args, settings, interrupt)
    except PipelineError as e:
        print("error: %s" % e, file=sys.stderr)
        return 2
    except (Interrupted, KeyboardInterrupt) as e:
        # Under MPI every process stops: process 0 alone says so.
        if local_rank() == 0:
            print(str(e) if isinstance(e, Interrupted) else "interrupted", file=sys.stderr)
        return 130


# --- Ctrl-C -----------------------------------------------------------------

class Interrupted(Exception):
    """The solve was interrupted (SIGINT): the message says after how many rays."""


class Interrupt:
    """SIGINT (Ctrl-C) on the command line: one line and exit status 130.

    pvpython initialises vtkLogger (loguru), which installs its own SIGINT
    handler: it prints "Loguru caught a signal: SIGINT" and a stack trace of
    some 50 lines, and Python's handler is then not installed
    (signal.getsignal(SIGINT) is None). signal.signal() replaces it at the
    system level (sigaction), so install() must run after ParaView is
    initialised: main() calls it.

    During the solve (inside solve()), SIGINT is a request: the filter's
    progress callback, which runs Python in the thread that runs the filter
    (Python runs the handler there), answers True, the filter aborts at its
    next poll (at most 65536 rays apart, see pipeline.run_filter) and
    solve() raises Interrupted. Raising KeyboardInterrupt inside a VTK
    observer would make VTK end the process instead. Elsewhere SIGINT raises
    KeyboardInterrupt: a file being written is left as it was (hemirad.atomic).

    Under MPI, Open MPI's mpiexec turns a Ctrl-C into SIGTERM to every process
    (it cannot forward SIGINT): the pvbatch driver passes both signals
    (`signals`), and `received` tells it which came. The processes agree
    after the solve whether any was interrupted (the engine stops them all
    when one stops, but only process 0 has the filter's warnings), so every
    process raises Interrupted or none does.
    """

    def __init__(self, signals=(signal.SIGINT,)):
        self.signals = signals
        self.requested = False
        self.received = None  #: the signal that interrupted the run, if any
        self._solving = False

    def install(self):
        for s in self.signals:
            signal.signal(s, self._handle)

    def _handle(self, signum, frame):
        self.received = signum
        if not self._solving:
            raise KeyboardInterrupt
        self.requested = True

    def progress(self, bar):
        """The filter's progress callable: draws `bar` (if any), answers
        whether to stop."""
        def progress(fraction, text):
            if bar and not self.requested:
                bar(fraction, text)
            return self.requested
        return progress

    def solve(self, piece, settings, bar, controller=None):
        """pipeline.run_filter with SIGINT as a request to stop; raises
        Interrupted (with the rays traced, from the filter's warning) when
        it was interrupted, under MPI (`controller`) on any process."""
        self._solving = True
        try:
            result = pipeline.run_filter(piece, dict(settings, progress=self.progress(bar)))
        finally:
            self._solving = False
            if bar:
                bar.done()
        if any_process(controller, self.requested):
            traced = [re.search(r"aborted after (\d+) of", w) for w in result[3]]
            rays = [m.group(1) for m in traced if m]
            raise Interrupted("interrupted after %s rays" % rays[0] if rays else "interrupted")
        return result


# --- The run --------------------------------------------------------------

def _stderr():
    """sys.stderr; under pvpython, whose sys.stderr (a
    vtkPythonStdStreamCaptureHelper) never says it is a terminal, the
    process's own stderr when that is one."""
    if not sys.stderr.isatty() and sys.__stderr__ is not None and sys.__stderr__.isatty():
        return sys.__stderr__
    return sys.stderr


class ProgressBar:
    """A one-line progress bar on stderr (only when it is a terminal)."""

    def __init__(self, stream=None):
        self.stream = stream or _stderr()
        self.enabled = self.stream.isatty()
        self.last = -1

    def __call__(self, fraction, text):
        if not self.enabled:
            return
        pct = int(100 * fraction)
        if pct == self.last:
            return
        self.last = pct
        bar = "#" * (pct // 4)
        self.stream.write("\r[%-25s] %3d%% %s" % (bar, pct, text or ""))
        self.stream.flush()

    def done(self):
        if self.enabled and self.last >= 0:
            self.stream.write("\n")


def run(args, settings, interrupt=None):
    """Runs the pipeline for parsed arguments and their settings; returns the
    exit status.

    Under MPI (pvbatch --symmetric) every process solves its piece of the
    scene; -o X.vtu gathers the result on process 0, -o X.pvtu writes one
    piece per process.
    """
    start = time.time()
    controller, rank, size = parallel_context()
    if args.render and not controller and not args.prepare:
        check_display(args.render)  # before the solve, not after it: VTK would abort
    surface, camera = _scene(args, settings, rank)
    if args.prepare:
        if rank == 0:
            pipeline.write_vtp(surface, args.prepare)
            print("wrote %s (%d cells, not solved)" % (args.prepare, surface.GetNumberOfCells()))
        return 0
    view_factors = settings["view_factor_mode"] != "Off"
    if controller and view_factors:
        surface = with_global_ids(surface)  # the pieces' rows are named by it
    piece = piece_of(surface, rank, size) if controller else surface
    bar = ProgressBar() if rank == 0 else None
    result, glyphs, table, warnings = (interrupt or Interrupt()).solve(piece, settings, bar,
                                                                   controller)
    if rank == 0:
        for w in warnings:
            print("warning: " + w, file=sys.stderr)
    if view_factors:
        _write_view_factors(args, settings, controller, surface, result, table, warnings)
        if settings["view_factor_mode"] == "Only":
            return 0
    result, totals = _write_result(args, settings, controller, surface, result)
    if result is None:
        return 0
    status = _pictures(args, settings, controller, result, glyphs, camera)
    print(pipeline.summary(result, time.time() - start, totals) +
          (" (%d processes)" % size if controller else ""))
    return 1 if _non_finite(result) else status


def _write_view_factors(args, settings, controller, surface, result, table, warnings):
    """--view-factors FILE.mtx (and FILE.patches.csv); a summary line. In a
    parallel run the pieces' rows and cell arrays are gathered on process 0,
    which writes them."""
    import numpy
    from .view_factors import ViewFactors, input_cell_ids, patches_path, write_matrix_market
    if result.GetCellData().GetArray("ViewFactorRowSum") is None:
        raise PipelineError("the view factors were not computed")
    if controller:
        table = gather_table(controller, table)
        result = gather_result(controller, surface, result)
        if result is None:  # not process 0
            return
    factors = ViewFactors(result, table, warnings, settings, input_cell_ids(surface, result))
    if args.view_factors:
        write_matrix_market(factors, args.view_factors)
        print("wrote %s and %s" % (args.view_factors, patches_path(args.view_factors)))
    rows = factors.row_sum + factors.sky + factors.back_face > 0
    sums = factors.row_sum[rows] if rows.any() else numpy.zeros(1)
    print("view factors: %d cells, %d factors, row sums %.4g-%.4g, sky factor at most %.3g, "
          "%s%s, %.2f s" % (
              rows.sum(), factors.matrix.nnz, sums.min(), sums.max(), factors.sky.max(initial=0),
              "reciprocal" if factors.reciprocal else "one-sided rows",
              ", closed (largest correction %.3g)" % factors.largest_correction
              if settings["view_factor_closure"] else "",
              factors.stats.get("ViewFactorSeconds", 0.0)))


def _scene(args, settings, rank):
    """(surface with the material file applied, camera or None)."""
    if args.scene:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", HemiRadWarning)
            surface = read_surface(args.scene, settings["surface_array"],
                                   pipeline.block_fills(settings))
        camera = None
        for w in caught:
            if rank == 0 and issubclass(w.category, HemiRadWarning):
                print("warning: %s" % w.message, file=sys.stderr)
            elif not issubclass(w.category, HemiRadWarning):
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        if surface.GetNumberOfCells() == 0 and rank == 0:
            print("warning: '%s' holds no cells: the result is empty" % args.scene, file=sys.stderr)
    else:
        surface, camera = cornell_box(args.resolution), CORNELL_CAMERA
    if args.materials:
        try:
            counts = pipeline.apply_materials(surface, args.materials, settings)
        except materials.MaterialError as e:
            raise PipelineError(str(e)) from None
        if rank == 0:
            print("materials: " + ", ".join("%s (%d cells)" % kv for kv in counts.items()))
    return surface, camera


def _write_result(args, settings, controller, surface, result):
    """Writes -o (.vtu gathered on process 0, or .pvtu pieces); returns the
    result to report on and, for a .pvtu of several processes, the totals of
    every process's patches for the summary (parallel.patch_totals), or
    (None, None) on the processes that have nothing more to do."""
    totals = None
    if args.output.lower().endswith(".pvtu"):
        write_pvtu(result, args.output, controller)
        if controller:
            totals = patch_totals(controller, result)
            if controller.GetLocalProcessId() != 0:
                return None, None
    else:
        if controller:
            result = gather_result(controller, surface, result, settings)
            if result is None:  # not process 0: its piece is on process 0 now
                return None, None
        if args.output.lower().endswith(".vtp"):
            pipeline.write_vtp(result, args.output)
        else:
            pipeline.write_vtu(result, args.output)
    print("wrote " + args.output)
    return result, totals


def _pictures(args, settings, controller, result, glyphs, camera):
    """--glyphs, --render and --plot (serial only, but --plot); returns the status."""
    if args.glyphs:
        _write_glyphs(args, settings, controller, glyphs)
    if args.render and controller:
        print("warning: no PNG in a parallel run (render the written file)", file=sys.stderr)
    elif args.render:
        n = args.render_size
        render_png(result, args.render, size=(n, n), camera=camera,
                   glyphs=glyphs if args.render_glyphs else None,
                   cull_back=not settings["two_sided"], smooth=settings["smooth_shading"])
        print("wrote " + args.render)
    if args.plot:
        try:
            plot_convergence(result, args.plot)
            print("wrote " + args.plot)
        except PipelineError as e:
            print("error: %s" % e, file=sys.stderr)
            return 2
    return 0


def _write_glyphs(args, settings, controller, glyphs):
    if controller:
        print("warning: no glyph file in a parallel run (run serially for the hemispheres)",
              file=sys.stderr)
        return
    if glyphs.GetNumberOfCells() == 0:
        print("warning: the glyph file is empty: the %s strategy subdivides no hemisphere"
              % settings["strategy"], file=sys.stderr)
    pipeline.write_vtu(glyphs, args.glyphs)
    print("wrote %s (%d hemispheres)" % (args.glyphs, _count_patches(glyphs)))


def _non_finite(result):
    """Says (on stderr) which result arrays have NaN or infinite values."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    import numpy
    bad = []
    for name in ("Radiosity", "Irradiance", "RadiosityStdError"):
        arr = result.GetCellData().GetArray(name)
        # GetRange skips NaN: look at every value.
        if arr is not None and not numpy.isfinite(vtk_to_numpy(arr)).all():
            bad.append(name)
    if bad:
        print("error: non-finite values in " + ", ".join(bad), file=sys.stderr)
    return bool(bad)


def _count_patches(glyphs):
    ids = glyphs.GetCellData().GetArray("PatchId")
    if ids is None or ids.GetNumberOfTuples() == 0:
        return 0
    from vtkmodules.util.numpy_support import vtk_to_numpy
    import numpy
    return len(numpy.unique(vtk_to_numpy(ids)))


if __name__ == "__main__":
    sys.exit(main())
