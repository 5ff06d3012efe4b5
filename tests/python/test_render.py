"""One tone map: the PNG shows the filter's RadiosityColor byte for byte.

The Cornell box is solved, rendered from its camera by render_png and by the
command line's --render, and the pixel at the projected centre of every
large, visible patch must equal that patch's RadiosityColor bytes exactly
(unlit, flat, direct scalars, no anti-aliasing, no tone mapping). Runs itself
again under xvfb-run for a display.
"""
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

from testing import xvfb_run

PVPYTHON = shutil.which("pvpython")
XVFB = shutil.which("xvfb-run")
if not os.environ.get("HEMIRAD_RENDER_CHILD"):
    if XVFB is None:
        print("FAIL: xvfb-run is not installed", file=sys.stderr)
        sys.exit(1)
    env = dict(os.environ, HEMIRAD_RENDER_CHILD="1")
    sys.exit(subprocess.run(xvfb_run(XVFB) + [PVPYTHON,
                             os.path.abspath(__file__)], env=env, timeout=600).returncode)

import hemirad  # noqa: E402
from hemirad import pipeline, render  # noqa: E402
from testing import build_dir, cell_array, check, finish, png_pixels as pixels  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonCore import vtkIdList, vtkPoints  # noqa: E402
from vtkmodules.vtkFiltersGeneral import vtkOBBTree  # noqa: E402
from vtkmodules.vtkRenderingCore import vtkCamera  # noqa: E402

SIZE = 240
MARGIN = 3.0  # pixels between a sampled centre and its patch's projected edges
work = tempfile.mkdtemp(prefix="hemirad-render-")


def projector(camera, size):
    """world point -> display (x, y) in pixels, as the renderer projects it."""
    cam = vtkCamera()
    cam.SetPosition(*camera["position"])
    cam.SetFocalPoint(*camera["focal_point"])
    cam.SetViewUp(*camera["view_up"])
    cam.SetViewAngle(camera["view_angle"])
    m = cam.GetCompositeProjectionTransformMatrix(size[0] / size[1], -1, 1)
    mat = np.array([[m.GetElement(i, j) for j in range(4)] for i in range(4)])

    def project(p):
        x, y, _, w = mat @ np.append(p, 1.0)
        return np.array([(x / w + 1) / 2 * size[0], (y / w + 1) / 2 * size[1]])
    return project


def edge_distance(c, poly):
    """Distance from point c to the nearest edge of a projected polygon."""
    best = np.inf
    for a, b in zip(poly, np.roll(poly, -1, axis=0)):
        t = np.clip(np.dot(c - a, b - a) / max(np.dot(b - a, b - a), 1e-300), 0, 1)
        best = min(best, np.linalg.norm(c - (a + t * (b - a))))
    return best


def visible_patches(mesh, camera, size):
    """[(cell id, pixel column, pixel row)] of the patches facing the camera,
    unoccluded, whose projected centre is MARGIN pixels inside them."""
    project = projector(camera, size)
    eye = np.array(camera["position"])
    tree = vtkOBBTree()
    tree.SetDataSet(mesh)
    tree.BuildLocator()
    normals = cell_array(mesh, "Normals")
    out = []
    for cid in range(mesh.GetNumberOfCells()):
        pts = np.array([mesh.GetPoint(mesh.GetCell(cid).GetPointId(k))
                        for k in range(mesh.GetCell(cid).GetNumberOfPoints())])
        centre = pts.mean(axis=0)
        normal = normals[cid] if normals is not None else np.cross(pts[1] - pts[0], pts[2] - pts[0])
        if np.dot(normal, eye - centre) <= 0:
            continue
        hits, ids = vtkPoints(), vtkIdList()
        tree.IntersectWithLine(eye, centre + 1e-6 * (eye - centre), hits, ids)
        if hits.GetNumberOfPoints() > 0:
            continue  # something is in front of this patch's centre
        c = project(centre)
        poly = np.array([project(p) for p in pts])
        if 0 <= c[0] < size[0] and 0 <= c[1] < size[1] and edge_distance(c, poly) >= MARGIN:
            out.append((cid, int(c[0]), int(c[1])))
    return out


def compare(png, mesh, patches, label):
    img = pixels(png)
    colors = cell_array(mesh, "RadiosityColor")
    wrong = [(cid, img[y, x].tolist(), colors[cid].tolist()) for cid, x, y in patches
             if not np.array_equal(img[y, x], colors[cid])]
    check(not wrong, "%s: the pixel at the centre of each of %d patches is its RadiosityColor, "
          "exactly (wrong: %s)" % (label, len(patches), wrong[:5]))


mesh = pipeline.cornell_box(4)
# Flat: each cell's bytes (smooth shading interpolates the points' instead: below).
out, stats = hemirad.solve(mesh, strategy="Uniform", rays=200000, seed=1, smooth_shading=False)
camera = render.CORNELL_CAMERA
patches = visible_patches(out, camera, (SIZE, SIZE))
colors = cell_array(out, "RadiosityColor")
distinct = {tuple(colors[cid]) for cid, _, _ in patches}
check(len(patches) >= 30 and len(distinct) >= 10,
      "the Cornell camera sees %d large patches, %d colours" % (len(patches), len(distinct)))
png = os.path.join(work, "api.png")
render.render_png(out, png, size=(SIZE, SIZE), camera=camera)
compare(png, out, patches, "render_png")

# The same through another exposure: still the filter's bytes, now darker ones.
dark = hemirad.solve(mesh, strategy="Uniform", rays=200000, seed=1, exposure=-2,
                     smooth_shading=False).output
dark_png = os.path.join(work, "dark.png")
render.render_png(dark, dark_png, size=(SIZE, SIZE), camera=camera)
compare(dark_png, dark, patches, "render_png, exposure -2")
check(not np.array_equal(cell_array(dark, "RadiosityColor"), colors), "exposure -2 changes the bytes")

# The command line: --render of the same solve is the same picture.
cli_png = os.path.join(work, "cli.png")
env = dict(os.environ, PYTHONPATH=os.path.join(build_dir(), "python"))
p = subprocess.run([PVPYTHON, "-m", "hemirad", "--resolution", "4", "--strategy", "Uniform",
                    "--rays", "200000", "--seed", "1", "--render-size", str(SIZE),
                    "--no-smooth-shading", "--render", cli_png, "-o", os.path.join(work, "cli.vtu")],
                   capture_output=True, text=True, env=env, timeout=300)
check(p.returncode == 0 and os.path.isfile(cli_png),
      "the command line renders the Cornell box (%s)" % p.stderr.strip()[-200:])
if os.path.isfile(cli_png):
    compare(cli_png, out, patches, "--render")
    check(np.array_equal(pixels(cli_png), pixels(png)), "--render's PNG = render_png's, pixel for pixel")

# Smooth shading (the default): the points' RadiosityColor interpolated over each cell.
smooth = hemirad.solve(mesh, strategy="Uniform", rays=200000, seed=1).output
smooth_png = os.path.join(work, "smooth.png")
render.render_png(smooth, smooth_png, size=(SIZE, SIZE), camera=camera)
img = pixels(smooth_png).astype(int)
point_colors = vtk_to_numpy(smooth.GetPointData().GetArray("RadiosityColor")).astype(int)
outside = []
for cid, x, y in patches:
    ids = [smooth.GetCell(cid).GetPointId(k) for k in range(smooth.GetCell(cid).GetNumberOfPoints())]
    lo, hi = point_colors[ids].min(0) - 1, point_colors[ids].max(0) + 1
    if not ((img[y, x] >= lo) & (img[y, x] <= hi)).all():
        outside.append((cid, img[y, x].tolist(), lo.tolist(), hi.tolist()))
check(not outside, "smooth: each patch's centre pixel lies within its points' RadiosityColor "
      "(outside: %s)" % outside[:3])
check(not np.array_equal(img, pixels(png).astype(int)), "smooth: the picture is not the flat one")
check(np.array_equal(cell_array(smooth, "RadiosityColor"), colors),
      "smooth: the cells' RadiosityColor is the flat solve's")
smooth_cli = os.path.join(work, "smooth_cli.png")
p = subprocess.run([PVPYTHON, "-m", "hemirad", "--resolution", "4", "--strategy", "Uniform",
                    "--rays", "200000", "--seed", "1", "--render-size", str(SIZE),
                    "--render", smooth_cli, "-o", os.path.join(work, "smooth_cli.vtu")],
                   capture_output=True, text=True, env=env, timeout=300)
check(p.returncode == 0 and os.path.isfile(smooth_cli) and
      np.array_equal(pixels(smooth_cli), pixels(smooth_png)),
      "--render is smooth by default: render_png's smooth picture, pixel for pixel")

# Without a display: exit 2 and one line before any solve (VTK's X window aborted: SIGABRT).
for display, reason in ((None, "there is no display (DISPLAY is not set)"),
                        (":97", "the display ':97' (DISPLAY) cannot be opened")):
    nodisplay = {k: v for k, v in env.items() if k != "DISPLAY"}
    if display:
        nodisplay["DISPLAY"] = display
    p = subprocess.run([PVPYTHON, "-m", "hemirad", "--resolution", "2", "--rays", "1e4",
                        "--render", os.path.join(work, "x.png"), "-o",
                        os.path.join(work, "x.vtu")],
                       capture_output=True, text=True, env=nodisplay, timeout=300)
    want = "error: cannot render '%s': %s;" % (os.path.join(work, "x.png"), reason)
    check(p.returncode == 2 and (p.stderr.strip().splitlines() or [''])[-1].startswith(want)
          and "Traceback" not in p.stderr and not os.path.exists(os.path.join(work, "x.vtu")),
          "--render, DISPLAY %s: exit 2, one line, nothing solved (exit %d, %s)"
          % (display, p.returncode, p.stderr.strip()[-200:]))

# No RadiosityColor, no picture (there is no second tone map).
try:
    render.render_png(mesh, os.path.join(work, "none.png"), size=(32, 32))
    check(False, "render_png without RadiosityColor raises")
except pipeline.PipelineError as e:
    check("RadiosityColor" in str(e), "render_png without RadiosityColor: %s" % e)
check(not hasattr(render, "tone_map") and not hasattr(pipeline, "tone_map"),
      "no Python tone map")

shutil.rmtree(work, ignore_errors=True)
finish()
