"""Run by the ParaView GUI (paraview --script, plugin on PV_PLUGIN_PATH):
README's GUI steps and nothing else (Sources > Cornell Box, Filters >
Hemisphere Radiosity with its defaults, Apply: the display and the camera
reset of the GUI's first Apply; no camera direction, colouring or lighting
set here), then the screenshot against the command line's --render picture
of the same solve (same defaults and seed: the same result).

Regions are world points (the walls' centres, the ceiling just in front of
the light, the floor's far corner, the light), projected with each picture's
own camera: the left wall is red, the right wall green, the ceiling near the
light brighter than the floor's far corner, the light near white, and every
region within a small colour difference of --render's (no lighting darkens
it). Prints one HEMIRAD-GUI-README line that the test matches; the
screenshot is README's (docs/images/gui_cornell_box.png, copied by hand).
"""
import os
import shutil
import subprocess

import numpy as np
from paraview.simple import (CornellBox, GetActiveViewOrCreate, HemisphereRadiosity, Render,
                             ResetCamera, SaveScreenshot, Show)
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.vtkRenderingCore import vtkCamera

SIZE = 500
TOLERANCE = 12  # per channel, of the means of 7 x 7 pixels (the light's 3 x 3)
build = os.environ["HEMIRAD_BUILD"]
results = []


def check(name, ok):
    results.append("%s=%s" % (name, "ok" if ok else "FAILED"))


# README, "In the ParaView GUI", steps 1 and 2.
box = CornellBox()
rad = HemisphereRadiosity(Input=box)
view = GetActiveViewOrCreate("RenderView")
display = Show(rad, view)
ResetCamera(view)  # what the GUI's first Apply does
Render(view)
shot = os.path.join(build, "gui_cornell_box.png")
SaveScreenshot(shot, view, ImageResolution=[SIZE, SIZE])
gui_camera = dict(position=view.CameraPosition, focal_point=view.CameraFocalPoint,
                  view_up=view.CameraViewUp, view_angle=view.CameraViewAngle)

# The command line's picture of the same solve (its defaults are the filter's).
cli = os.path.join(build, "gui_cornell_box_cli.png")
env = dict(os.environ, PYTHONPATH=os.path.join(build, "python"))
p = subprocess.run([shutil.which("pvpython"), "-m", "hemirad", "--render", cli,
                    "--render-size", str(SIZE), "-o", os.path.join(build, "gui_cornell_box.vtu")],
                   capture_output=True, text=True, env=env, timeout=600)
check("cli", p.returncode == 0 and os.path.isfile(cli))
CORNELL = dict(position=(0.278, 0.273, -0.800), focal_point=(0.278, 0.273, 0.0),
               view_up=(0, 1, 0), view_angle=39.3)


def pixels(path):
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    nx, ny, _ = img.GetDimensions()
    return vtk_to_numpy(img.GetPointData().GetScalars()).reshape(ny, nx, -1)[:, :, :3].astype(float)


def project(camera, point):
    """Display (column, row from the bottom) of a world point."""
    cam = vtkCamera()
    cam.SetPosition(*camera["position"])
    cam.SetFocalPoint(*camera["focal_point"])
    cam.SetViewUp(*camera["view_up"])
    cam.SetViewAngle(camera["view_angle"])
    m = cam.GetCompositeProjectionTransformMatrix(1.0, -1, 1)
    x, y, _, w = np.array([[m.GetElement(i, j) for j in range(4)] for i in range(4)]) @ \
        np.append(point, 1.0)
    return int((x / w + 1) / 2 * SIZE), int((y / w + 1) / 2 * SIZE)


def region(img, camera, point, half=3):
    """Mean colour of the (2 half + 1)^2 pixels around a world point."""
    cx, cy = project(camera, point)
    return img[cy - half:cy + half + 1, cx - half:cx + half + 1].reshape(-1, 3).mean(0)


(x0, x1, y0, y1, z0, z1) = rad.GetDataInformation(0).GetBounds()
xm, ym, zm = (x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2
POINTS = {  # looking along +z with y up, +x is on the left
    "left": (x1 - 1e-3, ym, zm), "right": (x0 + 1e-3, ym, zm),
    # The floor's far corner by the red wall (the one by the green wall hides
    # behind the short block from --render's nearer camera).
    "ceiling": (xm, y1 - 2e-3, zm - 0.12), "floor-far": (x1 - 0.04, y0 + 1e-3, z1 - 0.04),
    "light": (xm, y1 - 1e-4, zm),  # in the ceiling's plane
}
gui, ref = pixels(shot), pixels(cli) if os.path.isfile(cli) else None
if ref is not None:
    # The light is a few pixels tall from the GUI's farther camera: 3 x 3 there.
    g = {k: region(gui, gui_camera, v, 1 if k == "light" else 3) for k, v in POINTS.items()}
    r = {k: region(ref, CORNELL, v, 1 if k == "light" else 3) for k, v in POINTS.items()}
    check("left-red", g["left"][0] > 1.5 * g["left"][1] and g["left"][0] > 1.5 * g["left"][2])
    check("right-green", g["right"][1] > 1.3 * g["right"][0] and g["right"][1] > 1.3 * g["right"][2])
    check("ceiling-brighter", g["ceiling"].mean() > g["floor-far"].mean())
    check("light-white", g["light"].min() > 230)
    worst = max(np.abs(g[k] - r[k]).max() for k in POINTS)
    check("as-render", worst <= TOLERANCE)
    detail = " ".join("%s %s/%s" % (k, g[k].round().astype(int).tolist(),
                                    r[k].round().astype(int).tolist()) for k in POINTS)
else:
    detail, worst = p.stderr.strip()[-300:], float("nan")
check("unlit-display", display.Representation == "Radiosity Surface" and
      list(display.ColorArrayName) == ["POINTS", "RadiosityColor"])
print("HEMIRAD-GUI-README %s (worst difference %.1f; gui/render: %s)"
      % (" ".join(results), worst, detail))
