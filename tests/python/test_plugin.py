"""The ParaView plugin through paraview.simple (run by pvpython and pvbatch)."""
import os

import numpy as np
from paraview import servermanager
from paraview.simple import LoadPlugin

from testing import cell_array, check, field, finish
from vtkmodules.util.numpy_support import vtk_to_numpy

LoadPlugin(os.environ["HEMIRAD_PLUGIN"], remote=False, ns=globals())
check("HemisphereRadiosity" in globals() and "CornellBox" in globals(),
      "LoadPlugin defines HemisphereRadiosity and CornellBox")

box = CornellBox(Resolution=6)  # noqa: F821 (defined by LoadPlugin)
f = HemisphereRadiosity(Input=box)  # noqa: F821
f.Rays = 300000
f.Seed = 7
check(f.Strategy == "Uniform" and f.PointSet == "Sobol" and f.Estimator == "Bidirectional"
      and f.ConvergenceThreshold == 0.001 and f.Batches == 8,
      "property defaults: Strategy Uniform, PointSet Sobol, Estimator Bidirectional, "
      "ConvergenceThreshold 1e-3, Batches 8")
domain = f.GetProperty("Strategy").GetAvailable()
expected = ["Uniform", "LocalDensity", "GlobalDensity", "GlobalDensityDynamic", "VisibleSurface",
            "VisibleSurfaceNeighbours", "VisibleSurfaceDynamic", "Auto"]
check(all(name in domain for name in expected), "Strategy drop-down lists %s" % list(domain))
f.Strategy = "Uniform"  # the checks below are of plain cosine sampling
check(list(f.GetProperty("Subdivision").GetAvailable()) == ["Regular", "Adaptive"],
      "Subdivision drop-down: Regular, Adaptive")
f.UpdatePipeline()
out = servermanager.Fetch(f)
B = cell_array(out, "Radiosity")
check(B is not None and B.shape == (19 * 36, 3), "Radiosity has one RGB tuple per patch")
check(np.isfinite(B).all() and (B >= 0).all(), "Radiosity finite and non-negative")
sid = cell_array(out, "SurfaceId")
check(B[sid == 7][:, 0].mean() > 3 * B[sid == 7][:, 1].mean() and
      B[sid == 6][:, 1].mean() > 1.5 * B[sid == 6][:, 0].mean(), "red and green walls")
check(field(out, "EnergyBalanceError") < 1e-9, "energy balance through the proxy")
check(field(out, "Seed") == 7, "Seed reaches the filter")
check(f.GetDataInformation(1).GetNumberOfCells() == 0, "Hemispheres port empty for Uniform")
f.Strategy = "VisibleSurface"
f.MaxLevel = 2
f.UpdatePipeline()
vs = servermanager.Fetch(f)
check(field(vs, "Strategy") == "VisibleSurface" and field(vs, "SubdivisionRays") > 0,
      "Strategy set by name through the proxy reaches the filter")
check(f.GetDataInformation(1).GetNumberOfCells() > 0,
      "Hemispheres port shows the 4 most complex hemispheres for VisibleSurface")
f.GlyphPatchIds = [3, 40]
f.UpdatePipeline()
glyphs = servermanager.Fetch(f, idx=1)
ids = set(cell_array(glyphs, "PatchId").tolist()) if glyphs.GetNumberOfCells() else set()
check(ids == {3, 40}, "GlyphPatchIds through the proxy select the glyphs: %s" % sorted(ids))
# Shown in a render view: the hemispheres are coloured by Density (their
# active scalars); RadiosityColor is shown as it is with MapScalars off.
from paraview.simple import CreateRenderView, OutputPort, Show  # noqa: E402
view = CreateRenderView()
hemispheres = Show(OutputPort(f, 1), view)
check(list(hemispheres.ColorArrayName) == ["CELLS", "Density"],
      "the Hemispheres port is coloured by Density when shown (%s)" % list(hemispheres.ColorArrayName))
surface = Show(f, view)
surface.ColorArrayName = ["CELLS", "RadiosityColor"]
surface.MapScalars = 0
check(cell_array(vs, "RadiosityColor") is not None
      and cell_array(vs, "RadiosityColor").shape == (19 * 36, 3),
      "RadiosityColor through the proxy: one RGB byte triple per patch")
# View factors through the proxy: the third port is the ViewFactors table,
# the Temperature/Emissivity and view-factor properties are exposed.
check(list(f.GetProperty("ViewFactors").GetAvailable()) == ["Off", "WithRadiosity", "Only"],
      "ViewFactors drop-down: Off, WithRadiosity, Only")
f.Strategy = "Uniform"
f.ViewFactors = "Only"
f.ViewFactorRaysPerPatch = 256
f.ViewFactorClosure = 1
f.UpdatePipeline()
table = servermanager.Fetch(f, idx=2)
columns = [table.GetColumnName(c) for c in range(table.GetNumberOfColumns())]
check(table.IsA("vtkTable") and columns == ["i", "j", "F", "StdError"] and
      table.GetNumberOfRows() > 19 * 36, "port 2 through the proxy: a ViewFactors table (%s, %d rows)"
      % (columns, table.GetNumberOfRows()))
only = servermanager.Fetch(f)
rows = cell_array(only, "ViewFactorRowSum")
sky = cell_array(only, "SkyViewFactor")
back = cell_array(only, "BackFaceViewFactor")
check(rows is not None and np.allclose(rows, 1 - sky - back, atol=1e-9) and
      cell_array(only, "Radiosity") is None,
      "Only with closure: each row sums to 1 - sky - back, and no radiosity solve")
check(f.GetProperty("TemperatureArrayName").GetElement(0) == "Temperature" and
      f.GetProperty("EmissivityArrayName").GetElement(0) == "Emissivity",
      "grey-body array names exposed with their defaults")
f.ViewFactors = "Off"
# Any dataset is accepted (the GUI enables the filter for it): an image's
# surface, 6 faces of 20 x 20 quads.
from paraview.simple import Wavelet  # noqa: E402
image = Wavelet()
domain = f.GetProperty("Input").FindDomain("vtkSMDataTypeDomain")
check(domain is not None and domain.IsInDomain(image.SMProxy, 0) == 1,
      "the Input domain accepts vtkImageData")
g = HemisphereRadiosity(Input=image, Rays=1000)  # noqa: F821
g.UpdatePipeline()
check(g.GetDataInformation().GetNumberOfCells() == 6 * 20 * 20,
      "an image through the filter: its surface, 2400 quads")
finish()
