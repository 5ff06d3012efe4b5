"""Run by the ParaView GUI (paraview --script) with the plugin on PV_PLUGIN_PATH:
the proxies exist without LoadPlugin, the filter runs and its result shows."""
from paraview.simple import CornellBox, HemisphereRadiosity, Render, Show

box = CornellBox(Resolution=4)
rad = HemisphereRadiosity(Input=box, Rays=100000)
Show(rad)
Render()
cells = rad.GetDataInformation().GetNumberOfCells()
rng = rad.CellData["Radiosity"].GetRange(0)
print("HEMIRAD-GUI cells=%d radiosity-max=%s" % (cells, "positive" if rng[1] > 0 else "zero"))
