"""Smooth shading (vtkRadiositySmoothShading, the filter's SmoothShading and
CreaseAngle): point data Radiosity and RadiosityColor that interpolate within
a surface, never across surfaces or creases; cell data unchanged."""
import numpy as np

from hemirad import vtkCornellBoxSource, vtkHemisphereRadiosity, vtkRadiositySmoothShading
from testing import check, finish, polydata
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkFiltersCore import vtkCleanPolyData


def point_array(data, name):
    a = data.GetPointData().GetArray(name)
    return None if a is None else vtk_to_numpy(a).reshape(data.GetNumberOfPoints(), -1)


def cells_of(data):
    return [[data.GetCell(c).GetPointId(k) for k in range(data.GetCell(c).GetNumberOfPoints())]
            for c in range(data.GetNumberOfCells())]


def add_cell_array(data, name, values, dtype=float):
    a = numpy_to_vtk(np.asarray(values, dtype=dtype), deep=1)
    a.SetName(name)
    data.GetCellData().AddArray(a)


def smooth(data, angle):
    s = vtkRadiositySmoothShading()
    s.SetInputData(data)
    s.SetCreaseAngle(angle)
    s.Update()
    return s.GetOutput()


def solve(source, smooth_on=True, angle=30.0):
    f = vtkHemisphereRadiosity()
    f.SetInputConnection(source.GetOutputPort())
    f.SetRays(200000)
    f.SetSeed(3)
    f.SetSmoothShading(smooth_on)
    f.SetCreaseAngle(angle)
    f.Update()
    out = f.GetOutput()
    out.GetPointData()  # keep the output alive beyond the filter
    return out, f


def grid(n, z=0.0, flip=False):
    """An n x n grid of unit quads in the plane z, points shared."""
    pts = [(i, j, z) for j in range(n + 1) for i in range(n + 1)]
    quads = []
    for j in range(n):
        for i in range(n):
            q = [j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1,
                 (j + 1) * (n + 1) + i]
            quads.append(q[::-1] if flip else q)
    return pts, quads


# --- A flat plane: every interior point is the mean of its four cells, no split. ---
pts, quads = grid(4)
plane = polydata(pts, quads)
values = np.array([[float(c), 2.0 * c, 0.5] for c in range(16)])
add_cell_array(plane, "Radiosity", values)
add_cell_array(plane, "SurfaceId", np.zeros(16), dtype=np.int32)
out = smooth(plane, 30.0)
b = point_array(out, "Radiosity")
check(out.GetNumberOfPoints() == 25 and cells_of(out) == cells_of(plane),
      "a flat plane: no point split, the cells' points as they were")
centre = 2 * 5 + 2  # the point shared by cells 5, 6, 9, 10
check(np.allclose(b[centre], values[[5, 6, 9, 10]].mean(0)),
      "a flat plane: an interior point is the mean of its four cells (%s)" % b[centre])
check(np.allclose(b[0], values[0]) and len({tuple(x) for x in b}) > 16,
      "a flat plane: a corner takes its one cell, and the points interpolate (%d values, "
      "more than the 16 cells')" % len({tuple(x) for x in b}))
ids = point_array(out, "OriginalPointIds")
check(ids is not None and ids.ravel().tolist() == list(range(25)), "OriginalPointIds: 0..24")
# Area weighting: a cell of 3 times the area weighs 3 times.
tri = polydata([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 3, 0), (3, 0, 0)],
               [(0, 1, 2), (0, 2, 3), (1, 4, 2)])
add_cell_array(tri, "Radiosity", [[1, 1, 1], [3, 3, 3], [5, 5, 5]])
add_cell_array(tri, "SurfaceId", [0, 0, 0], dtype=np.int32)
areas = np.array([0.5, 1.5, 1.0])
got = point_array(smooth(tri, 30.0), "Radiosity")[2, 0]
check(abs(got - (areas @ [1, 3, 5]) / areas.sum()) < 1e-12,
      "the point shared by three cells: their area-weighted mean (%.6f)" % got)

# --- A cube of one surface, 2 x 2 quads a face, points shared: creases split. ---
faces = []
cube_pts = {}


def pid(p):
    return cube_pts.setdefault(p, len(cube_pts))


for axis in range(3):
    for side in (0, 2):
        for a in range(2):
            for c in range(2):
                corner = [[a, c], [a + 1, c], [a + 1, c + 1], [a, c + 1]]
                quad = []
                for u, v in corner:
                    p = [0, 0, 0]
                    p[axis], p[(axis + 1) % 3], p[(axis + 2) % 3] = side, u, v
                    quad.append(pid(tuple(p)))
                faces.append(quad if side == 2 else quad[::-1])  # outward normals
cube = polydata(sorted(cube_pts, key=cube_pts.get), faces)
add_cell_array(cube, "Radiosity", [[float(i), 0, 0] for i in range(24)])
add_cell_array(cube, "SurfaceId", np.zeros(24), dtype=np.int32)
check(cube.GetNumberOfPoints() == 26, "the cube has 26 shared points")
sharp = smooth(cube, 30.0)
orig = point_array(sharp, "OriginalPointIds").ravel()
copies = np.bincount(orig, minlength=26)
corners = [cube_pts[p] for p in cube_pts if all(x in (0, 2) for x in p)]
check(sharp.GetNumberOfPoints() == 54 and all(copies[c] == 3 for c in corners),
      "CreaseAngle 30: every corner split in 3, every edge point in 2 (54 points, got %d)"
      % sharp.GetNumberOfPoints())
check(all(len({sharp.GetCell(c).GetPointId(k) for c in range(24) for k in range(4)
               if orig[sharp.GetCell(c).GetPointId(k)] == p}) == copies[p] for p in range(26)),
      "each copy of a point serves one face")
check(smooth(cube, 100.0).GetNumberOfPoints() == 26, "CreaseAngle 100: a cube's edges are smooth")
tiled = smooth(cube, 30.0)
check(np.array_equal(vtk_to_numpy(tiled.GetCellData().GetArray("Radiosity")),
                     vtk_to_numpy(cube.GetCellData().GetArray("Radiosity"))),
      "the cube's cell data is the input's")

# --- Two surfaces meeting on a shared edge: their values never mix. ---
pts, quads = grid(2)
two = polydata(pts, quads)
add_cell_array(two, "Radiosity", [[1, 0, 0], [1, 0, 0], [0, 1, 0], [0, 1, 0]])
add_cell_array(two, "SurfaceId", [0, 0, 1, 1], dtype=np.int32)
split = smooth(two, 180.0)
b = point_array(split, "Radiosity")
check(split.GetNumberOfPoints() == 9 + 3, "two surfaces: the 3 points of their edge split")
check(all(v.tolist() in ([1, 0, 0], [0, 1, 0]) for v in b), "two surfaces: no value mixes them")

# --- The Cornell box through the filter, as given and with its points merged. ---
box = vtkCornellBoxSource()
box.SetResolution(4)
merged = vtkCleanPolyData()
merged.SetInputConnection(box.GetOutputPort())
merged.Update()
for label, source in (("as given", box), ("points merged", merged)):
    smooth_out, f1 = solve(source)
    flat_out, f2 = solve(source, smooth_on=False)
    sid = vtk_to_numpy(smooth_out.GetCellData().GetArray("SurfaceId"))
    surface_of_point = {}
    mixed = 0
    for c, ids in enumerate(cells_of(smooth_out)):
        for p in ids:
            mixed += surface_of_point.setdefault(p, sid[c]) != sid[c]
    check(mixed == 0, "Cornell box (%s): every point serves one surface" % label)
    colour = point_array(smooth_out, "RadiosityColor").astype(float)
    rho = vtk_to_numpy(smooth_out.GetCellData().GetArray("Reflectance"))
    red_wall = sid[np.argmax(rho[:, 0] - rho[:, 1])]
    red = {p for c, ids in enumerate(cells_of(smooth_out)) if sid[c] == red_wall for p in ids}
    check(smooth_out.GetPointData().GetArray("RadiosityColor").GetDataTypeAsString() ==
          "unsigned char" and all(colour[p, 0] > 1.5 * colour[p, 1] for p in red),
          "Cornell box (%s): the red wall's %d points are red" % (label, len(red)))
    cd_s, cd_f = smooth_out.GetCellData(), flat_out.GetCellData()
    same = all(np.array_equal(vtk_to_numpy(cd_s.GetArray(i)), vtk_to_numpy(cd_f.GetArray(i)))
               and cd_s.GetArrayName(i) == cd_f.GetArrayName(i)
               for i in range(cd_s.GetNumberOfArrays()))
    check(same and cd_s.GetNumberOfArrays() == cd_f.GetNumberOfArrays(),
          "Cornell box (%s): cell data bitwise the flat output's" % label)
    geometry = lambda d: [[d.GetPoint(p) for p in ids] for ids in cells_of(d)]  # noqa: E731
    check(geometry(smooth_out) == geometry(flat_out),
          "Cornell box (%s): the same cells in the same order, at the same points" % label)
    check(flat_out.GetPointData().GetArray("Radiosity") is None and
          flat_out.GetNumberOfPoints() == source.GetOutput().GetNumberOfPoints(),
          "Cornell box (%s): SmoothShading off is flat (the input's points, no point data)"
          % label)
check(smooth_out.GetNumberOfPoints() > merged.GetOutput().GetNumberOfPoints(),
      "merged Cornell box: points split where surfaces meet (%d of %d)"
      % (smooth_out.GetNumberOfPoints(), merged.GetOutput().GetNumberOfPoints()))
finish()
