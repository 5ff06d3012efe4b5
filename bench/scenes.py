"""Benchmark scenes, generated reproducibly (sizes as parameters).

Every scene is a vtkPolyData of quads (or triangles) with cell arrays
Reflectance (RGB), Emission (RGB) and SurfaceId. Quads are given as
(p0, p1, p3): the parallelogram p0, p1, p1 + p3 - p0, p3, whose front face
(the side it shoots from and receives on) is along (p1 - p0) x (p3 - p0).

    furnace(m)            closed cube, E = 1 and rho = 0.5 everywhere: B = 2 exactly
    sphere(n)             inside a faceted sphere, a lit cap (reference solver)
    cornell(r)            the Cornell box at resolution r (vtkCornellBoxSource)
    wall_clutter()        the paper's figure 5: a wall hiding a cluster of small faces
    flat_wall_vs_clutter  the paper's figure 10: one flat subdivided wall on one side,
                          many small surfaces on the other
    room_opening()        a room with a window; clutter and sky behind it
    open_scene()          a large ground under a light panel, open to the sky, with a
                          small detailed cluster in the middle
"""
import math

import numpy as np
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

WHITE = (0.7, 0.7, 0.7)
BLACK = (0.0, 0.0, 0.0)


def polys_scene(polys):
    """vtkPolyData from (corner list, rho, emission, surface id) tuples."""
    pd = vtkPolyData()
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    cells = vtkCellArray()
    rho, emi, sid = vtkDoubleArray(), vtkDoubleArray(), vtkDoubleArray()
    for a, name in ((rho, "Reflectance"), (emi, "Emission"), (sid, "SurfaceId")):
        a.SetName(name)
    rho.SetNumberOfComponents(3)
    emi.SetNumberOfComponents(3)
    for corners, r, e, s in polys:
        ids = [pts.InsertNextPoint(*c) for c in corners]
        cells.InsertNextCell(len(ids), ids)
        rho.InsertNextTuple3(*r)
        emi.InsertNextTuple3(*e)
        sid.InsertNextValue(s)
    pd.SetPoints(pts)
    pd.SetPolys(cells)
    for a in (rho, emi, sid):
        pd.GetCellData().AddArray(a)
    return pd



def grid(p0, p1, p3, m, n=None):
    """m x n quads spanning the parallelogram (p0, p1, p3) (see the module doc)."""
    n = m if n is None else n
    p0, p1, p3 = map(np.asarray, (p0, p1, p3))
    u, v = (p1 - p0) / m, (p3 - p0) / n
    for j in range(n):
        for i in range(m):
            a = p0 + i * u + j * v
            yield [tuple(a), tuple(a + u), tuple(a + u + v), tuple(a + v)]


def room_walls(size):
    """The six walls of the cube [0, size]^3, front faces inwards."""
    s = size
    return [
        ((0, 0, 0), (0, 0, s), (s, 0, 0)),  # floor y = 0
        ((0, s, 0), (s, s, 0), (0, s, s)),  # ceiling y = s
        ((0, 0, s), (0, s, s), (s, 0, s)),  # back z = s
        ((0, 0, 0), (s, 0, 0), (0, s, 0)),  # front z = 0
        ((0, 0, 0), (0, s, 0), (0, 0, s)),  # left x = 0
        ((s, 0, 0), (s, 0, s), (s, s, 0)),  # right x = s
    ]


def box_faces(lo, hi, bottom=False):
    """The faces of the box [lo, hi] as (p0, p1, p3), front faces outwards;
    no bottom face (y = lo.y) unless asked."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    faces = [
        ((x0, y1, z0), (x0, y1, z1), (x1, y1, z0)),  # top +y
        ((x1, y0, z0), (x1, y1, z0), (x1, y0, z1)),  # +x
        ((x0, y0, z0), (x0, y0, z1), (x0, y1, z0)),  # -x
        ((x0, y0, z1), (x1, y0, z1), (x0, y1, z1)),  # +z
        ((x0, y0, z0), (x0, y1, z0), (x1, y0, z0)),  # -z
    ]
    if bottom:
        faces.append(((x0, y0, z0), (x1, y0, z0), (x0, y0, z1)))  # -y
    return faces


def light_panel(x0, x1, z0, z1, y, m, emission):
    """A ceiling light facing down (-y)."""
    return [(q, (0.78,) * 3, emission, None) for q in grid((x0, y, z0), (x1, y, z0), (x0, y, z1), m)]


class _Builder:
    """Collects polygons; surface ids are given out in order."""

    def __init__(self):
        self.polys, self.next_id = [], 0

    def surface(self, quads, rho=WHITE, emission=BLACK):
        sid = self.next_id
        self.next_id += 1
        for q in quads:
            self.polys.append((q, rho, emission, sid))
        return sid

    def build(self):
        return polys_scene(self.polys)


def furnace(m=8, rho=0.5, emission=1.0):
    """Closed cube, m x m patches a face, uniform E and rho: B = E / (1 - rho)."""
    b = _Builder()
    for p0, p1, p3 in room_walls(1.0):
        b.surface(grid(p0, p1, p3, m), (rho,) * 3, (emission,) * 3)
    return b.build()


def sphere(theta=24, phi=12, rho=0.6, emission=5.0):
    """Inside a faceted unit sphere (front faces inwards); the cap above
    y = 0.8 emits. Every form factor of an ideal sphere is A_j / A, so B
    is nearly E_i + rho Ebar / (1 - rho); the facets make the reference
    solver the judge."""
    b = _Builder()
    tris = []
    for j in range(phi):
        t0, t1 = math.pi * j / phi, math.pi * (j + 1) / phi
        for i in range(theta):
            p0, p1 = 2 * math.pi * i / theta, 2 * math.pi * (i + 1) / theta

            def pt(t, p):
                return (math.sin(t) * math.cos(p), math.cos(t), math.sin(t) * math.sin(p))

            a, bq, c, d = pt(t0, p0), pt(t0, p1), pt(t1, p1), pt(t1, p0)
            # Seen from inside (the centre), a -> d -> c -> b is counter-clockwise.
            if j > 0:
                tris.append([a, d, bq])
            if j < phi - 1:
                tris.append([d, c, bq])
    for t in tris:
        cy = sum(p[1] for p in t) / 3
        e = (emission,) * 3 if cy > 0.8 else BLACK
        b.polys.append((t, (rho,) * 3, e, 0 if cy > 0.8 else 1))
    return b.build()


def cornell(resolution=4):
    from hemirad import pipeline
    return pipeline.cornell_box(resolution)


def wall_clutter(m=6, clutter=6):
    """The paper's figure 5 in a room: a light on the ceiling, a wall in the
    middle of the floor hiding a cluster of small faces behind it."""
    b = _Builder()
    for p0, p1, p3 in room_walls(2.0):
        b.surface(grid(p0, p1, p3, m))
    lid = b.surface([])
    b.polys += [(q, r, (20.0,) * 3, lid) for q, r, _, _ in light_panel(0.8, 1.2, 0.2, 0.6, 1.999, 2, None)]
    # The wall across the room at z = 1, both faces, 1.2 high.
    for p0, p1, p3 in (((0.2, 0, 1.0), (0.2, 1.2, 1.0), (1.8, 0, 1.0)),
                       ((0.2, 0, 1.0), (1.8, 0, 1.0), (0.2, 1.2, 1.0))):
        b.surface(grid(p0, p1, p3, m))
    # Clutter behind the wall: small squares facing up, each its own surface.
    for j in range(clutter):
        for i in range(clutter):
            x, z, y = 0.4 + i * 0.2, 1.2 + j * 0.12, 0.05 + 0.1 * ((i + j) % 3)
            b.surface([[(x, y, z), (x, y, z + 0.08), (x + 0.15, y, z + 0.08), (x + 0.15, y, z)]],
                      (0.6, 0.5, 0.4))
    return b.build()


def flat_wall_vs_clutter(m=4, panel=6, cubes=6):
    """The paper's figure 10: seen from the floor, one side of the room holds
    a flat panel divided into panel x panel patches (one surface), the other
    a rack of cubes x cubes small cubes (each face its own surface). Both
    regions show many patches; only the second is visually complex."""
    b = _Builder()
    for p0, p1, p3 in room_walls(2.0):
        b.surface(grid(p0, p1, p3, m))
    lid = b.surface([])
    b.polys += [(q, r, (20.0,) * 3, lid) for q, r, _, _ in light_panel(0.8, 1.2, 0.8, 1.2, 1.999, 2, None)]
    # The flat panel at x = 0.3, facing +x, 1.2 x 1.2.
    b.surface(grid((0.3, 0.4, 0.4), (0.3, 1.6, 0.4), (0.3, 0.4, 1.6), panel), (0.6, 0.6, 0.6))
    # The rack near x = 1.7: cubes of 0.1 on a 0.2 grid in the plane x = 1.65.
    for j in range(cubes):
        for i in range(cubes):
            y, z = 0.4 + j * 0.2, 0.4 + i * 0.2
            for f in box_faces((1.6, y, z), (1.7, y + 0.1, z + 0.1), bottom=True):
                b.surface(grid(*f, 1), (0.5, 0.45, 0.4))
    return b.build()


def room_opening(m=6, boxes=3):
    """A lit room whose front wall (z = 0) has a window of 2 x 2 of its m x m
    cells; outside, a ground strip with boxes x boxes small boxes, and beyond
    them the sky (rays that leave are lost)."""
    b = _Builder()
    s = 2.0
    for k, (p0, p1, p3) in enumerate(room_walls(s)):
        quads = list(grid(p0, p1, p3, m))
        if k == 3:  # the front wall: drop the window cells
            lo, hi = m // 2 - 1, m // 2 + 1
            quads = [q for idx, q in enumerate(quads)
                     if not (lo <= idx % m < hi and lo <= idx // m < hi)]
        b.surface(quads)
    lid = b.surface([])
    b.polys += [(q, r, (20.0,) * 3, lid) for q, r, _, _ in light_panel(0.8, 1.2, 0.8, 1.2, 1.999, 2, None)]
    # Outside: ground 2 x 1 in front of the window (y = 0.6, under the sill), facing up.
    b.surface(grid((0, 0.6, -1.0), (0, 0.6, 0), (2, 0.6, -1.0), 2, 4), (0.5, 0.5, 0.5))
    for j in range(boxes):
        for i in range(boxes):
            x, z = 0.7 + i * 0.25, -0.8 + j * 0.25
            for f in box_faces((x, 0.6, z), (x + 0.12, 0.72 + 0.06 * ((i + j) % 2), z + 0.12)):
                b.surface(grid(*f, 1), (0.6, 0.4, 0.3))
    return b.build()


def open_scene(ground=12, cluster=4):
    """A 10 x 10 ground under a 2 x 2 light panel at height 4, open to the
    sky; a 1 x 2 x 1 block and a cluster of cluster x cluster small boxes
    (0.2) stand in the middle. Most of every hemisphere is sky."""
    b = _Builder()
    b.surface(grid((-5, 0, -5), (-5, 0, 5), (5, 0, -5), ground), (0.5, 0.5, 0.5))
    lid = b.surface([])
    b.polys += [(q, r, (10.0,) * 3, lid) for q, r, _, _ in light_panel(-1, 1, -1, 1, 4.0, 2, None)]
    for f in box_faces((1.5, 0, -0.5), (2.5, 2.0, 0.5)):
        b.surface(grid(*f, 2))
    for j in range(cluster):
        for i in range(cluster):
            x, z = -1.0 + i * 0.3, -0.6 + j * 0.3
            for f in box_faces((x, 0, z), (x + 0.2, 0.2 + 0.1 * ((i * j) % 3), z + 0.2)):
                b.surface(grid(*f, 1), (0.6, 0.5, 0.4))
    return b.build()


# (name, builder, analytic radiosity or None) in benchmark order.
def all_scenes(quick):
    if quick:
        return [("furnace_4", lambda: furnace(4), 2.0), ("cornell_r4", lambda: cornell(4), None)]
    return [
        ("furnace_8", lambda: furnace(8), 2.0),
        ("sphere", sphere, None),
        ("cornell_r2", lambda: cornell(2), None),
        ("cornell_r4", lambda: cornell(4), None),
        ("wall_clutter", wall_clutter, None),
        ("flat_wall_vs_clutter", flat_wall_vs_clutter, None),
        ("room_opening", room_opening, None),
        ("open_scene", open_scene, None),
    ]
