"""Run by the ParaView GUI (paraview --script) with the plugin on PV_PLUGIN_PATH:
the proxies exist without LoadPlugin, the filter runs with a hemisphere
strategy, and its radiosity and hemisphere glyphs are shown side by side."""
import os

from paraview.simple import (CornellBox, GetActiveViewOrCreate, HemisphereRadiosity, OutputPort,
                             Render, SaveScreenshot, Show)

box = CornellBox(Resolution=4)
rad = HemisphereRadiosity(Input=box, Rays=100000, Strategy="VisibleSurface", MaxLevel=2,
                          GlyphCount=3, GlyphScale=0.8)
view = GetActiveViewOrCreate("RenderView")
surface = Show(OutputPort(rad, 0), view)
surface.ColorArrayName = ["CELLS", "Radiosity"]
glyphs = Show(OutputPort(rad, 1), view)
glyphs.ColorArrayName = ["CELLS", "Density"]
# The Cornell data set's camera.
view.CameraPosition = [0.278, 0.273, -0.8]
view.CameraFocalPoint = [0.278, 0.273, 0.0]
view.CameraViewUp = [0, 1, 0]
view.CameraViewAngle = 39.3
Render(view)
shot = os.path.join(os.environ.get("HEMIRAD_BUILD", "."), "gui_smoke.png")
SaveScreenshot(shot, view, ImageResolution=[640, 480])
cells = rad.GetDataInformation(0).GetNumberOfCells()
glyph_cells = rad.GetDataInformation(1).GetNumberOfCells()
rng = rad.CellData["Radiosity"].GetRange(0)
print("HEMIRAD-GUI cells=%d radiosity-max=%s glyphs=%s screenshot=%s" % (
    cells, "positive" if rng[1] > 0 else "zero", "shown" if glyph_cells > 0 else "none",
    "saved" if os.path.getsize(shot) > 1000 else "missing"))
