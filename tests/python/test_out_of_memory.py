"""An allocation that fails although the estimate passed (issue 15, item 5):
the command line, run in a child whose address space is capped
(RLIMIT_AS) a few hundred MiB above its own size once hemirad is imported,
with MemoryLimit far above the estimate so that the check passes. Checked:
one line "error: out of memory while <step>: the estimate was X MiB
(MemoryLimit Y MiB); <advice>", no traceback, exit status 2, no output file;
the advice is the estimate's (here a subdivision bounded by MaxLevel:
'lower MaxLevel', not 'lower Rays', never 'Adaptive')."""
import os
import re
import shutil
import subprocess
import tempfile

from testing import build_dir, check, finish

PVPYTHON = shutil.which("pvpython")
CHILD = r"""
import resource, sys
from hemirad.__main__ import main

def vm_kib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmSize:"):
                return int(line.split()[1])

limit = (vm_kib() + int(sys.argv[1]) * 1024) * 1024
resource.setrlimit(resource.RLIMIT_AS, (limit, resource.getrlimit(resource.RLIMIT_AS)[1]))
sys.exit(main(sys.argv[2:]))
"""

work = tempfile.mkdtemp(prefix="hemirad-oom-")
env = dict(os.environ, PYTHONPATH=os.path.join(build_dir(), "python"))
out = os.path.join(work, "oom.vtu")
# VisibleSurface to MaxLevel 6 with probe rays enough for the complete
# subdivision: 4^7 leaves on each of the box's patches, about 10 GB by
# the estimate, in 400 MiB of address space.
argv = ["--strategy", "VisibleSurface", "--max-level", "6", "--rays", "1e9",
        "--memory-limit", "1000000", "--threads", "1", "--no-png", "-o", out]
p = subprocess.run([PVPYTHON, "-c", CHILD, "400"] + argv, capture_output=True, text=True,
                   env=env, timeout=300)
err = p.stderr.strip()
lines = [l for l in err.splitlines() if l.strip()]
check(p.returncode == 2, "exit status 2 (%d): %s" % (p.returncode, err[-300:]))
check("Traceback" not in err and len(lines) == 1, "one line, no traceback: %s" % err[-500:])
m = re.match(r"error: out of memory while (solving|building the scene and its ray-tracing index)"
             r": the estimate was ([0-9.]+) MiB \(MemoryLimit 1000000 MiB\); (.*)\.$",
             lines[-1] if lines else "")
check(m is not None, "the message names the step, the estimate and the limit: %s"
      % (lines[-1] if lines else ""))
if m:
    check(float(m.group(2)) > 5000.0, "the estimate (%s MiB) is the subdivision's" % m.group(2))
    advice = m.group(3)
    check(advice.startswith("lower MaxLevel, use the Uniform strategy")
          and "Rays" not in advice and "Adaptive" not in advice,
          "the advice is what lowers this estimate: %s" % advice)
check(not os.path.exists(out), "no output file")
shutil.rmtree(work, ignore_errors=True)
finish()
