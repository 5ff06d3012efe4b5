"""Run by test_pvserver.py: pvpython pvserver_client.py PORT."""
import os
import sys

from paraview.simple import Connect, Disconnect, LoadPlugin
from paraview import servermanager

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mpi_compare  # noqa: E402
from hemirad import pipeline  # noqa: E402

port = int(sys.argv[1])
Connect("127.0.0.1", port)
ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
mpi_compare.check(ranks == 2, "connected to a server of %d processes" % ranks)
LoadPlugin(os.environ["HEMIRAD_PLUGIN"], remote=True, ns=globals())
p = mpi_compare.PARAMS
rad = HemisphereRadiosity(Input=CornellBox(Resolution=p["resolution"]), Rays=p["rays"],  # noqa: F821
                          Seed=p["seed"], Strategy=p["strategy"], MaxLevel=p["max_level"])
remote = servermanager.Fetch(rad)
serial, _ = pipeline.solve(pipeline.cornell_box(p["resolution"]), rays=p["rays"], seed=p["seed"],
                           strategy=p["strategy"], max_level=p["max_level"])
mpi_compare.expect_equal(serial, remote, "filter on the server, fetched")
Disconnect()
print("HEMIRAD-PVSERVER OK")
