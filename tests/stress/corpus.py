"""The stress corpus of issue #5: awkward meshes, generated (nothing large is
committed). Each case is a vtkPolyData plus what the filter must do with it.

    pvpython tests/stress/corpus.py --list           names and descriptions
    pvpython tests/stress/corpus.py --write DIR      every case as DIR/<name>.vtp

Most cases are built on the closed unit cube (walls facing inwards), so that
"nothing escapes" and the furnace answer B = E / (1 - rho) are exact
invariants. Case fields:
  name, about      identification
  data             vtkPolyData (points in double precision)
  props            filter settings beyond the corpus defaults
  closed           no ray can leave: EscapedPower must be exactly 0
  furnace          (E, rho): every patch not in `exempt` has B = E/(1-rho)
  exempt           input cell ids excluded from the per-patch furnace check
  emitted          exact TotalEmittedPower (channel 0), when known
  warnings         substrings, each of which must appear in exactly one warning
  reject           substrings the one error must contain (the case is bad input)
  output_cells     number of output cells, when not the number of input cells
  check            extra check(out, msgs, label) for the case, or None
"""
import math
import os
import sys

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

E0, RHO0 = 1.0, 0.5  # furnace materials


class Case:
    def __init__(self, name, about, data, props=None, closed=False, furnace=None, exempt=(),
                 emitted=None, warnings=(), reject=None, output_cells=None, check=None):
        self.name, self.about, self.data = name, about, data
        self.props = props or {}
        self.closed, self.furnace, self.exempt = closed, furnace, set(exempt)
        self.emitted, self.warnings, self.reject = emitted, list(warnings), reject
        self.output_cells, self.check = output_cells, check


class Mesh:
    """Points and cells accumulated in vtkPolyData order (verts, lines, polys,
    strips), with one Emission and Reflectance value per cell."""

    def __init__(self):
        self.points = []
        self.cells = {"verts": [], "lines": [], "polys": [], "strips": []}
        self.materials = {"verts": [], "lines": [], "polys": [], "strips": []}

    def point(self, p):
        self.points.append(tuple(float(c) for c in p))
        return len(self.points) - 1

    def add(self, kind, pts, e=E0, rho=RHO0):
        """Adds a cell of new points (no sharing); returns its kind-local index."""
        ids = [self.point(p) for p in pts]
        return self.add_ids(kind, ids, e, rho)

    def add_ids(self, kind, ids, e=E0, rho=RHO0):
        self.cells[kind].append(list(ids))
        self.materials[kind].append((e, rho))
        return len(self.cells[kind]) - 1

    def cell_id(self, kind, index):
        """The vtkPolyData cell id of a kind-local index."""
        order = ["verts", "lines", "polys", "strips"]
        return sum(len(self.cells[k]) for k in order[:order.index(kind)]) + index

    def polydata(self, materials=True):
        pd = vtkPolyData()
        pts = vtkPoints()
        pts.SetDataTypeToDouble()
        pts.SetNumberOfPoints(len(self.points))
        for i, p in enumerate(self.points):
            pts.SetPoint(i, p)
        pd.SetPoints(pts)
        for kind, setter in (("verts", pd.SetVerts), ("lines", pd.SetLines),
                             ("polys", pd.SetPolys), ("strips", pd.SetStrips)):
            ca = vtkCellArray()
            for c in self.cells[kind]:
                ca.InsertNextCell(len(c), c)
            setter(ca)
        if materials:
            mats = [m for k in ("verts", "lines", "polys", "strips") for m in self.materials[k]]
            for name, col in (("Emission", 0), ("Reflectance", 1)):
                arr = numpy_to_vtk(np.array([m[col] for m in mats], dtype=float), deep=1)
                arr.SetName(name)
                pd.GetCellData().AddArray(arr)
        return pd


# The six walls of the unit cube as (origin, u, v): origin + s u + t v for s,
# t in [0, 1], listed so that u x v points into the cube.
WALLS = [
    ((0, 0, 0), (1, 0, 0), (0, 1, 0)),  # floor z=0, normal +z
    ((0, 0, 1), (0, 1, 0), (1, 0, 0)),  # ceiling z=1, normal -z
    ((0, 0, 0), (0, 0, 1), (1, 0, 0)),  # y=0, normal +y
    ((0, 1, 0), (1, 0, 0), (0, 0, 1)),  # y=1, normal -y
    ((0, 0, 0), (0, 1, 0), (0, 0, 1)),  # x=0, normal +x
    ((1, 0, 0), (0, 0, 1), (0, 1, 0)),  # x=1, normal -x
]


def wall_point(w, s, t):
    o, u, v = (np.array(a, dtype=float) for a in WALLS[w])
    return o + s * u + t * v


def wall_quads(m, w, n=1, e=E0, rho=RHO0, flip=False, s0=0.0, s1=1.0, t0=0.0, t1=1.0):
    """Wall w (or its [s0,s1]x[t0,t1] part) as n x n quads; returns local indices."""
    out = []
    for i in range(n):
        for j in range(n):
            a, b = s0 + (s1 - s0) * i / n, s0 + (s1 - s0) * (i + 1) / n
            c, d = t0 + (t1 - t0) * j / n, t0 + (t1 - t0) * (j + 1) / n
            q = [wall_point(w, a, c), wall_point(w, b, c), wall_point(w, b, d), wall_point(w, a, d)]
            out.append(m.add("polys", q[::-1] if flip else q, e, rho))
    return out


def cube(n=1, skip=(), e=E0, rho=RHO0, flip=()):
    m = Mesh()
    for w in range(6):
        if w not in skip:
            wall_quads(m, w, n, e, rho, flip=w in flip)
    return m


# --- The cases -----------------------------------------------------------------

def zero_area():
    m = cube(2, skip=[0])
    wall_quads(m, 0, 2)
    p = wall_point(0, 0.25, 0.25)
    deg = [m.add("polys", [p, p, wall_point(0, 0.5, 0.5)]),                    # repeated point
           m.add("polys", [wall_point(0, 0.1, 0.1), wall_point(0, 0.2, 0.2),
                           wall_point(0, 0.3, 0.3)]),                          # collinear
           m.add("polys", [p, p, p, p]),                                      # a point
           m.add("polys", [wall_point(0, 0.1, 0.5), wall_point(0, 0.6, 0.5),
                           wall_point(0, 0.9, 0.5), wall_point(0, 0.3, 0.5)]),   # a line
           m.add("polys", [p, wall_point(0, 0.5, 0.25)])]                     # two points
    ids = [m.cell_id("polys", i) for i in deg]

    def check(out, msgs, label, ok):
        from testing import cell_array
        B, H = cell_array(out, "Radiosity"), cell_array(out, "Irradiance")
        ok(np.all(B[ids] == E0) and np.all(H[ids] == 0.0),
           label + ": zero-area cells keep Radiosity = Emission, Irradiance 0")
    return Case("zero_area", "closed cube furnace with zero-area, collinear, point- and "
                "line-shaped cells lying on the floor", m.polydata(), closed=True,
                furnace=(E0, RHO0), exempt=ids, emitted=6.0 * E0,
                warnings=["5 cells have zero area (the first is cell %d)" % ids[0]], check=check)


def duplicate_same():
    # The floor is modelled twice, both copies facing into the cube, each
    # emitting E/2 so that the floor emits E like the other walls. The room is
    # then a furnace; the two copies share the floor's irradiance between them
    # in a way the ray tracer's tie-break decides, so only their sum is
    # E/(1-rho) (checked below) and they are exempt from the per-patch check.
    # Bidirectional transfers assume that a line drawn from either end meets
    # the same surfaces, which coincident copies break (rays from above
    # always stop at the same copy): the scene finds the copies and the
    # estimator uses plain shooting for them, with a warning naming them.
    m = cube(1, skip=[0])
    a = m.add("polys", [wall_point(0, 0, 0), wall_point(0, 1, 0), wall_point(0, 1, 1),
                        wall_point(0, 0, 1)], e=E0 / 2)
    b = m.add("polys", [wall_point(0, 0, 0), wall_point(0, 1, 0), wall_point(0, 1, 1),
                        wall_point(0, 0, 1)], e=E0 / 2)
    ids = [m.cell_id("polys", a), m.cell_id("polys", b)]

    def check(out, msgs, label, ok):
        from testing import cell_array
        B, se = cell_array(out, "Radiosity")[:, 0], cell_array(out, "RadiosityStdError")[:, 0]
        pair, bound = B[ids].sum(), FURNACE_K * se[ids].sum() + 1e-12
        ok(abs(pair - E0 / (1 - RHO0)) <= bound,
           label + ": the two copies of the floor together have B = E/(1-rho): %.4f (bound %.4f)"
           % (pair, bound))
    return Case("duplicate_same", "closed cube furnace whose floor is two coincident "
                "same-facing copies, each emitting E/2", m.polydata(), closed=True,
                warnings=["2 patches lie on another patch facing the same way"],
                furnace=(E0, RHO0), exempt=ids, emitted=6.0 * E0, check=check)


def duplicate_same_full():
    m = cube(2)
    wall_quads(m, 2, 2)  # wall y=0 twice, every copy emitting E
    return Case("duplicate_same_full", "closed cube with one wall duplicated (coincident, "
                "same facing, both copies emitting)", m.polydata(), closed=True,
                warnings=["8 patches lie on another patch facing the same way"],
                emitted=28.0 / 4 * E0)


def duplicate_opposite():
    # A wall modelled as two back-to-back faces: the outer copy faces out of
    # the cube. Rays inside must see the inner (front) face, not the outer
    # copy's back face: the room stays an exact furnace, and every ray of the
    # outer copy escapes (EscapedPower = its E x A, exactly).
    m = cube(1)
    outer = m.add("polys", [wall_point(1, 0, 0), wall_point(1, 0, 1), wall_point(1, 1, 1),
                            wall_point(1, 1, 0)])
    oid = m.cell_id("polys", outer)

    def check(out, msgs, label, ok):
        from testing import cell_array, field
        B, H = cell_array(out, "Radiosity"), cell_array(out, "Irradiance")
        esc = field(out, "EscapedPower")[0]
        ok(abs(esc - E0) <= 1e-12 and np.all(B[oid] == E0) and np.all(H[oid] == 0.0),
           label + ": the outward copy's power all escapes (%.15g W), it receives nothing" % esc)
        ok(field(out, "BackFacePower")[0] == 0.0,
           label + ": no ray inside stops on the outer copy's back face")
    return Case("duplicate_opposite", "closed cube furnace plus a back-to-back (outward) copy "
                "of its ceiling", m.polydata(), furnace=(E0, RHO0), exempt=[oid],
                emitted=7.0 * E0, check=check)


def t_junctions():
    # The floor is split into one half-quad and two quarter-quads (the corner
    # of the quarters lies on the half's edge), the ceiling 3 x 3 against 1 x 1
    # side walls: T-junctions inside a wall and along the cube's edges.
    m = Mesh()
    wall_quads(m, 0, 1, s0=0.0, s1=0.5)
    wall_quads(m, 0, 1, s0=0.5, s1=1.0, t0=0.0, t1=0.5)
    wall_quads(m, 0, 1, s0=0.5, s1=1.0, t0=0.5, t1=1.0)
    wall_quads(m, 1, 3)
    for w in (2, 3, 4, 5):
        wall_quads(m, w, 1)
    return Case("t_junctions", "closed cube furnace with T-junctions inside the floor and "
                "along the ceiling's edges", m.polydata(), closed=True, furnace=(E0, RHO0),
                emitted=6.0 * E0)


def non_manifold():
    # A partition at x = 0.5 from floor to ceiling, whose bottom and top edges
    # are shared with two floor (ceiling) quads each: three faces per edge. It
    # faces +x; its back face (towards x < 0.5) absorbs.
    m = Mesh()
    for w in (0, 1):
        wall_quads(m, w, 2)
    for w in (2, 3, 4, 5):
        wall_quads(m, w, 1)
    m.add("polys", [(0.5, 0, 0), (0.5, 1, 0), (0.5, 1, 1), (0.5, 0, 1)])
    return Case("non_manifold", "closed cube with a one-sided partition sharing edges with "
                "the floor and ceiling quads (non-manifold edges)", m.polydata(), closed=True,
                emitted=7.0 * E0)


def slivers():
    # The floor as a triangle, a sliver of aspect ratio 1e6 along its diagonal
    # and the rest; the sliver is its own patch. Rays must not leak through
    # the sliver or its neighbours' shared edges.
    m = cube(1, skip=[0])
    d = 1e-6 / math.sqrt(2.0)
    P = lambda s, t: wall_point(0, s, t)
    q = (0.5 - d, 0.5 + d)
    m.add("polys", [P(0, 0), P(1, 0), P(1, 1)])
    s = m.add("polys", [P(0, 0), P(1, 1), P(*q)])
    m.add("polys", [P(0, 0), P(*q), P(1, 1), P(0, 1)])
    # A second sliver, a free-standing one in the middle of the room.
    t = m.add("polys", [(0.2, 0.5, 0.5), (0.8, 0.5, 0.5), (0.5, 0.5, 0.5 + 6e-7)])
    return Case("slivers", "closed cube furnace whose floor contains a 1e6-aspect sliver, "
                "plus a free-standing sliver", m.polydata(), closed=True, furnace=(E0, RHO0),
                exempt=[m.cell_id("polys", s), m.cell_id("polys", t)])


def inverted_normals():
    m = cube(1, flip=range(6))
    return Case("inverted_normals", "cube with every wall facing out: all power escapes",
                m.polydata(), emitted=6.0 * E0, check=_all_escapes)


def _all_escapes(out, msgs, label, ok):
    from testing import cell_array, field
    esc, emitted = field(out, "EscapedPower")[0], field(out, "TotalEmittedPower")[0]
    B = cell_array(out, "Radiosity")
    ok(abs(esc - emitted) <= 1e-12 * emitted and np.all(B == E0),
       label + ": everything escapes (%.15g of %.15g W), B = E" % (esc, emitted))


def mixed_normals():
    m = cube(2, flip=(1, 4))
    return Case("mixed_normals", "closed cube with the ceiling and one side wall facing out",
                m.polydata(), emitted=24.0 / 4 * E0, check=_back_faces_absorb)


def _back_faces_absorb(out, msgs, label, ok):
    from testing import field
    ok(field(out, "BackFacePower")[0] > 0, label + ": light reaches back faces (BackFacePower > 0)")


def open_box():
    m = cube(2, skip=[1])
    return Case("open_box", "cube without its ceiling: rays escape", m.polydata(),
                emitted=5.0 * E0, check=_escapes_some)


def _escapes_some(out, msgs, label, ok):
    from testing import field
    esc, emitted = field(out, "EscapedPower")[0], field(out, "TotalEmittedPower")[0]
    ok(0 < esc < emitted, label + ": some power escapes (%.4g of %.4g W)" % (esc, emitted))


def high_reflectance_budget():
    m = cube(1, rho=0.999)
    return Case("rho0999_budget", "closed cube with reflectance 0.999 and a small ray budget: "
                "stops when Rays is spent, with a warning", m.polydata(), closed=True,
                props={"ConvergenceThreshold": 1e-3, "MaxIterations": 16777215},
                warnings=["the ray budget (Rays) was spent"], check=_not_converged)


def high_reflectance_iterations():
    m = cube(1, rho=0.999)
    return Case("rho0999_iterations", "closed cube with reflectance 0.999 and MaxIterations 30: "
                "stops there, with a warning", m.polydata(), closed=True,
                props={"ConvergenceThreshold": 1e-3, "MaxIterations": 30, "Rays": 200000},
                warnings=["unshot power is"], check=_stopped_at_30)


_BY_ITERATIONS = "stopped because MaxIterations (30) was reached"


def _stopped_at_30(out, msgs, label, ok):
    from testing import field
    _not_converged(out, msgs, label, ok)
    ok(field(out, "Iterations") == 30, label + ": stopped at MaxIterations (%d)"
       % field(out, "Iterations"))
    # The warning names the bound that stopped it (it used to blame Rays).
    text = " ".join(msgs.warnings)
    ok(_BY_ITERATIONS in text and "(Rays) was spent" not in text,
       label + ": the warning says MaxIterations stopped it (%s)" % text.split("stopped because")[-1:])


def _not_converged(out, msgs, label, ok):
    from testing import field
    unshot, emitted = field(out, "UnshotPower")[0], field(out, "TotalEmittedPower")[0]
    ok(field(out, "Converged") == 0 and unshot > 1e-3 * emitted,
       label + ": Converged = 0, the unshot power (%.3g of %.3g W) is reported" % (unshot, emitted))


def one_triangle():
    m = Mesh()
    m.add("polys", [(0, 0, 0), (1, 0, 0), (0, 1, 0)])
    return Case("one_triangle", "a single emitting triangle", m.polydata(), emitted=0.5 * E0,
                check=_all_escapes)


def no_emitter():
    m = cube(2, e=0.0)

    def check(out, msgs, label, ok):
        from testing import cell_array
        ok(np.all(cell_array(out, "Radiosity") == 0.0), label + ": every radiosity is 0")
    return Case("no_emitter", "closed cube where nothing emits", m.polydata(), closed=True,
                emitted=0.0, warnings=["no patch emits light"], check=check)


def empty():
    return Case("empty", "an empty vtkPolyData", vtkPolyData(), output_cells=0)


def points_only():
    m = Mesh()
    for p in [(0, 0, 0), (1, 0, 0), (0, 1, 0)]:
        m.point(p)
    return Case("points_only", "points but no cells", m.polydata(materials=False),
                output_cells=0)


def verts_and_lines_only():
    m = Mesh()
    m.add("verts", [(0, 0, 0)])
    m.add("lines", [(0, 0, 0), (1, 0, 0)])
    m.add("lines", [(0, 0, 0), (1, 0, 0), (1, 1, 0)])
    return Case("verts_and_lines_only", "only vertex and line cells: nothing to solve",
                m.polydata(), output_cells=0, emitted=0.0,
                warnings=["Ignored 1 vertex cell and 2 line cells: "])


def all_zero_area():
    m = Mesh()
    m.add("polys", [(0, 0, 0), (1, 0, 0), (2, 0, 0)])
    m.add("polys", [(0, 0, 0), (0, 0, 0), (0, 0, 0)])
    return Case("all_zero_area", "every polygon has zero area", m.polydata(), emitted=0.0,
                warnings=["2 cells have zero area (the first is cell 0)",
                          "no light enters the scene: the 2 patches that emit have zero area "
                          "(the first: cell 0)"])


def concave_and_nonplanar():
    # Floor: an L-shaped (concave) hexagon and the square it wraps. A
    # free-standing saddle quad and a folded hexagon hang in the room.
    m = cube(1, skip=[0])
    P = lambda s, t: wall_point(0, s, t)
    # Listed from (1, 0.5), which does not see the whole L: a fan from the
    # first vertex would cover part of the square too.
    m.add("polys", [P(1, 0.5), P(0.5, 0.5), P(0.5, 1), P(0, 1), P(0, 0), P(1, 0)])
    m.add("polys", [P(0.5, 0.5), P(1, 0.5), P(1, 1), P(0.5, 1)])
    m.add("polys", [(0.3, 0.3, 0.4), (0.7, 0.3, 0.6), (0.7, 0.7, 0.4), (0.3, 0.7, 0.6)], e=0.0,
          rho=0.3)
    m.add("polys", [(0.2, 0.2, 0.8), (0.5, 0.2, 0.7), (0.8, 0.2, 0.8), (0.8, 0.6, 0.8),
                    (0.5, 0.6, 0.7), (0.2, 0.6, 0.8)], e=0.0, rho=0.3)
    return Case("concave_nonplanar", "closed cube whose floor is a concave L plus a square, "
                "with a saddle quad and a folded hexagon inside (the L's area, 0.75, shows in "
                "the emitted power)", m.polydata(), closed=True, emitted=6.0 * E0)


def strips():
    # Every wall a triangle strip (one 2 x 2 grid of triangles, two strips of 4).
    m = Mesh()
    for w in range(6):
        for row in range(2):
            ids = []
            for k in range(3):
                ids.append(m.point(wall_point(w, k / 2, row / 2)))
                ids.append(m.point(wall_point(w, k / 2, (row + 1) / 2)))
            # A strip's first triangle (a, b, c) = (s0t0, s0t1, s1t0): its
            # normal is -(u x v); reverse the pairs to face into the cube.
            ids = [ids[i ^ 1] for i in range(len(ids))]
            m.add_ids("strips", ids)
    return Case("strips", "closed cube furnace made of triangle strips", m.polydata(),
                closed=True, furnace=(E0, RHO0), emitted=6.0 * E0)


def verts_lines_mixed():
    m = cube(2)
    for k in range(12):
        m.add("verts", [(0.1 * k, 0.5, 0.5)], e=3.0, rho=0.9)
    for k in range(3):
        m.add("lines", [(0, 0, 0), (1, 1, 1), (0.5, 0.2, 0.1)][: 2 + k % 2], e=5.0, rho=0.9)
    poly = vtkCellArray()
    pd = m.polydata()
    # One polyvertex cell among the verts.
    verts = pd.GetVerts()
    verts.InsertNextCell(3, [0, 1, 2])
    e = pd.GetCellData().GetArray("Emission")
    r = pd.GetCellData().GetArray("Reflectance")
    # The new vertex cell sits before the lines in cell-id order: rebuild the
    # arrays so that every cell has a value (verts 13, lines 3, polys 24).
    em = [3.0] * 13 + [5.0] * 3 + [E0] * 24
    rh = [0.9] * 16 + [RHO0] * 24
    for arr, vals in ((e, em), (r, rh)):
        arr.SetNumberOfTuples(len(vals))
        for i, v in enumerate(vals):
            arr.SetValue(i, v)

    def check(out, msgs, label, ok):
        from testing import cell_array
        ok(np.all(cell_array(out, "Emission") == E0) and np.all(cell_array(out, "Reflectance") == RHO0),
           label + ": the output's cell data are the polygons' (verts and lines dropped)")
    return Case("verts_lines_mixed", "closed cube furnace with 13 vertex and 3 line cells mixed in",
                pd, closed=True, furnace=(E0, RHO0), emitted=6.0 * E0, output_cells=24,
                warnings=["Ignored 13 vertex cells and 3 line cells: "], check=check)


def bad_point_id():
    m = cube(1)
    pd = m.polydata()
    pd.GetPolys().InsertNextCell(4, [0, 1, 2, 1 << 40])
    for name, v in (("Emission", E0), ("Reflectance", RHO0)):
        pd.GetCellData().GetArray(name).InsertNextValue(v)
    return Case("bad_point_id", "a quad referring to point 2^40 of 24 (read before it was "
                "checked: a crash)", pd, reject=["cell 6", "point %d" % (1 << 40), "24 points"])


def bad_triangle_point_id():
    m = cube(1)
    pd = m.polydata()
    pd.GetPolys().InsertNextCell(3, [0, 1, (1 << 32) + 5])
    for name, v in (("Emission", E0), ("Reflectance", RHO0)):
        pd.GetCellData().GetArray(name).InsertNextValue(v)
    return Case("bad_triangle_point_id", "a triangle referring to point 2^32 + 5 of 24 (was "
                "truncated to point 5 and accepted)", pd,
                reject=["cell 6", "point %d" % ((1 << 32) + 5), "24 points"])


def many_ignored():
    # 1000 zero-area cells and 500 vertex cells: one warning for each kind.
    m = cube(1)
    for k in range(1000):
        m.add("polys", [(0.001 * k, 0.5, 0.5)] * 3)
    for k in range(500):
        m.add("verts", [(0.5, 0.5, 0.001 * k)])
    return Case("many_ignored", "a closed cube with 1000 zero-area cells and 500 vertex cells",
                m.polydata(), closed=True, furnace=(E0, RHO0),
                exempt=range(500 + 6, 500 + 6 + 1000), output_cells=1006,
                warnings=["Ignored 500 vertex cells: ", "1000 cells have zero area"])


def one_of_each():
    # One line cell and one zero-area cell: the counts in the singular.
    m = cube(1)
    m.add("lines", [(0.2, 0.2, 0.2), (0.8, 0.8, 0.8)])
    deg = m.add("polys", [(0.5, 0.5, 0.0)] * 3)
    ids = [m.cell_id("polys", deg)]
    return Case("one_of_each", "a closed cube with one line cell and one zero-area cell",
                m.polydata(), closed=True, furnace=(E0, RHO0), exempt=ids, output_cells=7,
                warnings=["Ignored 1 line cell: ",
                          "1 cell has zero area (cell %d); it takes no part" % ids[0]])


def transformed(pd, scale=1.0, shift=0.0):
    """A deep copy of pd with double-precision points p * scale + shift."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    out = vtkPolyData()
    out.DeepCopy(pd)
    if pd.GetPoints() is None or pd.GetNumberOfPoints() == 0:
        return out
    p = vtk_to_numpy(pd.GetPoints().GetData()).astype(float) * scale + shift
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    pts.SetData(numpy_to_vtk(p, deep=1))
    out.SetPoints(pts)
    return out


# The transforms every closed furnace case is also solved under (issue #5:
# millimetres to kilometres and far from the origin); (name, scale, shift).
TRANSFORMS = [("x1e-6", 1e-6, 0.0), ("x1e6", 1e6, 0.0), ("+1e6", 1.0, 1e6)]

FURNACE_K = 7.0  # see test_corpus.py: per-patch bound in standard errors

CASES = [zero_area, duplicate_same, duplicate_same_full, duplicate_opposite, t_junctions,
         non_manifold, slivers, inverted_normals, mixed_normals, open_box,
         high_reflectance_budget, high_reflectance_iterations, one_triangle, no_emitter, empty,
         points_only, verts_and_lines_only, all_zero_area, concave_and_nonplanar, strips,
         verts_lines_mixed, bad_point_id, bad_triangle_point_id, many_ignored, one_of_each]


def cases():
    return [make() for make in CASES]


def main(argv):
    if "--list" in argv:
        for c in cases():
            print("%-24s %s" % (c.name, c.about))
        return 0
    if "--write" in argv:
        from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
        out = argv[argv.index("--write") + 1]
        os.makedirs(out, exist_ok=True)
        for c in cases():
            w = vtkXMLPolyDataWriter()
            w.SetFileName(os.path.join(out, c.name + ".vtp"))
            w.SetInputData(c.data)
            w.SetDataModeToBinary()
            w.Write()
            print("wrote", w.GetFileName())
        return 0
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
