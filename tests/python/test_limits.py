"""MemoryLimit (the memory estimate before a solve) and clamped settings of
vtkHemisphereRadiosity (issue #5 parts 5 and 6).

Memory estimate (hemirad/memory.h, measured in bench/results/memory.md), in
bytes: 3 MiB + 292 per triangle + 24 per point + 1010 per patch, plus for
hemisphere strategies GetHemisphereBytesPerPatch() per patch and
GetBytesPerLeaf() (560 with g++ 12 on x86_64) per leaf for at most
4^(MaxLevel+1) leaves per shooting patch when the probe rays (Rays / 2
shared by the patches) allow the complete subdivision, fewer when they do
not (capped at 20,000,000 leaves). Checked: the field MemoryEstimate follows
that formula; a limit just above it runs, just below it refuses with one
error naming the estimate, the limit and what to change; the automatic
limit is 3/4 of the physical memory. GlobalDensity's leaves are estimated
from a sample of its patches, and a subdivision clearly past the cap is
refused before it is built.
"""
import math
import re

import numpy as np

from hemirad import vtkCornellBoxSource, vtkHemisphereRadiosity
from testing import Messages, cell_array, check, field, finish

MIB = float(1 << 20)

box = vtkCornellBoxSource()
box.SetResolution(8)
box.Update()
cb = box.GetOutput()
patches = cb.GetNumberOfCells()
triangles = sum(cb.GetCell(i).GetNumberOfPoints() - 2 for i in range(patches))  # quads: 2 each


def run(data=cb, **props):
    f = vtkHemisphereRadiosity()
    f.SetInputData(data)
    settings = dict(Rays=20000, Seed=1, Strategy=0)
    settings.update(props)
    for k, v in settings.items():
        getattr(f, "Set" + k)(v)
    msgs = Messages(f)
    f.Update()
    return f.GetOutput(), msgs, f


# --- The estimate. -------------------------------------------------------------
base = 3.0 + (292.0 * triangles + 24.0 * cb.GetNumberOfPoints() + 1010.0 * patches) / MIB
out, msgs, _ = run()
check(not msgs.errors and abs(field(out, "MemoryEstimate") - base) < 1e-9,
      "Uniform: MemoryEstimate %.4f MiB = 3 MiB + 292 B/triangle + 24 B/point + 1010 B/patch (%.4f)"
      % (field(out, "MemoryEstimate"), base))
per_leaf = vtkHemisphereRadiosity.GetBytesPerLeaf()
per_patch = vtkHemisphereRadiosity.GetHemisphereBytesPerPatch()
check(per_leaf >= 400.0 and per_leaf % 16 == 0 and per_patch > 0,
      "%g B per leaf, %g B per patch" % (per_leaf, per_patch))
# 300 rays a patch: 150 probe rays each, more than the 145 vertices of the
# complete subdivision to MaxLevel 3 (every Cornell box patch reflects: all shoot).
leaves = (per_patch + per_leaf * 4 ** 4) * patches / MIB
out, msgs, _ = run(Strategy=4, MaxLevel=3, Rays=300 * patches)
vs3 = field(out, "MemoryEstimate")
check(not msgs.errors and abs(vs3 - base - leaves) < 1e-9,
      "VisibleSurface, MaxLevel 3, 300 rays a patch: + %g B x 4^4 leaves per patch (%.3f MiB)"
      % (per_leaf, vs3))
# 20 rays a patch: 10 probe rays, the 5 initial ones and one split: 7 leaves.
out, msgs, _ = run(Strategy=4, MaxLevel=3, Rays=20 * patches)
check(not msgs.errors and abs(field(out, "MemoryEstimate") - base - (per_patch + per_leaf * 7)
                              * patches / MIB) < 1e-9,
      "VisibleSurface, 20 rays a patch: the probes bound the leaves, 7 a patch (%.3f MiB)"
      % field(out, "MemoryEstimate"))

# --- The limit: just above runs, just below refuses. -----------------------------
out, msgs, _ = run(Strategy=4, MaxLevel=3, Rays=300 * patches, MemoryLimit=math.ceil(vs3))
check(not msgs.errors and out.GetNumberOfCells() == patches,
      "MemoryLimit %d MiB (above the estimate): runs" % math.ceil(vs3))
limit = math.floor(vs3)
out, msgs, _ = run(Strategy=4, MaxLevel=3, Rays=300 * patches, MemoryLimit=limit)
text = " ".join(msgs.errors)
check(len(msgs.errors) == 1 and out.GetNumberOfCells() == 0,
      "MemoryLimit %d MiB (below the estimate): one error, no output" % limit)
check("about %.1f MiB" % vs3 in text and "MemoryLimit %d MiB" % limit in text
      and "MaxLevel" in text and "raise MemoryLimit" in text,
      "the refusal names the estimate, the limit and what to change: %s"
      % text.strip().splitlines()[-1:])
# MaxLevel 8 on every patch, with probe rays enough, would pass the sampler's
# 20M-leaf cap: the estimate stops there (10 GB of leaves), and is refused
# before any work.
out, msgs, _ = run(Strategy=4, MaxLevel=8, Rays=1 << 40, MemoryLimit=1000)
text = " ".join(msgs.errors)
m = re.search(r"for up to (\d+) leaves at MaxLevel 8", text)
check(m and int(m.group(1)) == 20000000 and out.GetNumberOfCells() == 0,
      "MaxLevel 8: the leaf bound is the sampler's cap, 20000000 leaves; refused")
# GlobalDensity (adaptive) traces no probe rays: its leaves are estimated by
# subdividing 128 evenly spread patches from the centroids alone (the
# sample's mean plus two standard errors), not bounded by every split.
out, msgs, _ = run(Strategy=2, MaxLevel=3, Rays=20 * patches)
built = int(np.sum(cell_array(out, "VisualComplexity")))
out, msgs, _ = run(Strategy=2, MaxLevel=3, Rays=20 * patches, MemoryLimit=1)
text = " ".join(msgs.errors)
m = re.search(r"for about (\d+) leaves at MaxLevel 3 \(from a sample of the patches\)", text)
check(m and built <= int(m.group(1)) <= 1.1 * built and built < 0.75 * 256 * patches,
      "GlobalDensity: the refusal names about %s leaves, sampled; %d built, of %d for every split"
      % (m.group(1) if m else "?", built, 256 * patches))
# Where that sample is clearly past the sampler's 20M-leaf cap (the Cornell
# box of 122,400 triangles, about 220 leaves a patch): refused before the
# subdivision is built, whatever the memory limit.
big = vtkCornellBoxSource()
big.SetResolution(80)
big.Update()
out, msgs, _ = run(big.GetOutput(), Strategy=2, Rays=20 * big.GetOutput().GetNumberOfCells(),
                   MemoryLimit=1 << 30)
text = " ".join(msgs.errors)
m = re.search(r"the hemisphere subdivision would need about (\d+) leaves \(estimated from 128 "
              r"patches' subdivisions\), more than the limit of 20000000; lower MaxLevel, raise "
              r"DensityThreshold or use the Uniform strategy", text)
check(len(msgs.errors) == 1 and m and int(m.group(1)) > 20000000 and out.GetNumberOfCells() == 0,
      "GlobalDensity past the leaf cap: refused at once, naming the sampled leaves: %s"
      % text.strip().splitlines()[-1:])
out, msgs, _ = run(Strategy=0, MaxLevel=8, MemoryLimit=5)
check(not msgs.errors and out.GetNumberOfCells() == patches,
      "Uniform needs no hemispheres: MaxLevel does not count (runs within 5 MiB)")

# --- The automatic limit: 3/4 of the physical memory. ----------------------------
with open("/proc/meminfo") as mi:
    total_kib = int(re.search(r"MemTotal:\s+(\d+) kB", mi.read()).group(1))
f = vtkHemisphereRadiosity()
check(f.GetMemoryLimit() == 0 and abs(f.GetEffectiveMemoryLimit() - total_kib / 1024 * 0.75) <= 1,
      "MemoryLimit 0: the limit is 3/4 of MemTotal (%d MiB)" % f.GetEffectiveMemoryLimit())
f.SetMemoryLimit(512)
check(f.GetEffectiveMemoryLimit() == 512, "an explicit MemoryLimit is used as it is")

# --- Clamped settings: one warning listing each. ---------------------------------
requests = {"MaxLevel": (20, 8, "[0, 8]"), "Batches": (1, 2, "[2, 64]"),
            "ConvergenceThreshold": (2, 0.999, "[0, 0.999]"),
            "UniformFraction": (-1, 0, "[0, 1]"), "DefaultReflectance": (1.0, 0.999, "[0, 0.999]")}
props = {k: v[0] for k, v in requests.items()}
out, msgs, f = run(Strategy=4, **props)
clamps = [w for w in msgs.warnings if "clamped" in w]
check(len(clamps) == 1, "one warning for all clamped settings (%d)" % len(clamps))
for name, (req, used, rng) in requests.items():
    item = "%s %s -> %s %s" % (name, ("%g" % req), ("%g" % used), rng)
    check(clamps and item in clamps[0], "the warning lists '%s'" % item)
    check(getattr(f, "Get" + name)() == used, "%s is %g after the clamp" % (name, used))
check(field(out, "MaxLevel") == 8 and np.all(cell_array(out, "VisualComplexity") <= 4 ** 9),
      "the solve used the clamped MaxLevel (field MaxLevel 8)")
check(f.GetMaxLevelMinValue() == 0 and f.GetMaxLevelMaxValue() == 8
      and f.GetBatchesMinValue() == 2 and f.GetConvergenceThresholdMaxValue() == 0.999,
      "Get<name>MinValue / MaxValue still give the ranges")
for name, (req, used, rng) in requests.items():
    getattr(f, "Set" + name)(used)  # in range now: forgotten
msgs = Messages(f)
f.Update()
check(not [w for w in msgs.warnings if "clamped" in w], "in-range values again: no clamp warning")
out, msgs, f = run(ConvergenceThreshold=float("nan"))
check(msgs.errors and "ConvergenceThreshold is nan" in " ".join(msgs.errors)
      and not [w for w in msgs.warnings if "clamped" in w],
      "NaN is not clamped: an error naming the setting")
finish()
