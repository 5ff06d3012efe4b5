"""One options table (hemirad.options, made from the engine's settings table)
behind hemirad.solve, pipeline.solve and the command line: every setting
reachable with the table's default, the same defaults everywhere, out-of-range
values refused naming the option, the value and the range, --help listing
every setting with its doc; negative numbers through the real pvpython
command line (which rewrites '-10' as '--10'), and ./run.sh refusing an empty
argument (on which pvpython crashes)."""
import contextlib
import io
import json
import os
import shutil
import subprocess
import tempfile

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

import hemirad
from hemirad import options, pipeline, vtkHemisphereRadiosity
from hemirad import __main__ as cli
from hemirad.options import OptionError, show
from testing import build_dir, check, finish, source_dir

PVPYTHON = shutil.which("pvpython")
work = tempfile.mkdtemp(prefix="hemirad-options-")
table = json.loads(vtkHemisphereRadiosity.GetSettingsTable())
scene = pipeline.cornell_box(2)


def other_value(opt):
    """An in-range value other than the default."""
    if opt.kind in ("integer", "real"):
        if opt.kind == "real" and (opt.minimum + opt.maximum) / 2 != opt.default:
            return float(opt.minimum + opt.maximum) / 2
        return opt.minimum + 1 if opt.default == opt.minimum else opt.minimum
    if opt.kind == "boolean":
        return not opt.default
    if opt.kind == "choice":
        return opt.choices[(opt.choices.index(opt.default) + 1) % len(opt.choices)]
    if opt.kind == "text":
        return "Other" + opt.default
    return [1, 2]  # ids


def as_words(opt, value):
    """The command-line words giving `value` to the option."""
    if opt.kind == "boolean":
        return ["--no-" + opt.flag[2:]] if opt.default else [opt.flag]
    if opt.kind == "ids":
        return [opt.flag, ",".join(str(v) for v in value)]
    return [opt.flag, repr(value) if opt.kind == "real" else str(value)]


def same(opt, got, want):
    return len(got) == len(want) if opt.kind == "ids" else got == want


def cli_error(words):
    """(exit status, stderr) of the command line's checks, in process."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        try:
            cli.settings_of(cli.parser().parse_args(words))
            return 0, ""
        except SystemExit as e:
            return e.code, err.getvalue()
        except OptionError as e:
            return 2, str(e)


# --- The table is the engine's, every row. ---
rows = [r["keyword"] for r in table["settings"]]
check([o.keyword for o in options.SETTINGS] == rows, "options.SETTINGS are the engine's rows, "
      "in order (%d)" % len(rows))
check(set(options.OPTIONS) == set(rows) | {"materials", "progress"},
      "hemirad.solve's options: the table's and materials, progress")
check("memory_limit" in options.OPTIONS and options.OPTIONS["memory_limit"].unit == "MiB",
      "memory_limit (MiB) comes with the table")
check(list(options.STRATEGIES) == [s["name"] for s in table["strategies"]] and
      pipeline.STRATEGIES is options.STRATEGIES, "STRATEGIES: the strategy table's names in order")
check(hemirad.api.OPTIONS is options.OPTIONS, "hemirad.api.OPTIONS is the table")

# --- Defaults: the table's, on a fresh filter and through every door. ---
defaults = options.resolve({})
fresh = vtkHemisphereRadiosity()
made = pipeline.make_filter(scene, defaults)
for opt in options.SETTINGS:
    want = opt.default
    row = table["settings"][rows.index(opt.keyword)]
    raw = row["choices"][row["default"]] if opt.kind == "choice" else row["default"]
    check(same(opt, [] if opt.kind == "ids" else raw, want), "%s: the default %s is the "
          "table's" % (opt.keyword, show(want)))
    check(same(opt, opt.value_on(fresh), want), "%s: a new filter's %s is the table's default %s"
          % (opt.keyword, opt.name, show(want)))
    check(same(opt, opt.value_on(made), want), "%s: make_filter sets the default" % opt.keyword)
check(options.OPTIONS["strategy"].default == "Uniform", "the default strategy is Uniform")
check(options.OPTIONS["points"].default == "Sobol", "the default point set is Sobol")
check(options.OPTIONS["estimator"].default == "Bidirectional", "the default estimator is Bidirectional")


created = []
real_filter = pipeline.vtkHemisphereRadiosity


def recording_filter():
    created.append(real_filter())
    return created[-1]


pipeline.vtkHemisphereRadiosity = recording_filter
for door, call in (("hemirad.solve", lambda **o: hemirad.solve(scene, **o)),
                   ("pipeline.solve", lambda **o: pipeline.solve(scene, **o))):
    call(rays=2000)
    f = created[-1]
    for opt in options.SETTINGS:
        want = 2000 if opt.keyword == "rays" else opt.default
        check(same(opt, opt.value_on(f), want), "%s with no options: %s = %s (the table's default)"
              % (door, opt.name, show(opt.value_on(f))))
    # Every setting at another value, all at once (the solve may refuse: MemoryLimit 1 MiB).
    others = {o.keyword: other_value(o) for o in options.SETTINGS}
    try:
        call(**others)
    except pipeline.PipelineError:
        pass
    f = created[-1]
    for opt in options.SETTINGS:
        check(same(opt, opt.value_on(f), others[opt.keyword]), "%s(%s=%s) reaches %s"
              % (door, opt.keyword, show(others[opt.keyword]), opt.name))
pipeline.vtkHemisphereRadiosity = real_filter

# --- The command line: one flag per setting, the same defaults. ---
args = cli.parser().parse_args([])
check(cli.settings_of(args) == defaults, "the command line's defaults are hemirad.solve's")
for opt in options.SETTINGS:
    value = other_value(opt)
    settings = cli.settings_of(cli.parser().parse_args(as_words(opt, value)))
    got = opt.value_on(pipeline.make_filter(scene, settings))
    check(same(opt, settings[opt.keyword], value) and same(opt, got, value),
          "%s reaches %s (%s)" % (" ".join(as_words(opt, value)), opt.name, show(got)))
for words, keyword, want in ((["--rays", "1e6"], "rays", 1000000),
                             (["--rays", "2.5e3"], "rays", 2500),
                             (["--rays", "2M"], "rays", 2000000),
                             (["--rays", "500k"], "rays", 500000),
                             (["--rays", "1.5G"], "rays", 1500000000),
                             (["--rays", "2.5K"], "rays", 2500),
                             (["--rays", "1e-3M"], "rays", 1000),
                             (["--glyph-count", "1k"], "glyph_count", 1000),
                             (["--seed", "4611686018427387904"], "seed", 2 ** 62),
                             (["--glyph-patches", "5,100"], "glyph_patch_ids", [5, 100]),
                             (["--glyph-patch-ids", "7"], "glyph_patch_ids", [7])):
    got = cli.settings_of(cli.parser().parse_args(words))[keyword]
    check(got == want, "%s gives %s = %r" % (" ".join(words), keyword, got))
old = cli.parser().parse_args(["--png", "a.png", "--no-png"])
check(old.render == "a.png" and old.no_render, "--png and --no-png are --render and --no-render")

# --- Out of range, wrong type: refused, naming the option, the value and the range. ---
for opt in options.SETTINGS:
    if opt.kind not in ("integer", "real"):
        continue
    span = "[%s, %s]" % (show(opt.minimum, True), show(opt.maximum, True))
    high = opt.maximum + 1 if opt.kind == "integer" else opt.maximum * 2 or 1.0
    for bad in (opt.minimum - 1, high):
        try:
            hemirad.solve(scene, **{opt.keyword: bad})
            check(False, "hemirad.solve(%s=%s) is refused" % (opt.keyword, bad))
        except OptionError as e:
            check(str(e).startswith("%s is %s;" % (opt.keyword, show(bad))) and span in str(e),
                  "hemirad.solve(%s=%s): %s" % (opt.keyword, show(bad), e))
        code, err = cli_error([opt.flag, str(bad)])
        check(code == 2 and ("%s is %s;" % (opt.flag, show(bad))) in err and span in err,
              "%s %s: exit 2, %s" % (opt.flag, bad, err.strip().splitlines()[-1:]))
for keyword, bad, part in (("rays", 2.5, "rays is 2.5; it must be an integer in [1, 2^62]"),
                           ("rays", "many", "rays is 'many'; it must be an integer"),
                           ("strategy", "Best", "strategy is 'Best'; it must be one of Uniform"),
                           ("two_sided", "yes", "two_sided is 'yes'; it must be True or False"),
                           ("threshold", float("nan"), "threshold is nan; it must be a number in"),
                           ("glyph_patch_ids", [3, -1], "glyph_patch_ids is [3, -1]; it must be "
                                                        "a list of cell ids"),
                           ("reflectance_array", 3, "reflectance_array is 3; it must be a text"),
                           ("progress", 3, "progress is 3; it must be None or a callable")):
    try:
        hemirad.solve(scene, **{keyword: bad})
        check(False, "hemirad.solve(%s=%r) is refused" % (keyword, bad))
    except OptionError as e:
        check(part in str(e), "hemirad.solve(%s=%r): %s" % (keyword, bad, e))
for words, part in ((["--rays", "2.5"], "'2.5' is not a whole number"),
                    (["--rays", "x"], "'x' is not a number"),
                    (["--rays", "1.5"], "'1.5' is not a whole number"),
                    (["--rays", "1.0005k"], "'1.0005k' is not a whole number"),
                    (["--rays", "2m"], "'2m' is not a number"),
                    (["--rays", "infk"], "'infk' is not a finite number"),
                    # A size in MiB takes no count suffix (2G MiB would be 2 PiB).
                    (["--memory-limit", "2G"], "'2G' is not a number"),
                    (["--strategy", "best"], "--strategy is 'best'; it must be one of Uniform"),
                    (["--resolution", "0"], "--resolution is 0; it must be an integer in [1, 1024]"),
                    (["--render-size", "9"], "--render-size is 9; it must be an integer in [16,")):
    code, err = cli_error(words)
    check(code == 2 and part in err, "%s: exit 2, %s" % (" ".join(words), part))
try:
    pipeline.solve(scene, rays=1000, max_levle=2)
    check(False, "pipeline.solve: an unknown option raises")
except TypeError as e:
    check("max_levle" in str(e) and "max_level" in str(e), "pipeline.solve: %s" % str(e)[:80])

# --- --help: every setting with its doc, unit, range and default; the strategies. ---
env = dict(os.environ, PYTHONPATH=os.path.join(build_dir(), "python"))
p = subprocess.run([PVPYTHON, "-m", "hemirad", "--help"], capture_output=True, text=True,
                   env=env, timeout=120)
text = " ".join(p.stdout.split())
check(p.returncode == 0, "--help exits 0")
for opt in options.SETTINGS:
    flag = "--no-" + opt.flag[2:] if opt.kind == "boolean" and opt.default else opt.flag
    check(flag in text and " ".join(opt.help().split()) in text,
          "--help lists %s with its doc, range and default" % flag)
    check(" ".join(opt.doc.split()) in text and "default %s" % opt.shown_default() in text,
          "--help: %s's doc and default" % flag)
for s in table["strategies"]:
    check(" ".join(("%s %s" % (s["name"], s["doc"])).split()) in text,
          "--help describes strategy %s" % s["name"])
check("(MiB; an integer in [0, 2^63 - 1]; default 0)" in text, "--memory-limit: MiB, range, default")

# --- End to end: --memory-limit reaches the filter, a bad value is exit 2. ---
p = subprocess.run([PVPYTHON, "-m", "hemirad", "--memory-limit", "1", "--rays", "1e4",
                    "--no-png", "-o", os.path.join(work, "m.vtu")],
                   capture_output=True, text=True, env=env, timeout=300)
check(p.returncode == 2 and "MemoryLimit 1 MiB" in p.stderr and "Traceback" not in p.stderr,
      "--memory-limit 1: the filter refuses, exit 2 (%s)" % p.stderr.strip()[-200:])
p = subprocess.run([PVPYTHON, "-m", "hemirad", "--max-level", "9", "-o", os.path.join(work, "x.vtu")],
                   capture_output=True, text=True, env=env, timeout=300)
check(p.returncode == 2 and "--max-level is 9; it must be an integer in [0, 8]" in p.stderr,
      "--max-level 9: exit 2 naming flag, value and range (%s)" % p.stderr.strip()[-200:])

# --- Negative numbers through pvpython: it rewrote '-10' as '--10'. ---
def colors(*words):
    """(exit status, stderr, RadiosityColor of a small Cornell box solved with `words`)."""
    out = os.path.join(work, "neg.vtu")
    if os.path.exists(out):
        os.remove(out)
    q = subprocess.run([PVPYTHON, "-m", "hemirad", "--resolution", "2", "--rays", "1e4",
                        "--no-render", "-o", out] + list(words),
                       capture_output=True, text=True, env=env, timeout=300)
    grid = None
    if q.returncode == 0:
        from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
        r = vtkXMLUnstructuredGridReader()
        r.SetFileName(out)
        r.Update()
        grid = vtk_to_numpy(r.GetOutput().GetCellData().GetArray("RadiosityColor")).copy()
    return q.returncode, q.stderr, grid


_, _, plain = colors()
_, _, explicit = colors("--exposure=-10")  # one word: pvpython leaves it alone
check(explicit is not None and plain is not None and not np.array_equal(explicit, plain),
      "--exposure=-10 darkens RadiosityColor")
# pvpython rewrites -10, -1e1 and -10e0 (a dash and 2 or more letters or
# digits) as --10, --1e1, --10e0; -10.0 and -.1e2 it leaves alone, but
# argparse took -.1e2 for an option.
for words in (["--exposure", "-10"], ["--exposure", "-1e1"], ["--exposure", "-10e0"],
              ["--exposure", "-10.0"], ["--exposure", "-.1e2"]):
    code, err, got = colors(*words)
    check(code == 0 and got is not None and explicit is not None and
          np.array_equal(got, explicit),
          "%s through pvpython: the colours of --exposure=-10 (exit %d, %s)"
          % (" ".join(words), code, err.strip()[-200:]))
code, err, _ = colors("--exposure", "-31")
check(code == 2 and "--exposure is -31; it must be a number in [-30, 30]" in err,
      "--exposure -31 (pvpython: --31): the range error names -31 (%s)" % err.strip()[-200:])
code, err, _ = colors("--exposure", "-1e3")
check(code == 2 and "--exposure is -1000; it must be a number in [-30, 30]" in err,
      "--exposure -1e3 (pvpython: --1e3): the range error (%s)" % err.strip()[-200:])
check(cli.restore_negative_numbers(["--10", "--1e3", "--.5", "--0.25", "--rays", "--x1", "--",
                                    "--10"]) ==
      ["-10", "-1e3", "-.5", "-0.25", "--rays", "--x1", "--", "--10"],
      "restore_negative_numbers: '--' and a number only, nothing after a bare '--'")
# An empty argument crashes pvpython itself (SIGSEGV) before HemiRad runs:
# ./run.sh refuses it in one line, before its set-up.
q = subprocess.run([os.path.join(source_dir(), "run.sh"), "--materials", ""],
                   capture_output=True, text=True, timeout=60)
check(q.returncode == 2 and q.stderr.strip() == "error: argument 2 is empty: pvpython crashes "
      "on an empty argument (leave it out, or give it a value)" and q.stdout == "",
      "./run.sh --materials '': exit 2, one line (exit %d, %s)"
      % (q.returncode, q.stderr.strip()[-200:]))

shutil.rmtree(work, ignore_errors=True)
finish()
