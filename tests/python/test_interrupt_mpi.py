"""Ctrl-C during a solve under MPI (mpiexec -n 2 pvbatch --symmetric
pvbatch_main.py, README "In parallel"): what the user sees.

A terminal sends SIGINT to its foreground process group, which holds
mpiexec alone: Open MPI puts every process it starts in a process group of
its own. mpiexec then sends SIGTERM to each process, SIGKILL a second
later, and exits with status 1 whatever they return. Expected: one line
from process 0, "interrupted after N rays", nothing else (no "Loguru
caught a signal: SIGTERM" with a stack trace from each process, no Open MPI
report), status 1 (mpiexec's own), no output or temporary file, no process
left. The same when SIGINT goes to mpiexec alone.

SIGINT sent to one process (not through mpiexec) stops every process's
solve: one "interrupted after N rays" and exit status 130, followed by
mpiexec's report of a process that returned a non-zero status. (It hung
when process 0 alone got it: the others went on to gather the result.)

The processes' stderr is a pipe under mpiexec (no progress bar to watch):
the signal is sent once each process has spent more CPU time than a whole
small run takes, which a solve of 1e9 rays spends shooting.
"""
import os
import re
import shutil
import signal
import subprocess
import tempfile
import time

from testing import check, finish

build = os.environ["HEMIRAD_BUILD"]
MAIN = os.path.join(build, "python", "hemirad", "pvbatch_main.py")
MPIEXEC = ["mpiexec", "--allow-run-as-root", "--oversubscribe", "-n", "2"]
# pvpython is itself an MPI singleton: its Open MPI variables would confuse
# the mpiexec of a child (as in test_mpi.py).
ENV = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}
# A whole run of 1e4 rays takes about 1.2 s of CPU per process (start-up,
# scene, solve, writing): past this, a process of a 1e9-ray solve is shooting.
SHOOTING_CPU_SECONDS = 5.0
STACK_MARKS = ("Traceback", "FATL", "Loguru", "Stack trace", "Signal:")


def cpu_seconds(pid):
    try:
        with open("/proc/%d/stat" % pid) as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError):
        return 0.0


def ranks_of(mpiexec):
    """{rank: pid} of mpiexec's children (from their OMPI_COMM_WORLD_RANK)."""
    out = subprocess.run(["pgrep", "-P", str(mpiexec.pid)], capture_output=True, text=True).stdout
    ranks = {}
    for pid in map(int, out.split()):
        try:
            with open("/proc/%d/environ" % pid, "rb") as f:
                env = dict(v.split(b"=", 1) for v in f.read().split(b"\0") if b"=" in v)
            ranks[int(env[b"OMPI_COMM_WORLD_RANK"])] = pid
        except (OSError, KeyError, ValueError):
            pass
    return ranks


def left_over(work):
    """Processes whose command line names `work` (the run's own directory)."""
    pids = []
    for entry in os.listdir("/proc"):
        if entry.isdigit() and int(entry) != os.getpid():
            try:
                with open("/proc/%s/cmdline" % entry, "rb") as f:
                    if work.encode() in f.read():
                        pids.append(int(entry))
            except OSError:
                pass
    return pids


def interrupted_run(target):
    """A 2-process solve of 1e9 rays in a directory of its own, mpiexec in
    a session of its own (as a shell's job); SIGINT to `target` ("group":
    mpiexec's process group, as a terminal's Ctrl-C; "mpiexec"; or a rank
    number) once both processes shoot. Returns (status or None if it hung,
    the output's lines, the output, whether both were shooting, processes
    left, files left)."""
    work = tempfile.mkdtemp(prefix="hemirad-interrupt-mpi-")
    cmd = MPIEXEC + ["pvbatch", "--symmetric", MAIN, "--rays", "1e9", "--threshold", "0",
                     "--threads", "1", "--no-render", "-o", os.path.join(work, "never.vtu")]
    p = subprocess.Popen(cmd, cwd=work, env=ENV, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, start_new_session=True)
    end, ranks = time.time() + 300, {}
    while time.time() < end and p.poll() is None:
        ranks = ranks_of(p) if len(ranks) < 2 else ranks
        if len(ranks) == 2 and min(cpu_seconds(r) for r in ranks.values()) > SHOOTING_CPU_SECONDS:
            break
        time.sleep(0.2)
    shooting = len(ranks) == 2 and p.poll() is None
    if target == "group":
        os.killpg(p.pid, signal.SIGINT)
    elif target == "mpiexec":
        p.send_signal(signal.SIGINT)
    elif target in ranks:
        os.kill(ranks[target], signal.SIGINT)
    try:
        out, _ = p.communicate(timeout=120)
        status = p.returncode
    except subprocess.TimeoutExpired:  # it hung: end what this run started
        for pid in list(ranks.values()) + [p.pid]:
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass
        out, _ = p.communicate()
        status = None
    text = out.decode("utf-8", "replace")
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    deadline = time.time() + 10
    while left_over(work) and time.time() < deadline:
        time.sleep(0.2)
    processes, files = left_over(work), os.listdir(work)
    shutil.rmtree(work)
    return status, lines, text, shooting, processes, files


def check_quiet(what, lines, text, shooting, processes, files):
    """What every interrupted run must show: shooting when the signal came,
    one "interrupted after N rays" (N > 0) from process 0, no stack trace,
    no file and no process left."""
    said = [x for x in lines if x.startswith("interrupted")]
    check(shooting, "%s: both processes were shooting rays when SIGINT came" % what)
    check(len(said) == 1 and re.fullmatch(r"interrupted after [1-9]\d* rays", said[0]),
          "%s: one line 'interrupted after N rays' (%s)" % (what, lines[:12]))
    check(not any(m in text for m in STACK_MARKS),
          "%s: no stack trace, Python's or the logger's (%s)" % (what, text[:300]))
    check(not files, "%s: no output file and no temporary file (%s)" % (what, files))
    check(not processes, "%s: no process left (%s)" % (what, processes))


# Ctrl-C in the terminal (SIGINT to the foreground process group), and
# SIGINT to mpiexec alone: the same, since the processes are not in its group.
for target, what in (("group", "Ctrl-C (SIGINT to mpiexec's process group)"),
                     ("mpiexec", "SIGINT to mpiexec")):
    status, lines, text, shooting, processes, files = interrupted_run(target)
    check(status == 1, "%s: mpiexec's own exit status, 1 (got %s)" % (what, status))
    check(lines == [x for x in lines if x.startswith("interrupted")],
          "%s: nothing but that line, no Open MPI report (%s)" % (what, lines[:12]))
    check_quiet(what, lines, text, shooting, processes, files)

# SIGINT to one process: every process stops; status 130 (mpiexec passes it
# on, after its report of a process that returned non-zero).
for rank in (0, 1):
    what = "SIGINT to process %d alone" % rank
    status, lines, text, shooting, processes, files = interrupted_run(rank)
    check(status == 130, "%s: exit status 130, no hang (got %s)" % (what, status))
    check_quiet(what, lines, text, shooting, processes, files)
finish()
