"""Ctrl-C (SIGINT) during a solve from the command line: one line
("interrupted after N rays"), exit status 130, no stack trace (neither
Python's nor the 'FATL Signal: SIGINT' of pvpython's logger), no output
file; during the write: "interrupted", the previous file intact; and
hemirad.solve's progress callable stops a solve the same way (the filter's
abort path: a partial result).

The command line's stderr is a pseudo-terminal, so that its progress bar
says when the rays are being shot: SIGINT is sent after that. (pvpython's
sys.stderr never says it is a terminal; the bar uses the process's own.)
"""
import glob
import os
import pty
import re
import select
import shutil
import signal
import subprocess
import tempfile
import time

import hemirad
from hemirad import pipeline
from testing import check, finish
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

PVPYTHON = shutil.which("pvpython")
work = tempfile.mkdtemp(prefix="hemirad-interrupt-")


def read_until(fd, pattern, seconds):
    """What the terminal `fd` shows until `pattern` appears (None: until it
    closes), or the time is up."""
    text, end = "", time.time() + seconds
    while not (pattern and re.search(pattern, text)) and time.time() < end:
        ready, _, _ = select.select([fd], [], [], 0.5)
        if ready:
            try:
                text += os.read(fd, 4096).decode("utf-8", "replace")
            except OSError:  # the process ended
                break
    return text


def interrupted_solve(out, extra=()):
    """Starts a long solve writing `out`, sends SIGINT once it shoots rays;
    returns (exit status, the lines of stderr other than the progress bar's,
    all of stderr, whether shooting had begun)."""
    master, slave = pty.openpty()
    # 1e9 rays: the bar shows "Shooting rays" at 1%, minutes before the end.
    p = subprocess.Popen([PVPYTHON, "-m", "hemirad", "--rays", "1e9", "--threshold", "0",
                          "--no-render", "-o", out, *extra], cwd=work, stdin=subprocess.DEVNULL,
                         stdout=subprocess.PIPE, stderr=slave)
    os.close(slave)
    text = read_until(master, r"Shooting rays", 120)
    shooting = "Shooting rays" in text
    p.send_signal(signal.SIGINT)
    try:
        status = p.wait(timeout=120)
    except subprocess.TimeoutExpired:
        p.kill()
        status = p.wait()
    text += read_until(master, None, 10)
    os.close(master)
    p.stdout.close()
    # The bar redraws itself after '\r' without a newline; what is left are the messages.
    lines = [line.strip() for line in text.replace("\r\n", "\n").split("\n")]
    messages = [line for line in lines if line and not line.startswith("[")]
    return status, messages, text, shooting


out = os.path.join(work, "never.vtu")
status, messages, text, shooting = interrupted_solve(out)
check(shooting, "the solve was shooting rays when SIGINT came")
check(status == 130, "exit status 130 (got %s)" % status)
check(len(messages) == 1 and re.fullmatch(r"interrupted after \d+ rays", messages[0]) is not None,
      "one line on stderr: 'interrupted after N rays' (%s)" % messages)
rays = int(re.search(r"\d+", messages[0]).group(0)) if messages else 0
check(rays > 0, "the line counts the rays traced (%d)" % rays)
check("Traceback" not in text and "FATL" not in text and "Loguru" not in text,
      "no stack trace, Python's or the logger's")
check(not os.path.exists(out) and not glob.glob(os.path.join(work, ".*")),
      "no output file and no temporary file (%s)" % os.listdir(work))

# The previous result stays as it was.
code = subprocess.run([PVPYTHON, "-m", "hemirad", "--resolution", "2", "--rays", "20000",
                       "--threshold", "0", "--no-render", "-o", out], cwd=work,
                      capture_output=True).returncode
before = open(out, "rb").read()
status, messages, text, shooting = interrupted_solve(out)
check(code == 0 and status == 130 and open(out, "rb").read() == before,
      "interrupted over a previous result: that file is untouched")

# SIGINT while the result is being written (a large mesh, once its temporary
# file appears): "interrupted", exit 130, the previous file intact.
p = subprocess.Popen([PVPYTHON, "-m", "hemirad", "--resolution", "96", "--rays", "100000",
                      "--threshold", "0", "--no-render", "-o", out], cwd=work,
                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
while not glob.glob(os.path.join(work, ".never.vtu.*.tmp")) and p.poll() is None:
    time.sleep(0.001)
p.send_signal(signal.SIGINT)
_, err = p.communicate(timeout=300)
# On a loaded machine the signal may land just after the rename: then the
# new file is there, whole (the atomic write's promise: the old file or a
# complete new one, never a broken one).
after = open(out, "rb").read()
if after != before:
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(out)
    reader.Update()
    whole = reader.GetErrorCode() == 0 and reader.GetOutput().GetNumberOfCells() == 19 * 96 * 96
else:
    whole = True
check(p.returncode == 130 and err.strip() == "interrupted" and whole
      and not glob.glob(os.path.join(work, ".*")),
      "SIGINT while writing: 'interrupted', exit 130, the previous file intact (or, the signal "
      "just after the rename, the complete new one), no temporary file (%s, %s, %s, left: %s)"
      % (p.returncode, err.strip()[-200:], ("old file" if after == before else "new file, whole"
                                            if whole else "new file, broken"),
         glob.glob(os.path.join(work, ".*"))))

# hemirad.solve: a progress callable returning True stops the solve through
# the filter's abort path.
calls = []


def stop_when_shooting(fraction, text):
    calls.append(text)
    return bool(text and text.startswith("Shooting rays"))


box = pipeline.cornell_box(4)
result = hemirad.solve(box, rays=10 ** 9, threshold=0, progress=stop_when_shooting)
aborted = [w for w in result.warnings if "aborted after" in w]
check(result.stats["Partial"] == 1 and len(aborted) == 1 and
      result.stats["TransportRays"] < 10 ** 8,
      "hemirad.solve: progress returning True stops it: Partial = 1, %s"
      % (aborted[0] if aborted else result.warnings))
shutil.rmtree(work)
finish()
