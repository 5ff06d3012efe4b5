"""README's instructions, run as written.

    pvpython test_readme.py text|vtk-classes|mpi-commands

A block of README.md marked `<!-- test: ... NAME ... -->` is run verbatim:
vtk-classes (the VTK classes in pvpython: it crashed with SIGSEGV when the
source was a temporary), mpi-commands (the MPI lines, with K = 2 and SCENE a
small box: Open MPI refused to run them as root). text: what README says of
cancelling in the GUI agrees with itself (step 2 said "Cancel keeps a
partial result", the Properties section that 5.11 cannot cancel).
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

from testing import build_dir, check, finish, source_dir

README = open(os.path.join(source_dir(), "README.md"), encoding="utf-8").read()
PVPYTHON = shutil.which("pvpython")
# pvpython is an MPI singleton: its Open MPI variables would confuse a child's mpiexec.
ENV = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}
ENV["PYTHONPATH"] = os.path.join(build_dir(), "python")


def block(name):
    """The fenced block after the marker naming `name`."""
    m = re.search(r"<!-- test: [^>]*\b%s\b[^>]*-->\s*```\w*\n(.*?)```" % re.escape(name),
                  README, re.S)
    check(m is not None, "README has a block marked %s" % name)
    return m.group(1) if m else ""


def run(cmd, cwd, timeout=300, **kw):
    return subprocess.run(cmd, cwd=cwd, env=ENV, capture_output=True, text=True,
                          timeout=timeout, **kw)


def vtk_classes():
    work = tempfile.mkdtemp(prefix="hemirad-readme-")
    script = os.path.join(work, "snippet.py")
    with open(script, "w") as f:
        f.write(block("vtk-classes"))
    p = run([PVPYTHON, script], work)
    check(p.returncode == 0 and p.stdout.strip().endswith("1216 patches"),
          "README's VTK snippet runs verbatim (exit %d, %s)"
          % (p.returncode, (p.stdout + p.stderr).strip()[-200:]))
    shutil.rmtree(work, ignore_errors=True)


def mpi_commands():
    """Each MPI line as README writes it, from a copy of the source layout
    (build/ is the build tree), K = 2, SCENE a 4 x 4 Cornell box."""
    work = tempfile.mkdtemp(prefix="hemirad-readme-mpi-")
    os.symlink(build_dir(), os.path.join(work, "build"))
    scene = os.path.join(source_dir(), "data", "cornell_box_r4.vtp")
    lines = [x.split("#")[0].strip() for x in block("mpi-commands").splitlines() if x.strip()]
    check(len(lines) == 2 and all("--allow-run-as-root" in x for x in lines),
          "README's two MPI lines pass --allow-run-as-root")
    for line in lines:
        words = [{"K": "2", "SCENE": scene}.get(w, w) for w in line.split()]
        assign = [w for w in words if re.match(r"^[A-Z_]+=", w)]
        env = dict(ENV, **dict(w.split("=", 1) for w in assign))
        cmd = [w for w in words if w not in assign]
        p = subprocess.run(cmd, cwd=work, env=env, capture_output=True, text=True, timeout=300)
        out = words[words.index("-o") + 1]
        check(p.returncode == 0 and "304 patches" in p.stdout and "(2 processes)" in p.stdout
              and os.path.isfile(os.path.join(work, out)),
              "as uid %d: %s (exit %d, %s)" % (os.getuid(), " ".join(cmd[:4]) + " ... -o " + out,
                                               p.returncode, (p.stdout + p.stderr).strip()[-300:]))
    shutil.rmtree(work, ignore_errors=True)


def text():
    gui = README[README.index("### In the ParaView GUI"):]
    gui = gui[:gui.index("\n### ", 5)]
    check("Cancel keeps" not in README and "cancel" not in gui.lower().replace(
        "*progress and cancel*", ""),
          "README's GUI steps promise no Cancel (5.11 cannot stop a filter)")
    check("cannot stop a\n   running filter" in gui and "abort button" in README and
          "stays greyed out" in README,
          "step 2 and *Progress and cancel* both say the GUI cannot cancel a solve")


{"text": text, "vtk-classes": vtk_classes, "mpi-commands": mpi_commands}[sys.argv[1]]()
finish()
