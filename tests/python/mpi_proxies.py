"""Run by test_mpi.py as `mpiexec -n K pvbatch mpi_proxies.py SERIAL.vtu OUTDIR`
(not symmetric: process 0 runs this script, the others serve the pipeline).

The Cornell box, distributed by ParaView: (a) as the source makes it, all on
process 0 (the others own no cell); (b) redistributed by D3 (its boundary
cells duplicated as ghost cells on their neighbours). The filter's output,
fetched to process 0, must equal the serial run (SERIAL.vtu) to 1e-12
relative, ghost copies included; (b) is also written as .pvtp by ParaView's
writer and read back.
"""
import os
import sys

from paraview.simple import D3, ExtractSurface, LoadPlugin, SaveData
from paraview import servermanager
from vtkmodules.vtkIOXML import vtkXMLPPolyDataReader

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mpi_compare  # noqa: E402

serial_path, outdir = sys.argv[1], sys.argv[2]
LoadPlugin(os.environ["HEMIRAD_PLUGIN"], ns=globals())
ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
serial = mpi_compare.read(serial_path)
params = dict(mpi_compare.PARAMS)

box = CornellBox(Resolution=params.pop("resolution"))
strategy = params.pop("strategy")
opts = dict(Rays=params["rays"], Seed=params["seed"], Strategy=strategy,
            MaxLevel=params["max_level"])

rad = HemisphereRadiosity(Input=box, **opts)
mpi_compare.expect_equal(serial, servermanager.Fetch(rad), "source on process 0 of %d" % ranks)

d3 = D3(Input=box)
surface = ExtractSurface(Input=d3)
rad2 = HemisphereRadiosity(Input=surface, **opts)
fetched = servermanager.Fetch(rad2)
ghosts = mpi_compare.ghost_count(fetched)
mpi_compare.check(ghosts > 0, "D3 duplicated boundary cells as ghosts (%d)" % ghosts)
mpi_compare.expect_equal(serial, fetched, "D3 over %d processes" % ranks)

pvtp = os.path.join(outdir, "d3_%d.pvtp" % ranks)
SaveData(pvtp, proxy=rad2, DataMode="Binary")
reader = vtkXMLPPolyDataReader()
reader.SetFileName(pvtp)
reader.Update()
mpi_compare.expect_equal(serial, reader.GetOutput(), "D3 result written as .pvtp")
print("HEMIRAD-MPI-PROXIES OK %d" % ranks)
