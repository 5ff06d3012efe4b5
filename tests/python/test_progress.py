"""Progress and cancel of vtkHemisphereRadiosity (issue #5 part 5).

- UpdateProgress reports the fraction of Rays traced with a text naming the
  phase (building the scene, subdividing hemispheres, shooting rays: batch
  and iteration), at most 65536 rays apart while shooting (the poll interval
  of an abort request, so a cancel costs one interval of rays).
- SetAbortExecute(1) from a progress observer stops the solve at that poll:
  the warning counts the rays traced, none after the request; the output is
  valid (finite, energy balance to 1e-9) and marked Partial = 1.
- The partial result of a solve aborted in batch 3 of 8 is the mean of the
  two finished batches: bitwise the result of the same solve with Rays / 4
  and Batches 2 (batches have their own random streams and budgets).
No timing assertion: the bound is on rays, the unit of work.
"""
import re

import numpy as np
from vtkmodules.vtkCommonCore import vtkCommand

from hemirad import vtkCornellBoxSource, vtkHemisphereRadiosity
from testing import Messages, cell_array, check, field, finish

RAYS = 4000000
POLL = 65536

box = vtkCornellBoxSource()
box.SetResolution(8)
box.Update()
scene = box.GetOutput()


def solve(abort_at=None, **props):
    """Runs the filter; with abort_at, requests an abort at the first shooting
    progress event at or past that fraction. Returns the output, messages,
    events [(progress, text)] and the index of the request in events."""
    f = vtkHemisphereRadiosity()
    f.SetInputData(scene)
    settings = dict(Rays=RAYS, Seed=1, ConvergenceThreshold=0.0, Batches=8, Strategy=0)
    settings.update(props)
    for k, v in settings.items():
        getattr(f, "Set" + k)(v)
    events, request = [], []

    def on_progress(obj, _):
        text = obj.GetProgressText() or ""
        events.append((obj.GetProgress(), text))
        if (abort_at is not None and not request and text.startswith("Shooting rays")
                and obj.GetProgress() >= abort_at):
            request.append(len(events) - 1)
            obj.SetAbortExecute(1)

    f.AddObserver(vtkCommand.ProgressEvent, on_progress)
    msgs = Messages(f)
    f.Update()
    return f.GetOutput(), msgs, events, (request[0] if request else None)


def shooting_gaps(events):
    """Largest step, in rays, between consecutive shooting events of one batch."""
    widest = 0.0
    for (p0, t0), (p1, t1) in zip(events, events[1:]):
        b0 = re.match(r"Shooting rays: batch (\d+)", t0)
        b1 = re.match(r"Shooting rays: batch (\d+)", t1)
        if b0 and b1 and b0.group(1) == b1.group(1):
            widest = max(widest, (p1 - p0) * RAYS)
    return widest


def check_valid(out, label):
    B = cell_array(out, "Radiosity")
    check(np.isfinite(B).all() and np.isfinite(cell_array(out, "RadiosityStdError")).all()
          and (B >= 0).all(), label + ": finite, non-negative Radiosity and RadiosityStdError")
    check(field(out, "EnergyBalanceError") < 1e-9, label + ": energy balance %.2g"
          % field(out, "EnergyBalanceError"))


# --- A complete solve: phases, granularity, no abort. -----------------------
out, msgs, events, _ = solve()
texts = [t for _, t in events]
check("Building the scene" in texts and "Writing the output" in texts,
      "progress names the scene building and output phases")
shooting = [t for t in texts if t.startswith("Shooting rays")]
check(len(shooting) >= RAYS / POLL and "Shooting rays: batch 8 of 8, iteration 1" in shooting,
      "%d shooting progress events, naming batch and iteration" % len(shooting))
progress = [p for p, t in events if t]
check(all(b >= a for a, b in zip(progress, progress[1:])) and progress[-1] == 1.0,
      "progress rises monotonically to 1")
check(shooting_gaps(events) <= POLL + 1,
      "at most %d rays between progress polls (widest %.0f)" % (POLL, shooting_gaps(events)))
check(field(out, "Partial") == 0, "a complete solve has Partial = 0")

# --- Abort in batch 3 of 8. --------------------------------------------------
out, msgs, events, req = solve(abort_at=0.3)
check(req is not None, "the observer requested an abort")
requested_rays = events[req][0] * RAYS
after = [t for _, t in events[req + 1:] if t.startswith(("Shooting", "Subdivid"))]
check(not after, "no solver progress after the abort request (%d events)" % len(after))
warn = [w for w in msgs.warnings if "aborted after" in w]
traced = int(re.search(r"aborted after (\d+) of %d rays" % RAYS, warn[0]).group(1)) if warn else -1
check(len(warn) == 1 and "2 of 8 batches" in warn[0], "one warning: aborted, 2 of 8 batches")
check(0 < traced and traced - requested_rays <= 1,
      "rays traced after the abort request: %.0f (traced %d, %.0f at the request)"
      % (traced - requested_rays, traced, requested_rays))
check(field(out, "Partial") == 1 and field(out, "Converged") == 0, "Partial = 1, Converged = 0")
check_valid(out, "aborted in batch 3")
check(field(out, "TransportRays") == 2 * RAYS // 8,
      "the result uses the 2 finished batches' rays (%d)" % field(out, "TransportRays"))
two, _, _, _ = solve(Rays=RAYS // 4, Batches=2)
check(np.array_equal(cell_array(out, "Radiosity"), cell_array(two, "Radiosity"))
      and np.array_equal(cell_array(out, "RadiosityStdError"), cell_array(two, "RadiosityStdError")),
      "the partial result is bitwise the 2-batch solve of Rays/4")

# --- Abort in batch 1: the unfinished batch is all there is. -----------------
out, msgs, events, req = solve(abort_at=0.05)
warn = [w for w in msgs.warnings if "aborted after" in w]
check(len(warn) == 1 and "1 of 8 batches" in warn[0] and "unreliable" in warn[0],
      "aborted in batch 1: the warning says the error estimate is unreliable")
check(field(out, "Partial") == 1 and 0 < field(out, "TransportRays") <= events[req][0] * RAYS + 1,
      "Partial = 1; the rays of the unfinished batch, none after the request")
check_valid(out, "aborted in batch 1")

# --- A hemisphere strategy: the subdivision phase, then shooting. ------------
out, msgs, events, req = solve(abort_at=0.6, Strategy=4, MaxLevel=2, Rays=1000000)
texts = [t for _, t in events]
sub = field(out, "SubdivisionRays")
done = [p for p, t in events if t.startswith("Subdivided hemispheres")]
check("Subdividing hemispheres (VisibleSurface)" in texts and len(done) == 1
      and abs(done[0] - sub / 1e6) < 1e-12,
      "VisibleSurface: subdivision phase named, then progress = SubdivisionRays / Rays")
check(field(out, "Partial") == 1 and field(out, "SubdivisionRays") > 0, "VisibleSurface aborted: Partial")
check_valid(out, "VisibleSurface aborted")
finish()
