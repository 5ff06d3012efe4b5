"""Run by the ParaView GUI (paraview --script) with the plugin on PV_PLUGIN_PATH:
the proxies exist without LoadPlugin, the filter is declared in the Radiosity
menu category, it runs with a hemisphere strategy, and its display-ready
RadiosityColor (Map Scalars off) looks like the Cornell box: the screenshot
is not blank, the left wall is reddish, the right wall greenish and the
ceiling near the light bright. Then both outputs are shown together (the
hemisphere glyphs coloured by Density). Prints one HEMIRAD-GUI line that the
test matches; every check must say "ok"."""
import os

import numpy as np
from paraview import servermanager
from paraview.simple import (CornellBox, GetActiveViewOrCreate, HemisphereRadiosity, OutputPort,
                             Render, SaveScreenshot, Show)
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

results = []


def check(name, ok):
    results.append("%s=%s" % (name, "ok" if ok else "FAILED"))


# The filter's menu category, from its proxy definition's hints (what the
# GUI's Filters menu reads).
pxm = servermanager.ProxyManager()
definition = pxm.GetSessionProxyManager().GetProxyDefinitionManager() \
    .GetProxyDefinition("filters", "HemisphereRadiosity")
hints = definition.FindNestedElementByName("Hints") if definition else None
menu = hints.FindNestedElementByName("ShowInMenu") if hints else None
check("menu", menu is not None and menu.GetAttribute("category") == "Radiosity")

box = CornellBox(Resolution=4)
rad = HemisphereRadiosity(Input=box, Rays=200000, Strategy="VisibleSurface", MaxLevel=2,
                          GlyphCount=3, GlyphScale=0.8)
view = GetActiveViewOrCreate("RenderView")
surface = Show(OutputPort(rad, 0), view)
surface.ColorArrayName = ["CELLS", "RadiosityColor"]
surface.MapScalars = 0
surface.Ambient, surface.Diffuse = 1.0, 0.0  # the colours as they are, unshaded
# The Cornell data set's camera.
view.CameraPosition = [0.278, 0.273, -0.8]
view.CameraFocalPoint = [0.278, 0.273, 0.0]
view.CameraViewUp = [0, 1, 0]
view.CameraViewAngle = 39.3
view.OrientationAxesVisibility = 0
Render(view)
build = os.environ.get("HEMIRAD_BUILD", ".")
shot = os.path.join(build, "gui_cornell.png")
W, H = 640, 480
SaveScreenshot(shot, view, ImageResolution=[W, H])

reader = vtkPNGReader()
reader.SetFileName(shot)
reader.Update()
img = reader.GetOutput()
dims = img.GetDimensions()
pixels = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(dims[1], dims[0], -1)[::-1, :, :3]
pixels = pixels.astype(float)  # rows from the top


def region(x0, x1, y0, y1):
    """Mean RGB of a box given in fractions of the width and height (y from the top)."""
    h, w = pixels.shape[:2]
    return pixels[int(y0 * h):int(y1 * h), int(x0 * w):int(x1 * w)].reshape(-1, 3).mean(0)


# Where this camera sees them: the box's opening spans 0.25-0.75 of the width
# and 0.18-0.82 of the height, its back wall 0.31-0.69 and 0.26-0.74, so the
# side walls are the strips between, and the light sits in the ceiling's
# strip at the top centre.
left, right = region(0.26, 0.30, 0.40, 0.60), region(0.70, 0.74, 0.40, 0.60)
ceiling = region(0.42, 0.58, 0.19, 0.25)
check("image", pixels.std() > 20)
check("left-red", left[0] > 1.5 * left[1] and left[0] > 1.5 * left[2])
check("right-green", right[1] > 1.3 * right[0] and right[1] > 1.3 * right[2])
check("ceiling-bright", ceiling.mean() > 150)

# Both outputs: the radiosity and the hemisphere glyphs (coloured by Density).
glyphs = Show(OutputPort(rad, 1), view)
glyphs.ColorArrayName = ["CELLS", "Density"]
Render(view)
both = os.path.join(build, "gui_smoke.png")
SaveScreenshot(both, view, ImageResolution=[W, H])
cells = rad.GetDataInformation(0).GetNumberOfCells()
glyph_cells = rad.GetDataInformation(1).GetNumberOfCells()
check("cells", cells == 304)
check("glyphs", glyph_cells > 0)
check("screenshot", os.path.getsize(both) > 1000)
print("HEMIRAD-GUI %s (left %s right %s ceiling %s)" % (
    " ".join(results), left.round(), right.round(), ceiling.round()))
