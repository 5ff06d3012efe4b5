"""Every case of the stress corpus (corpus.py) through vtkHemisphereRadiosity
with every strategy: no crash, no hang (ctest TIMEOUT), no NaN or Inf on
either output port, energy balance to 1e-9, no leak from closed scenes, the
furnace answer where it is exact (also at 1e-6 and 1e6 times the size and
1e6 from the origin), and messages said once; then again two-sided (generic
invariants only).

    pvpython tests/stress/test_corpus.py [case-name ...]

Furnace bound. In a closed scene where every patch has emission E and
reflectance rho, B = E/(1-rho) exactly. The filter's B is the mean of
`Batches` independent batch estimates and RadiosityStdError (SE) their
standard error, so (B - E/(1-rho)) / SE is Student-t with Batches-1 degrees
of freedom. With 32 batches, P(|t_31| > 7) ~ 7e-8 per patch, so over the
~3000 patch x strategy checks of the corpus a false failure has a
probability below 3e-4 (for this fixed seed the outcome is deterministic).
The solve stops with unshot power U (at most ConvergenceThreshold x emitted);
had it been shot, patch i would have received at most U/(1-rho) more, i.e.
B_i would be higher by at most rho U / ((1-rho) A_i): that one-sided bias is
added to the bound.
"""
import sys

import numpy as np

import corpus
from stress import CONFIGS, check_balance, check_finite, check_messages, config_label, solve
from testing import cell_array, check, field, finish

FURNACE_BATCHES, FURNACE_RAYS = 32, 64000


def cell_areas(pd):
    """Area of every polygon / strip cell of a vtkPolyData (Newell / triangle sums)."""
    pts = np.array([pd.GetPoint(i) for i in range(pd.GetNumberOfPoints())])
    areas = []
    for c in range(pd.GetNumberOfCells()):
        cell = pd.GetCell(c)
        ids = [cell.GetPointId(k) for k in range(cell.GetNumberOfPoints())]
        if cell.GetCellType() == 6:  # VTK_TRIANGLE_STRIP
            a = sum(0.5 * np.linalg.norm(np.cross(pts[ids[k + 1]] - pts[ids[k]],
                                                  pts[ids[k + 2]] - pts[ids[k]]))
                    for k in range(len(ids) - 2))
        else:
            p = pts[ids]
            a = 0.5 * np.linalg.norm(np.cross(p, np.roll(p, -1, axis=0)).sum(axis=0))
        areas.append(a)
    return np.array(areas)


def run_case(case, transform=None):
    if transform is not None:
        name, scale, shift = transform
        case.name = "%s %s" % (case.name, name)
        case.data = corpus.transformed(case.data, scale, shift)
        if case.emitted is not None:
            case.emitted *= scale * scale
    if case.reject is not None:
        out, glyphs, msgs = solve(case.data)
        text = " ".join(msgs.errors)
        check(len(msgs.errors) == 1 and all(n in text for n in case.reject),
              "%s: one error naming %s (got: %s)" % (case.name, ", ".join(case.reject),
                                                     text.strip().splitlines()[-1:]))
        check(out.GetNumberOfCells() == 0, "%s: rejected, no output cells" % case.name)
        return
    props = dict(case.props)
    if case.furnace:
        props.setdefault("Batches", FURNACE_BATCHES)
        props.setdefault("Rays", FURNACE_RAYS)
    expected_cells = case.output_cells
    if expected_cells is None:
        expected_cells = case.data.GetNumberOfCells()
    for cfg in CONFIGS:
        label = "%s [%s]" % (case.name, config_label(cfg))
        out, glyphs, msgs = solve(case.data, cfg, **props)
        check_messages(msgs, label)
        check(out.GetNumberOfCells() == expected_cells,
              "%s: %d output cells" % (label, out.GetNumberOfCells()))
        check_finite(out, glyphs, label)
        if expected_cells == 0:
            for w in case.warnings:
                check(sum(w in m for m in msgs.warnings) == 1, "%s: one warning '%s' (%s)"
                      % (label, w, msgs.warnings))
            continue
        check_balance(out, label)
        check(field(out, "Strategy") == cfg[0], "%s: Strategy field" % label)
        for w in case.warnings:
            check(sum(w in m for m in msgs.warnings) == 1,
                  "%s: one warning '%s' (%s)" % (label, w, [m.split("): ", 1)[-1] for m in msgs.warnings]))
        if case.closed:
            check(field(out, "EscapedPower") == [0.0, 0.0, 0.0],
                  "%s: closed, nothing escapes (%s)" % (label, field(out, "EscapedPower")))
        if case.emitted is not None:
            got = field(out, "TotalEmittedPower")[0]
            check(abs(got - case.emitted) <= 1e-12 * max(1.0, case.emitted),
                  "%s: emitted power %.15g = %.15g" % (label, got, case.emitted))
        if case.furnace:
            check_furnace(case, out, label)
        if case.check:
            case.check(out, msgs, label, check)


def check_furnace(case, out, label):
    E, rho = case.furnace
    expected = E / (1 - rho)
    B, se = cell_array(out, "Radiosity"), cell_array(out, "RadiosityStdError")
    # Input cell id of every output cell: polygons and strips in input order.
    nd = case.data.GetNumberOfVerts() + case.data.GetNumberOfLines()
    ids = np.arange(out.GetNumberOfCells()) + nd
    keep = np.array([i not in case.exempt for i in ids])
    unshot = sum(field(out, "UnshotPower"))
    with np.errstate(divide="ignore"):
        bias = rho * unshot / ((1 - rho) * cell_areas(out))
    dev = np.abs(B - expected)
    bound = corpus.FURNACE_K * se + bias[:, None]
    worst = (dev / np.maximum(bound, 1e-300))[keep].max()
    check((dev[keep] <= bound[keep]).all(),
          "%s: furnace B = %.3g within %.0f SE on %d patches (worst %.2f of the bound)"
          % (label, expected, corpus.FURNACE_K, keep.sum(), worst))


def run_two_sided(case):
    """TwoSided: every face emits and receives, so the one-sided answers do
    not apply; the generic invariants do."""
    props = dict(case.props, TwoSided=True)
    for cfg in CONFIGS:
        label = "%s two-sided [%s]" % (case.name, config_label(cfg))
        out, glyphs, msgs = solve(case.data, cfg, **props)
        check_messages(msgs, label)
        check_finite(out, glyphs, label)
        if out.GetNumberOfCells():
            check_balance(out, label)


names = sys.argv[1:]
for make in corpus.CASES:
    case = make()
    if names and case.name not in names:
        continue
    run_case(case)
    if case.reject is None:
        run_two_sided(case)
    # The closed furnaces again at 1e-6 and 1e6 times the size and 1e6 away
    # from the origin: still closed, still B = E/(1-rho) (an exitance, W/m^2,
    # does not change with the unit of length), emitted power times scale^2.
    if case.furnace and case.closed:
        for transform in corpus.TRANSFORMS:
            run_case(make(), transform)
finish()
