"""Under pvbatch on several processes: view factors of pieces (test_mpi.py).

Pieces without global cell ids are refused (their cells' ids repeat across
processes, so the table's i and j would be ambiguous); with GlobalIds each
process's table holds exactly the rows of its own cells, by global id, and
every row adds up (row sum + sky + back = 1 to rounding, cosine rays); the
per-cell arrays are by global id too (0 for the other processes' cells).
Prints HEMIRAD-MPI-VF OK <processes> on process 0.
"""
import numpy as np
from vtkmodules.vtkCommonCore import vtkIdTypeArray, vtkIntArray
from vtkmodules.vtkParallelCore import vtkCommunicator, vtkMultiProcessController

import hemirad
from hemirad import pipeline
from hemirad.parallel import piece_of

c = vtkMultiProcessController.GetGlobalController()
rank, size = c.GetLocalProcessId(), c.GetNumberOfProcesses()
box = pipeline.cornell_box(2)
n = box.GetNumberOfCells()
ok = True
try:
    hemirad.view_factors(piece_of(box, rank, size), view_factor_rays=64)
    ok = False
    print("process %d: pieces without global ids were not refused" % rank)
except pipeline.PipelineError as e:
    if "names two patches" not in str(e) or "GlobalIds" not in str(e):
        ok = False
        print("process %d: unexpected error %s" % (rank, e))
ids = vtkIdTypeArray()
ids.SetName("GlobalIds")
for i in range(n):
    ids.InsertNextValue(i)
box.GetCellData().SetGlobalIds(ids)
piece = piece_of(box, rank, size)
vf = hemirad.view_factors(piece, view_factor_rays=1024, estimator="Shooting")
mine = [int(piece.GetCellData().GetGlobalIds().GetValue(k))
                  for k in range(piece.GetNumberOfCells())]
rows = sorted(set(vf.matrix.tocoo().row.tolist()))
sums = np.asarray(vf.matrix.sum(axis=1)).ravel()[mine]
# The per-cell arrays are by global id, as the matrix: 0 for the others' cells.
adds_up = np.abs(sums + vf.sky[mine] + vf.back_face[mine] - 1).max() < 1e-12
others = np.setdiff1d(np.arange(n), mine)
by_id = (len(vf.sky) == n and list(vf.cell_id) == mine and
         not np.any(vf.row_sum[others] + vf.sky[others] + vf.back_face[others]))
if rows != sorted(mine) or not adds_up or not by_id or vf.matrix.shape != (n, n):
    ok = False
    print("process %d: rows %s.. (own %s..), adds up %s, by global id %s, shape %s"
          % (rank, rows[:3], sorted(mine)[:3], adds_up, by_id, vf.matrix.shape))
flags, total = vtkIntArray(), vtkIntArray()
flags.InsertNextValue(1 if ok else 0)
total.SetNumberOfValues(1)
c.AllReduce(flags, total, vtkCommunicator.SUM_OP)
if rank == 0 and total.GetValue(0) == size:
    print("HEMIRAD-MPI-VF OK %d" % size)
