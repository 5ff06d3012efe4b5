"""The committed scenes in data/ equal what scripts/make_data.py generates."""
import os
import sys

import numpy as np

from testing import cell_array, check, finish, source_dir
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

sys.path.insert(0, os.path.join(source_dir(), "scripts"))
import make_data  # noqa: E402

r = vtkXMLPolyDataReader()
r.SetFileName(os.path.join(source_dir(), "data", "cornell_box_r4.vtp"))
r.Update()
stored, fresh = r.GetOutput(), make_data.cornell_r4()
check(stored.GetNumberOfCells() == fresh.GetNumberOfCells() == 304, "data/cornell_box_r4.vtp has 304 patches")
check(np.array_equal(vtk_to_numpy(stored.GetPoints().GetData()), vtk_to_numpy(fresh.GetPoints().GetData())),
      "same points as the CornellBox source")
for name in ("Reflectance", "Emission", "SurfaceId"):
    check(np.array_equal(cell_array(stored, name), cell_array(fresh, name)), "same %s" % name)
finish()
