"""The command line under MPI (pvbatch has no -m):

    mpiexec -n K pvbatch --symmetric build/python/hemirad/pvbatch_main.py [SCENE] -o OUT.vtu [options]

with PYTHONPATH=build/python. Every process runs it: each solves its piece of
the scene (the scene is replicated, see README), -o X.vtu gathers the result
on process 0 (identical in content to a serial run), -o X.pvtu writes one
piece per process. The options are those of ``pvpython -m hemirad``.
"""
import sys

from hemirad.__main__ import main

from vtkmodules.vtkCommonCore import vtkIntArray
from vtkmodules.vtkParallelCore import vtkCommunicator, vtkMultiProcessController

status = main(sys.argv[1:])
controller = vtkMultiProcessController.GetGlobalController()
if controller is not None and controller.GetNumberOfProcesses() > 1:
    # Some failures are seen by process 0 alone (checks of the gathered
    # file): every process takes the worst status.
    mine, worst = vtkIntArray(), vtkIntArray()
    mine.InsertNextValue(status)
    controller.AllReduce(mine, worst, vtkCommunicator.MAX_OP)
    status = worst.GetValue(0)
if status:
    # sys.exit() alone would leave pvbatch without MPI_Finalize (mpiexec
    # reports an improper exit): every process finalizes, then exits.
    if controller is not None:
        controller.Finalize()
    sys.exit(status)
