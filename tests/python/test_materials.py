"""Material files and surfaces of users' meshes (hemirad.materials, hemirad.readers).

Real files written here: an .obj with two material groups, an .stl, a
multiblock .vtm and a partitioned collection .vtpc; the arrays they produce,
the solve with the materials, and the messages for mistakes in the file;
point and line cells (not patches) neither counted in a material nor in
need of a temperature; blocks of a multiblock that lack a material array
another block has get the filter's value for an absent one (Emission 0, the
default reflectance, emissivity 1, no temperature), other arrays not on every
block are dropped with one warning naming the array and the blocks.
"""
import json
import os
import shutil
import subprocess
import tempfile
import warnings

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk

import hemirad
from hemirad import materials, pipeline, readers
from testing import cell_array, check, finish, polydata
from vtkmodules.vtkCommonDataModel import (vtkCompositeDataSet, vtkMultiBlockDataSet,
                                           vtkPartitionedDataSet, vtkPolyData,
                                           vtkPartitionedDataSetCollection)
from vtkmodules.vtkIOGeometry import vtkSTLWriter
from vtkmodules.vtkIOXML import vtkXMLMultiBlockDataWriter

work = tempfile.mkdtemp(prefix="hemirad-materials-")
PVPYTHON = shutil.which("pvpython")


def write(name, text):
    path = os.path.join(work, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def error_of(fn, *args, **kw):
    try:
        fn(*args, **kw)
    except materials.MaterialError as e:
        return str(e)
    except pipeline.PipelineError as e:
        return "PipelineError: " + str(e)
    return None


# Two parallel unit squares 1 apart, facing each other: z=0 facing +z, z=1 facing -z.
SQUARES_V = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"

# --- OBJ: the usemtl materials are the surfaces, in order of first use. ---
obj = write("two.obj", SQUARES_V + "usemtl lamp\nf 1 2 3 4\nusemtl floor\nf 5 8 7 6\n")
mesh = pipeline.read_surface(obj)
check(mesh.GetNumberOfPolys() == 2, "the .obj reads as 2 polygons")
check(cell_array(mesh, "SurfaceId") is not None and
      cell_array(mesh, "SurfaceId").tolist() == [0, 1],
      "OBJ materials give SurfaceId [0, 1] (%s)" % cell_array(mesh, "SurfaceId"))
check(readers.surface_names(mesh) == ["lamp", "floor"],
      "SurfaceNames are the usemtl names in order, the first one right (ParaView 5.11's "
      "MaterialNames misnames it): %s" % readers.surface_names(mesh))

# A material reused later and faces before any usemtl.
obj3 = write("three.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
             "f 1 2 3\nusemtl red\nf 1 3 4\nusemtl white\nf 1 2 4\nusemtl red\nf 2 3 4\n")
m3 = pipeline.read_surface(obj3)
check(cell_array(m3, "SurfaceId").tolist() == [0, 1, 2, 1] and
      readers.surface_names(m3) == ["NO_MATERIAL", "red", "white"],
      "faces before usemtl are NO_MATERIAL, a reused material keeps its id (%s %s)"
      % (cell_array(m3, "SurfaceId"), readers.surface_names(m3)))
# Read by vtkOBJReader itself (MaterialIds, misnamed first material): hemirad.solve
# corrects it and gives the result of read_surface's own parsing, bitwise.
from vtkmodules.vtkIOGeometry import vtkOBJReader  # noqa: E402
reused = write("reused.obj", SQUARES_V + "usemtl lamp\nf 1 2 3\nusemtl floor\nf 5 8 7\nf 5 7 6\n"
               "usemtl lamp\nf 1 3 4\n")
rd = vtkOBJReader()
rd.SetFileName(reused)
rd.Update()
raw = rd.GetOutput()
fixed = vtkPolyData()
fixed.DeepCopy(raw)
names = readers.obj_reader_surfaces(fixed)
check([names[i] for i in cell_array(fixed, "SurfaceId")] == ["lamp", "floor", "floor", "lamp"],
      "obj_reader_surfaces corrects the reader's misnamed first material (%s, %s)"
      % (cell_array(fixed, "SurfaceId").tolist(), names))
rmat = write("reused.json", '{"lamp": {"emission": 3, "reflectance": 0}, "floor": {"reflectance": 0.5}}')
a = hemirad.solve(raw, strategy="Uniform", rays=20000, seed=1, materials=rmat).output
b = hemirad.solve(pipeline.read_surface(reused), strategy="Uniform", rays=20000, seed=1,
                  materials=rmat).output
check(np.array_equal(cell_array(a, "Radiosity"), cell_array(b, "Radiosity")) and
      cell_array(raw, "SurfaceId") is None,
      "hemirad.solve(vtkOBJReader output) uses its materials as surfaces, input untouched")

# Groups (g) when there is no usemtl.
objg = write("groups.obj", SQUARES_V + "g top\nf 5 8 7 6\ng bottom\nf 1 2 3 4\n")
mg = pipeline.read_surface(objg)
check(readers.surface_names(mg) == ["top", "bottom"] and
      cell_array(mg, "SurfaceId").tolist() == [0, 1], "without usemtl the g groups are the surfaces")
plain = pipeline.read_surface(write("plain.obj", SQUARES_V + "f 1 2 3 4\nf 5 8 7 6\n"))
check(cell_array(plain, "SurfaceId") is None, "an .obj without usemtl or groups gets no SurfaceId")

# Materials by name, RGB and grey; the lamp's radiosity is its emission (reflectance 0).
mat = write("two.json", """{
  "lamp": {"emission": [10, 8, 6], "reflectance": 0},
  "floor": {"reflectance": [0.7, 0.5, 0.3]}
}
""")
counts = materials.apply(mesh, mat)
check(counts == {"lamp": 1, "floor": 1}, "apply reports the cells per key: %s" % counts)
check(np.array_equal(cell_array(mesh, "Reflectance"), [[0, 0, 0], [0.7, 0.5, 0.3]]) and
      np.array_equal(cell_array(mesh, "Emission"), [[10, 8, 6], [0, 0, 0]]),
      "Reflectance and Emission arrays per surface")
out, stats = hemirad.solve(pipeline.read_surface(obj), strategy="Uniform", rays=200000, seed=1,
                           materials=mat)
rad = cell_array(out, "Radiosity")
check(np.array_equal(rad[0], [10, 8, 6]), "lamp: Radiosity = Emission exactly (rho 0): %s" % rad[0])
# Unit squares 1 apart: view factor 0.19982; floor B = rho * E * F.
F = 0.1998243
err = cell_array(out, "RadiosityStdError")[1]
expect = np.array([0.7, 0.5, 0.3]) * np.array([10, 8, 6]) * F
check(np.all(np.abs(rad[1] - expect) < 5 * err + 1e-12) and np.all(err > 0),
      "floor: Radiosity = rho E F within 5 standard errors (%s vs %s, se %s)" % (rad[1], expect, err))
check(np.allclose(stats["TotalEmittedPower"], [10, 8, 6], rtol=1e-12),
      "stats: TotalEmittedPower = emission x area (%s)" % (stats["TotalEmittedPower"],))

# --- STL: no surfaces; "*" sets every cell; an id is an error. ---
stl = os.path.join(work, "sq.stl")
w = vtkSTLWriter()
w.SetFileName(stl)
w.SetInputData(pipeline.read_surface(write("sq.obj", SQUARES_V + "f 1 2 3 4\nf 5 8 7 6\n")))
w.Write()
smesh = pipeline.read_surface(stl)
check(smesh.GetNumberOfCells() == 4 and cell_array(smesh, "SurfaceId") is None,
      "the .stl reads as 4 triangles without surfaces")
materials.apply(smesh, {"*": {"reflectance": 0.25, "emission": 3}})
check(np.array_equal(cell_array(smesh, "Reflectance"), np.full((4, 3), 0.25)) and
      np.array_equal(cell_array(smesh, "Emission"), np.full((4, 3), 3.0)),
      "\"*\" gives every STL cell its material")
msg = error_of(materials.apply, smesh, write("stl_id.json", '{\n  "0": {"reflectance": 0.1}\n}\n'))
check(msg is not None and "stl_id.json line 2, key \"0\"" in msg and "no \"SurfaceId\" cell array"
      in msg, "an id for a mesh without surfaces: %s" % msg)

# --- PLY: no surfaces either; "*" applies. ---
from vtkmodules.vtkIOPLY import vtkPLYWriter  # noqa: E402
ply = os.path.join(work, "sq.ply")
w = vtkPLYWriter()
w.SetFileName(ply)
w.SetInputData(pipeline.read_surface(os.path.join(work, "sq.obj")))
w.Write()
pmesh = pipeline.read_surface(ply)
materials.apply(pmesh, {"*": {"reflectance": [0.1, 0.2, 0.3]}})
check(pmesh.GetNumberOfCells() == 2 and
      np.array_equal(cell_array(pmesh, "Reflectance"), [[0.1, 0.2, 0.3]] * 2),
      "a .ply's cells all get the \"*\" material")

# --- Multiblock .vtm: every block a surface named by its block name. ---
obj_lamp = pipeline.read_surface(write("lamp.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"))
obj_floor = pipeline.read_surface(write("floor.obj", "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                                        "f 1 4 3\nf 1 3 2\n"))
mb = vtkMultiBlockDataSet()
mb.SetNumberOfBlocks(2)
for i, (name, pd) in enumerate((("ceiling lamp", obj_lamp), ("floor", obj_floor))):
    mb.SetBlock(i, pd)
    mb.GetMetaData(i).Set(vtkCompositeDataSet.NAME(), name)
vtm = os.path.join(work, "scene.vtm")
mw = vtkXMLMultiBlockDataWriter()
mw.SetFileName(vtm)
mw.SetInputData(mb)
mw.SetDataModeToBinary()  # not appended (Debian 12's expat)
mw.Write()
merged = pipeline.read_surface(vtm)
check(merged.GetNumberOfCells() == 3 and cell_array(merged, "SurfaceId").tolist() == [0, 1, 1],
      "the .vtm merges into 3 cells with SurfaceId [0, 1, 1] (%s)" % cell_array(merged, "SurfaceId"))
check(readers.surface_names(merged) == ["ceiling lamp", "floor"],
      "block names are the surface names: %s" % readers.surface_names(merged))
vmat = write("vtm.json", '{"ceiling lamp": {"emission": 5, "reflectance": 0},\n'
             ' "floor": {"reflectance": 0.6}}\n')
sol = hemirad.solve(merged, strategy="Uniform", rays=100000, seed=2, materials=vmat)
check(cell_array(merged, "Reflectance") is None, "hemirad.solve leaves the caller's mesh unchanged")
check(np.array_equal(cell_array(sol.output, "Radiosity")[0], [5, 5, 5]) and
      np.array_equal(cell_array(sol.output, "Reflectance")[1:], np.full((2, 3), 0.6)),
      "the .vtm solves with materials by block name")
# The multiblock object itself goes into hemirad.solve too.
sol2 = hemirad.solve(mb, strategy="Uniform", rays=100000, seed=2, materials=vmat)
check(np.array_equal(cell_array(sol2.output, "Radiosity"), cell_array(sol.output, "Radiosity")),
      "hemirad.solve(multiblock) = hemirad.solve(the .vtm read back), bitwise")

# --- Partitioned data set collection: a block's partitions are one surface. ---
pdc = vtkPartitionedDataSetCollection()
pdc.SetNumberOfPartitionedDataSets(2)
p0 = vtkPartitionedDataSet()
p0.SetNumberOfPartitions(1)
p0.SetPartition(0, obj_lamp)
p1 = vtkPartitionedDataSet()
p1.SetNumberOfPartitions(2)
p1.SetPartition(0, obj_floor)
p1.SetPartition(1, obj_floor)
pdc.SetPartitionedDataSet(0, p0)
pdc.SetPartitionedDataSet(1, p1)
pdc.GetMetaData(0).Set(vtkCompositeDataSet.NAME(), "lamp")
pdc.GetMetaData(1).Set(vtkCompositeDataSet.NAME(), "floor")
mpdc = readers.merge_blocks(pdc)
check(cell_array(mpdc, "SurfaceId").tolist() == [0, 1, 1, 1, 1] and
      readers.surface_names(mpdc) == ["lamp", "floor"],
      "a partitioned collection: one surface per partitioned data set (%s)"
      % cell_array(mpdc, "SurfaceId"))
try:
    from vtkmodules.vtkIOParallelXML import vtkXMLPartitionedDataSetCollectionWriter
    vtpc = os.path.join(work, "scene.vtpc")
    pw = vtkXMLPartitionedDataSetCollectionWriter()
    pw.SetFileName(vtpc)
    pw.SetInputData(pdc)
    pw.SetDataModeToBinary()
    pw.Write()
    back = pipeline.read_surface(vtpc)
    check(cell_array(back, "SurfaceId").tolist() == [0, 1, 1, 1, 1],
          "the .vtpc file reads back with one surface per block")
except ImportError:
    check(False, "vtkXMLPartitionedDataSetCollectionWriter is missing from this ParaView")
dup = vtkMultiBlockDataSet()
dup.SetNumberOfBlocks(2)
for i in range(2):
    dup.SetBlock(i, obj_lamp)
    dup.GetMetaData(i).Set(vtkCompositeDataSet.NAME(), "same")
msg = error_of(readers.merge_blocks, dup)
check(msg is not None and "blocks 0 and 1 are both named \"same\"" in msg, "duplicate block names: %s" % msg)

# --- Blocks with different arrays: material arrays filled, others dropped with a warning. ---
# vtkAppendPolyData keeps only the arrays every block has (of one type and
# number of components): a lamp block's Emission was dropped, "no patch emits
# light". The blocks without a material array get what the filter takes when
# it is absent; any other array dropped is named in a warning.
def with_arrays(mesh, **arrays):
    copy = vtkPolyData()
    copy.DeepCopy(mesh)
    for name, values in arrays.items():
        a = numpy_to_vtk(np.asarray(values), deep=1)
        a.SetName(name)
        copy.GetCellData().AddArray(a)
    return copy


def multiblock(path, blocks):
    m = vtkMultiBlockDataSet()
    m.SetNumberOfBlocks(len(blocks))
    for i, (name, pd) in enumerate(blocks):
        m.SetBlock(i, pd)
        m.GetMetaData(i).Set(vtkCompositeDataSet.NAME(), name)
    w = vtkXMLMultiBlockDataWriter()
    w.SetFileName(path)
    w.SetInputData(m)
    w.SetDataModeToBinary()
    w.Write()
    return path


lamp_block = with_arrays(obj_lamp, Emission=[[5.0, 4.0, 3.0]], Reflectance=[0.0])
floor_block = with_arrays(obj_floor, Reflectance=np.array([0.6, 0.6], dtype=np.float32),
                          Tag=np.array([1, 2], dtype=np.int32))
partial = multiblock(os.path.join(work, "partial.vtm"), [("lamp", lamp_block),
                                                         ("floor", floor_block)])
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    pm = pipeline.read_surface(partial)
said = [str(w.message) for w in caught if issubclass(w.category, hemirad.HemiRadWarning)]
check(np.array_equal(cell_array(pm, "Emission"), [[5, 4, 3], [0, 0, 0], [0, 0, 0]]),
      "Emission only on the lamp block: the floor's cells get 0 (%s)"
      % cell_array(pm, "Emission"))
check(cell_array(pm, "Reflectance") is not None and
      np.allclose(cell_array(pm, "Reflectance").ravel(), [0, 0.6, 0.6], rtol=0, atol=1e-7),
      "Reflectance of float and double blocks kept (%s)" % cell_array(pm, "Reflectance"))
check(said == ["'%s': cell array 'Tag' of block 'floor' is dropped from the merged mesh: "
               "block 'lamp' has none" % partial],
      "one warning naming the dropped array and the block without it: %s" % said)
whole = with_arrays(polydata([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1),
                              (1, 1, 1), (0, 1, 1)], [(0, 1, 2, 3), (4, 7, 6), (4, 6, 5)]),
                    Emission=[[5.0, 4.0, 3.0], [0.0] * 3, [0.0] * 3], Reflectance=[0.0, 0.6, 0.6],
                    SurfaceId=np.array([0, 1, 1], dtype=np.int32))
a = hemirad.solve(pm, strategy="Uniform", rays=50000, seed=3)
b = hemirad.solve(whole, strategy="Uniform", rays=50000, seed=3)
check(a.stats["TotalEmittedPower"][0] == 5.0 and
      np.allclose(cell_array(a.output, "Radiosity"), cell_array(b.output, "Radiosity"),
                  rtol=1e-6, atol=0),
      "the merged blocks solve as the one mesh with every array (%s W emitted)"
      % (a.stats["TotalEmittedPower"],))
# A block without Reflectance gets the default reflectance (--default-reflectance).
no_rho = multiblock(os.path.join(work, "no_rho.vtm"), [
    ("lamp", with_arrays(obj_lamp, Emission=[[5.0, 4.0, 3.0]], Reflectance=[[0.0, 0.1, 0.2]])),
    ("floor", obj_floor)])
prepared = os.path.join(work, "no_rho.vtp")
p = subprocess.run([PVPYTHON, "-m", "hemirad", no_rho, "--default-reflectance", "0.3",
                    "--prepare", prepared], capture_output=True, text=True, timeout=300)
back = pipeline.read_surface(prepared) if p.returncode == 0 else None
check(back is not None and
      np.array_equal(cell_array(back, "Reflectance"), [[0, 0.1, 0.2], [0.3] * 3, [0.3] * 3]) and
      p.stderr.strip() == "",
      "CLI: a block without Reflectance gets --default-reflectance, no warning (%s %s)"
      % (back and cell_array(back, "Reflectance"), p.stderr.strip()[-300:]))
p = subprocess.run([PVPYTHON, "-m", "hemirad", partial, "--prepare", prepared],
                   capture_output=True, text=True, timeout=300)
check(p.returncode == 0 and p.stderr.strip() == "warning: '%s': cell array 'Tag' of block "
      "'floor' is dropped from the merged mesh: block 'lamp' has none" % partial,
      "CLI: the dropped array is one warning line (%s)" % p.stderr.strip()[-300:])
# Grey bodies: Emissivity defaults to 1; a block without Temperature has none,
# which a material file can give, else the filter names the cell.
hot = with_arrays(obj_lamp, Temperature=[400.0], Emissivity=[0.5])
grey_mb = vtkMultiBlockDataSet()
grey_mb.SetNumberOfBlocks(2)
grey_mb.SetBlock(0, hot)
grey_mb.SetBlock(1, obj_floor)
grey = readers.merge_blocks(grey_mb)
t, e = cell_array(grey, "Temperature"), cell_array(grey, "Emissivity")
check(t is not None and t[0] == 400 and np.isnan(t[1:]).all() and
      e is not None and e.tolist() == [0.5, 1, 1],
      "Temperature NaN (none) and Emissivity 1 for the block without them (%s %s)" % (t, e))
try:
    hemirad.solve(grey, rays=1000)
    check(False, "a block without Temperature: no error")
except pipeline.PipelineError as e:
    check("cell 1" in str(e) and "Temperature" in str(e),
          "a block without Temperature: the filter names its first cell (%s)" % e)
sol = hemirad.solve(grey, rays=1000, materials={"block2": {"temperature": 300}})  # flat index 2
check(np.array_equal(cell_array(sol.output, "Emissivity"), [0.5, 1, 1]),
      "a material file gives the block its temperature; the emissivities stay")

# --- A SurfaceId array in a .vtp selects by id; unlisted cells keep the mesh's own. ---
pd = polydata([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], [(0, 1, 2), (0, 2, 3)],
              reflectance=[0.1, 0.2])
readers.set_surfaces(pd, [4, 7], [])
materials.apply(pd, {"7": {"reflectance": 0.9}})
check(np.array_equal(cell_array(pd, "Reflectance"), [[0.1] * 3, [0.9] * 3]),
      "key \"7\" sets SurfaceId 7, the other cell keeps its Reflectance")

# --- Mistakes: the file, the line and the key. ---
cases = [
    ("malformed", '{\n  "lamp": {"emission": 5}\n  "floor": {}\n}\n',
     ["malformed.json line 3, column 3", "malformed JSON", "delimiter"]),
    ("unknown_name", '{\n  "lamp": {"emission": 5},\n  "flor": {"reflectance": 0.5}\n}\n',
     ["unknown_name.json line 3, key \"flor\"", "no surface is named \"flor\"",
      "lamp (0), floor (1)"]),
    ("bad_reflectance", '{\n  "lamp": {"emission": 5},\n  "floor": {\n    "reflectance": '
     '[0.5, 1.5, 0.2]\n  }\n}\n',
     ["bad_reflectance.json line 4, key \"floor\" / \"reflectance\"", "1.5 (channel 1)",
      "[0, 1)"]),
    ("negative_emission", '{"lamp":\n {"emission": -2}}', [
        "negative_emission.json line 2, key \"lamp\" / \"emission\"", "-2", ">= 0"]),
    ("nan_emission", '{"lamp": {"emission": NaN}}', ["line 1, key \"lamp\" / \"emission\"",
                                                     "NaN", "finite"]),
    ("two_values", '{"lamp": {"emission": [1, 2]}}', ["has 2 values", "1 (grey) or 3"]),
    ("text_value", '{"lamp": {"reflectance": "white"}}', ["\"white\" is not a number"]),
    ("bool_value", '{"lamp": {"reflectance": true}}', ["true is not a number"]),
    ("unknown_property", '{\n\n "lamp": {"reflectence": 0.5}}',
     ["line 3, key \"lamp\" / \"reflectence\"", "unknown property"]),
    ("not_object", '{"lamp": 0.5}', ["key \"lamp\"", "must be an object"]),
    ("top_list", '[1, 2]', ["must be a JSON object"]),
    ("duplicate", '{"lamp": {"emission": 1},\n "lamp": {"emission": 2}}',
     ["duplicate.json line 2, key \"lamp\" appears more than once (also line 1)"]),
    ("unknown_id", '{"9": {"reflectance": 0.5}}', ["line 1, key \"9\"", "no cell has SurfaceId 9"]),
]
for name, text, parts in cases:
    path = write(name + ".json", text)
    msg = error_of(materials.apply, pipeline.read_surface(obj), path)
    check(msg is not None and all(p in msg for p in parts),
          "%s: the message has %s (%s)" % (name, parts, msg))
msg = error_of(materials.load, os.path.join(work, "absent.json"))
check(msg is not None and "cannot read the material file" in msg, "a missing file: %s" % msg)

# --- The command line: --materials, and a mistake is exit 2 without a traceback. ---
p = subprocess.run([PVPYTHON, "-m", "hemirad", obj, "--materials", mat, "-o",
                    os.path.join(work, "cli.vtu"), "--rays", "20000", "--strategy", "Uniform"],
                   capture_output=True, text=True, timeout=300)
check(p.returncode == 0 and "materials: lamp (1 cells), floor (1 cells)" in p.stdout,
      "CLI --materials reports the cells per key (%s)" % (p.stdout + p.stderr)[-300:])
p = subprocess.run([PVPYTHON, "-m", "hemirad", obj, "--materials",
                    os.path.join(work, "unknown_name.json"), "-o", os.path.join(work, "x.vtu")],
                   capture_output=True, text=True, timeout=300)
check(p.returncode == 2 and "unknown_name.json line 3, key \"flor\"" in p.stderr and
      "Traceback" not in p.stderr, "CLI: a bad material file is exit 2 with the line and key (%s)"
      % p.stderr.strip()[-300:])

# Point and line cells (which the filter drops) are not counted as cells of a
# material: "* (4 cells)" for the 2 patches "*" gets here; nor do they need a
# temperature ("2 cells get no temperature (the first is cell 0)").
lp = write("points_lines.obj", SQUARES_V + "p 1\nl 1 2 3\nusemtl lamp\nf 1 2 3 4\n"
           "usemtl floor\nf 5 8 7 6\nusemtl wall\nf 1 5 6 2\n")
mat_lp = write("points_lines.json", json.dumps({"lamp": {"emission": 1, "reflectance": 0},
                                                "*": {"reflectance": 0.5}}))
p = subprocess.run([PVPYTHON, "-m", "hemirad", lp, "--materials", mat_lp, "-o",
                    os.path.join(work, "lp.vtu"), "--rays", "20000"],
                   capture_output=True, text=True, timeout=300)
check(p.returncode == 0 and "materials: lamp (1 cells), * (2 cells)" in p.stdout,
      "CLI: point and line cells are not counted in a material (%s)"
      % (p.stdout + p.stderr)[-300:])
grey_lp = {"lamp": {"temperature": 400}, "floor": {"temperature": 300},
           "wall": {"temperature": 300}}
mesh_lp = pipeline.read_surface(lp)
counts = error_of(materials.apply, mesh_lp, grey_lp) or materials.apply(mesh_lp, grey_lp)
check(counts == {"lamp": 1, "floor": 1, "wall": 1} and
      cell_array(mesh_lp, "Temperature")[2:].tolist() == [400, 300, 300],
      "a grey-body file need not give the point and line cells a temperature (%s)" % counts)

# --prepare: the mesh with its material arrays as a .vtp, for the GUI; solving it
# gives bitwise the result of solving the .obj with --materials.
prep = os.path.join(work, "prepared.vtp")
p = subprocess.run([PVPYTHON, "-m", "hemirad", obj, "--materials", mat, "--prepare", prep],
                   capture_output=True, text=True, timeout=300)
check(p.returncode == 0 and "wrote %s (2 cells, not solved)" % prep in p.stdout,
      "--prepare writes the mesh without solving (%s)" % (p.stdout + p.stderr)[-200:])
back = pipeline.read_surface(prep)
check(readers.surface_names(back) == ["lamp", "floor"] and
      np.array_equal(cell_array(back, "Emission"), [[10, 8, 6], [0, 0, 0]]) and
      cell_array(back, "Radiosity") is None,
      "the prepared .vtp has SurfaceNames, the materials and no result")
a = hemirad.solve(back, strategy="Uniform", rays=50000, seed=5).output
b = hemirad.solve(pipeline.read_surface(obj), strategy="Uniform", rays=50000, seed=5,
                  materials=mat).output
check(np.array_equal(cell_array(a, "Radiosity"), cell_array(b, "Radiosity")),
      "solving the prepared .vtp = solving the .obj with the material file, bitwise")

shutil.rmtree(work, ignore_errors=True)
finish()
