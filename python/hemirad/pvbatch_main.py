"""The command line under MPI (pvbatch has no -m):

    mpiexec -n K pvbatch --symmetric build/python/hemirad/pvbatch_main.py [SCENE] -o OUT.vtu [options]

with PYTHONPATH=build/python. Every process runs it: each solves its piece of
the scene (the scene is replicated, see README), -o X.vtu gathers the result
on process 0 (identical in content to a serial run), -o X.pvtu writes one
piece per process. The options are those of ``pvpython -m hemirad``.
"""
import os
import signal
import sys

from hemirad.__main__ import Interrupt, main

from vtkmodules.vtkCommonCore import vtkIntArray
from vtkmodules.vtkParallelCore import vtkCommunicator, vtkMultiProcessController


def finish(status):
    """Every process takes the worst status, finalizes and exits with it."""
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


# A Ctrl-C reaches mpiexec, not the processes (Open MPI puts each in a
# process group of its own): mpiexec sends each SIGTERM, then SIGKILL 1-2 s
# later, and exits with status 1 whatever they return. SIGTERM is
# therefore an interrupt here, as SIGINT is (pvbatch's logger would print
# "FATL| Signal: SIGTERM" and a stack trace on every process).
interrupt = Interrupt(signals=(signal.SIGINT, signal.SIGTERM))
status = main(sys.argv[1:], interrupt)
if interrupt.received == signal.SIGTERM:
    # mpiexec is ending the job: no collective call and no MPI_Finalize (it
    # would wait for mpiexec until the SIGKILL); the line is out, leave now.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status or 130)
try:
    finish(status)
except KeyboardInterrupt:  # a signal after the run's end: its files are written
    os._exit(130)
