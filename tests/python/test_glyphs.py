"""The Hemispheres output port: one glyph per selected patch, its leaves."""
import numpy as np

from hemirad import vtkCornellBoxSource, vtkHemisphereRadiosity
from testing import Messages, cell_array, check, finish

box = vtkCornellBoxSource()
box.SetResolution(4)
box.Update()


def run(ids=None, count=4, strategy=4, scale=0.5):
    f = vtkHemisphereRadiosity()
    f.SetInputData(box.GetOutput())
    f.SetRays(200000)
    f.SetStrategy(strategy)
    f.SetMaxLevel(3)
    f.SetGlyphCount(count)
    f.SetGlyphScale(scale)
    if ids is not None:
        f.SetNumberOfGlyphPatchIds(len(ids))
        for i, v in enumerate(ids):
            f.SetGlyphPatchId(i, v)
    msgs = Messages(f)
    f.Update()
    return f.GetOutput(0), f.GetOutput(1), msgs


out, glyphs, msgs = run(ids=[5, 100])
pid = cell_array(glyphs, "PatchId")
check(glyphs.GetNumberOfCells() > 0 and set(pid.tolist()) == {5, 100},
      "glyphs for exactly the requested patches 5 and 100")
level = cell_array(glyphs, "Level")
pieces = 4.0 ** np.maximum(0, 3 - level)  # each leaf is drawn as 4^(3 - level) triangles
vc = cell_array(out, "VisualComplexity")
for p in (5, 100):
    m = pid == p
    check(abs((1.0 / pieces[m]).sum() - vc[p]) < 1e-9,
          "patch %d: glyph leaves (%.1f) = VisualComplexity (%d)" % (p, (1.0 / pieces[m]).sum(), vc[p]))
    check(abs((cell_array(glyphs, "SolidAngle")[m] / pieces[m]).sum() - 2 * np.pi) < 1e-9
          and abs((cell_array(glyphs, "ProjectedSolidAngle")[m] / pieces[m]).sum() - np.pi) < 1e-9,
          "patch %d: leaves cover 2 pi sr, pi projected" % p)
for name in ("Level", "Density", "Rays", "SolidAngle", "ProjectedSolidAngle", "VisibleSurfaceId"):
    a = cell_array(glyphs, name)
    check(a is not None and np.isfinite(a).all(), "glyph array %s present and finite" % name)
check((cell_array(glyphs, "Rays") >= 0).all() and cell_array(glyphs, "Rays").sum() > 0,
      "glyph Rays non-negative, some positive")
# Geometry: every glyph point at radius 0.5 sqrt(A) from patch 5's centroid.
cell = box.GetOutput().GetCell(5)
corners = np.array([box.GetOutput().GetPoint(cell.GetPointId(k)) for k in range(4)])
# The polygon's area and area centroid (independent of its triangulation).
tri = [(0, 1, 2), (0, 2, 3)]
areas = [0.5 * np.linalg.norm(np.cross(corners[b] - corners[a], corners[c] - corners[a]))
         for a, b, c in tri]
area = sum(areas)
centre = sum(w * corners[list(t)].mean(0) for w, t in zip(areas, tri)) / area
first = np.nonzero(pid == 5)[0]
pts = np.array([glyphs.GetPoint(glyphs.GetCell(int(c)).GetPointId(k)) for c in first for k in range(3)])
check(np.allclose(np.linalg.norm(pts - centre, axis=1), 0.5 * np.sqrt(area), rtol=1e-6),
      "glyph of patch 5 is a hemisphere of radius 0.5 sqrt(area) on its centroid")

# Default selection: the GlyphCount most complex patches.
out, glyphs, msgs = run(count=3)
chosen = set(cell_array(glyphs, "PatchId").tolist())
vc = cell_array(out, "VisualComplexity")
check(len(chosen) == 3 and min(vc[list(chosen)]) >= np.sort(vc)[-3],
      "without ids: the 3 patches with the most leaves (%s)" % sorted(chosen))

# Bad ids: a warning, the rest drawn.
out, glyphs, msgs = run(ids=[5, 999999])
check(any("GlyphPatchIds" in w and "999999" in w for w in msgs.warnings),
      "an id that is not a patch gets a warning naming it")
check(set(cell_array(glyphs, "PatchId").tolist()) == {5}, "the valid id is still drawn")

# Uniform: no hemispheres.
out, glyphs, msgs = run(strategy=0)
check(glyphs.GetNumberOfCells() == 0, "Uniform: the Hemispheres port is empty")
finish()
