"""Parallel runs against the serial one (pvpython driver; every child has a timeout).

1. serial: pvpython -m hemirad -> serial.vtu
2. mpiexec -n 2 pvbatch --symmetric pvbatch_main.py -> gathered.vtu: the same
   points and cells as serial.vtu, arrays and field data to 1e-12 relative
3. the same with 3 processes -> pieces.pvtu (one piece per process)
4. mpiexec -n 2 and -n 3 pvbatch mpi_proxies.py: the Cornell box all on
   process 0 (the others own no cell) and redistributed by D3 with ghost cells
"""
import os
import subprocess
import sys
import tempfile

import numpy
from vtkmodules.util.numpy_support import vtk_to_numpy

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
import mpi_compare  # noqa: E402
from mpi_compare import PARAMS, check  # noqa: E402

build = os.environ["HEMIRAD_BUILD"]
out = tempfile.mkdtemp(prefix="hemirad_mpi_")
cli = ["--resolution", str(PARAMS["resolution"]), "--rays", str(PARAMS["rays"]),
       "--seed", str(PARAMS["seed"]), "--strategy", PARAMS["strategy"],
       "--max-level", str(PARAMS["max_level"]), "--threads", "1", "--no-png"]
MPIEXEC = ["mpiexec", "--allow-run-as-root", "--oversubscribe", "-n"]


# pvpython is itself an MPI singleton: its Open MPI variables would confuse
# the mpiexec of a child.
ENV = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}


def run(cmd, marker=None):
    # A child that hangs (a process waiting for another) is killed: no test hangs.
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=300,
                       universal_newlines=True, env=ENV)
    if p.returncode != 0 or (marker and marker not in p.stdout):
        print(p.stdout)
        raise AssertionError("FAIL: %s exited %d" % (" ".join(cmd), p.returncode))
    return p.stdout


serial_path = os.path.join(out, "serial.vtu")
serial_log = run(["pvpython", "-m", "hemirad"] + cli + ["-o", serial_path])
serial = mpi_compare.read(serial_path)
check(serial.GetNumberOfCells() == 19 * 16, "serial run: 304 cells")

main = os.path.join(build, "python", "hemirad", "pvbatch_main.py")
gathered_path = os.path.join(out, "gathered.vtu")
log = run(MPIEXEC + ["2", "pvbatch", "--symmetric", main] + cli + ["-o", gathered_path],
          "(2 processes)")
gathered = mpi_compare.read(gathered_path)
# Identical in content: the same points and cells in the same order, the same arrays.
check(numpy.array_equal(vtk_to_numpy(serial.GetPoints().GetData()),
                        vtk_to_numpy(gathered.GetPoints().GetData())),
      "gathered .vtu: the serial points, bit for bit")
check(numpy.array_equal(vtk_to_numpy(serial.GetCells().GetData()),
                        vtk_to_numpy(gathered.GetCells().GetData())),
      "gathered .vtu: the serial cells, in the serial order")
names = lambda d: sorted(d.GetCellData().GetArrayName(i)  # noqa: E731
                         for i in range(d.GetCellData().GetNumberOfArrays()))
check(names(serial) == names(gathered), "gathered .vtu: the serial cell arrays")
fnames = lambda d: sorted(d.GetFieldData().GetArrayName(i)  # noqa: E731
                          for i in range(d.GetFieldData().GetNumberOfArrays()))
check(fnames(serial) == fnames(gathered), "gathered .vtu: the serial field arrays")
mpi_compare.expect_equal(serial, gathered, "gathered .vtu (2 processes)")

pieces_path = os.path.join(out, "pieces.pvtu")
pieces_log = run(MPIEXEC + ["3", "pvbatch", "--symmetric", main] + cli + ["-o", pieces_path])


def summary_of(log):
    """The summary line's patches and the patches' error spread."""
    line = [x for x in log.splitlines() if " patches, " in x][-1]
    return line.split(",")[0], line[line.index("(patches: "):].split(")")[0]


# The .pvtu's summary line counts every process's patches (it counted process 0's piece).
check(summary_of(pieces_log) == summary_of(serial_log) and
      summary_of(pieces_log)[0] == "304 patches" and "(3 processes)" in pieces_log,
      ".pvtu of 3 processes: the summary's patches and error spread are the serial run's "
      "(%s, serial %s)" % (summary_of(pieces_log), summary_of(serial_log)))
check(all(os.path.isfile(os.path.join(out, "pieces_%d.vtu" % r)) for r in range(3)),
      ".pvtu of 3 processes: one piece file each")
mpi_compare.expect_equal(serial, mpi_compare.read(pieces_path), ".pvtu (3 processes)")

for ranks in (2, 3):
    run(MPIEXEC + [str(ranks), "pvbatch", os.path.join(here, "mpi_proxies.py"), serial_path, out],
        "HEMIRAD-MPI-PROXIES OK %d" % ranks)
    print("ok - pvbatch on %d processes: proxies, D3 and .pvtp equal the serial run" % ranks)
run(MPIEXEC + ["2", "pvbatch", "--symmetric", os.path.join(here, "mpi_view_factors.py")],
    "HEMIRAD-MPI-VF OK 2")
print("ok - view factors of pieces: refused without global ids, by global id with them")

# --view-factors on 2 processes: the serial files, to the bit (the rows are
# named by the cells' indices, so the patch order and the streams are the
# serial run's).
box_path = os.path.join(out, "box.vtp")
run(["pvpython", "-m", "hemirad", "--resolution", "2", "--prepare", box_path])
vf = ["--view-factor-rays", "512", "--seed", "3"]
run(["pvpython", "-m", "hemirad", box_path, "--view-factors", os.path.join(out, "s.mtx")] + vf)
run(MPIEXEC + ["2", "pvbatch", "--symmetric", main, box_path, "--view-factors",
               os.path.join(out, "p.mtx")] + vf, "view factors: 76 cells")


def data_lines(path):
    with open(path) as f:
        return [x for x in f if not x.startswith("%")]


check(data_lines(os.path.join(out, "s.mtx")) == data_lines(os.path.join(out, "p.mtx")) and
      len(data_lines(os.path.join(out, "s.mtx"))) > 1000,
      "--view-factors on 2 processes writes the serial .mtx, to the bit")
check(data_lines(os.path.join(out, "s.patches.csv")) == data_lines(os.path.join(out, "p.patches.csv")),
      "... and the serial .patches.csv")
print("HEMIRAD-MPI OK")
