"""Shared pieces of the stress tests: the strategy configurations, one solve,
and the invariants every solve must satisfy."""
import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

from hemirad import vtkHemisphereRadiosity
from testing import Messages, check, field

# Every strategy; Regular and Adaptive where the subdivision changes the
# criterion (the density criteria; the visible-surface ones always refine
# adaptively).
CONFIGS = [("Uniform", 0, 1), ("LocalDensity", 1, 0), ("LocalDensity", 1, 1),
           ("GlobalDensity", 2, 0), ("GlobalDensity", 2, 1), ("GlobalDensityDynamic", 3, 0),
           ("GlobalDensityDynamic", 3, 1), ("VisibleSurface", 4, 1),
           ("VisibleSurfaceNeighbours", 5, 1), ("VisibleSurfaceDynamic", 6, 1), ("Auto", 7, 1)]


def config_label(cfg):
    name, _, sub = cfg
    if name.startswith(("LocalDensity", "GlobalDensity")):
        return "%s/%s" % (name, ("Regular", "Adaptive")[sub])
    return name


# Small solves: the corpus is about robustness, not accuracy.
DEFAULTS = {"Rays": 20000, "Batches": 8, "MaxLevel": 2, "Seed": 1, "ConvergenceThreshold": 1e-4}


def solve(data, cfg=CONFIGS[0], **props):
    f = vtkHemisphereRadiosity()
    f.SetInputData(data)
    f.SetStrategy(cfg[1])
    f.SetSubdivision(cfg[2])
    f.SetGlyphCount(2)
    settings = dict(DEFAULTS)
    settings.update(props)
    for k, v in settings.items():
        getattr(f, "Set" + k)(v)
    msgs = Messages(f)
    f.Update()
    out = f.GetOutput()
    glyphs = f.GetOutput(1)
    return out, glyphs, msgs


def nonfinite_arrays(data):
    """Names of the numeric arrays (cell, point, field data) or points with a NaN or Inf."""
    bad = []
    pts = data.GetPoints()
    if pts is not None and pts.GetNumberOfPoints() and not np.isfinite(vtk_to_numpy(pts.GetData())).all():
        bad.append("points")
    for kind, attrs in (("cell", data.GetCellData()), ("point", data.GetPointData()),
                        ("field", data.GetFieldData())):
        for i in range(attrs.GetNumberOfArrays()):
            a = attrs.GetArray(i)  # None for string arrays
            if a is None or a.GetNumberOfTuples() == 0:
                continue
            if not np.isfinite(vtk_to_numpy(a).astype(float)).all():
                bad.append("%s array %s" % (kind, a.GetName()))
    return bad


def check_balance(out, label, ok=check):
    """emitted + gathering surplus = absorbed + escaped + unshot per channel,
    to 1e-9 relative, recomputed from the field data, and EnergyBalanceError
    below 1e-9 (the surplus is 0 for Shooting; README, Energy)."""
    emitted = np.array(field(out, "TotalEmittedPower")) + np.array(field(out, "GatheringSurplusPower"))
    parts = sum(np.array(field(out, n)) for n in ("AbsorbedPower", "EscapedPower", "UnshotPower"))
    err = field(out, "EnergyBalanceError")
    scale = max(emitted.max(), 1e-300)
    ok(err < 1e-9 and np.abs(emitted - parts).max() <= 1e-9 * scale
       and (emitted.max() > 0 or err == 0.0),
       "%s: energy balance (EnergyBalanceError %.2g, recomputed %.2g)"
       % (label, err, np.abs(emitted - parts).max() / scale))


def check_messages(msgs, label, ok=check):
    """No error; every warning said once (counted, never repeated per cell)."""
    ok(not msgs.errors, "%s: no error %s" % (label, msgs.errors[:1]))
    texts = [w.split("): ", 1)[-1] for w in msgs.warnings]
    ok(len(texts) == len(set(texts)) and len(texts) <= 4,
       "%s: %d distinct warnings, none repeated" % (label, len(texts)))


def check_finite(out, glyphs, label, ok=check):
    bad = nonfinite_arrays(out) + ["port 1 " + b for b in nonfinite_arrays(glyphs)]
    ok(not bad, "%s: no NaN or Inf on either port %s" % (label, bad))
