"""Readers that reject what they cannot read (hemirad.mesh_checks,
hemirad.readers, hemirad.materials): non-finite numbers in .obj, .stl and
.ply files name the line or the element; empty, truncated files and
directories say so; material files that are not UTF-8 or nest too deep are
one-line errors with the file's name; materials= of a wrong type is a
TypeError naming the accepted types; a material file of 100,000 keys is
parsed and applied in seconds (it was quadratic: 18 s for 20,000 keys).
Files VTK's readers misread, read right: a UTF-8 byte order mark at the start
of an .obj (VTK dropped vertex 1), an ASCII .stl, a .ply, a legacy .vtk or a
material file gives the geometry of the file without it; uppercase ASCII STL
reads; a binary STL whose header starts "solid" (of 0 facets, or whose bytes
are all printable) reads as binary, not "truncated" ASCII.
"""
import json
import os
import pathlib
import shutil
import struct
import subprocess
import tempfile
import time

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

import hemirad
from hemirad import materials, pipeline, readers
from testing import check, finish, polydata
from vtkmodules.vtkIOGeometry import vtkSTLWriter
from vtkmodules.vtkIOLegacy import vtkPolyDataWriter
from vtkmodules.vtkIOPLY import vtkPLYWriter
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter, vtkXMLUnstructuredGridWriter

PVPYTHON = shutil.which("pvpython")
work = tempfile.mkdtemp(prefix="hemirad-reader-errors-")
box = pipeline.cornell_box(2)  # 76 quads


def path_of(name):
    return os.path.join(work, name)


def write(name, content):
    with open(path_of(name), "wb" if isinstance(content, bytes) else "w") as f:
        f.write(content)
    return path_of(name)


def read_error(path):
    """read_surface's PipelineError message, or None when it reads."""
    try:
        readers.read_surface(path)
    except pipeline.PipelineError as e:
        return str(e)
    return None


def rejected(path, *needles, what):
    message = read_error(path)
    check(message is not None and message.startswith("cannot read '%s'" % path) and
          all(n in message for n in needles) and "\n" not in message,
          "%s: one line naming the file and %s (%s)" % (what, " | ".join(needles), message))


def vtk_write(writer, data, name, **modes):
    writer.SetFileName(path_of(name))
    writer.SetInputData(data)
    for mode, value in modes.items():
        getattr(writer, "Set" + mode)(value)
    writer.Write()
    return path_of(name)


def cut(path, name, keep):
    """A copy of the first `keep` bytes (a negative `keep`: all but the last)."""
    with open(path, "rb") as f:
        data = f.read()
    return write(name, data[:keep])


# --- Empty files, directories, missing files. ---
for ext in (".obj", ".stl", ".ply", ".vtp", ".vtu", ".vtk"):
    rejected(write("empty" + ext, ""), "the file is empty", what="an empty " + ext)
os.mkdir(path_of("x.vtp"))
rejected(path_of("x.vtp"), "is a directory", what="a directory named x.vtp")
check(read_error(path_of("none.obj")) == "no such file: '%s'" % path_of("none.obj"),
      "a missing file: no such file")

# --- OBJ: non-finite and malformed numbers, faces cut short. ---
CORNERS = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
for word in ("inf", "nan", "-inf", "1e999"):
    rejected(write("bad.obj", "# a triangle\nv 0 0 0\nv 1 %s 0\nv 0 1 0\nf 1 2 3\n" % word),
             "line 3", "'%s' is not a finite number" % word, what="an .obj vertex with %s" % word)
rejected(write("bad.obj", CORNERS + "vn 0 0 nan\nf 1 2 3\n"), "line 4", "'nan'",
         what="an .obj normal with nan")
rejected(write("bad.obj", CORNERS + "v 1 x 0\nf 1 2 3\n"), "line 4", "'x' is not a number",
         what="an .obj vertex with a word")
rejected(write("bad.obj", CORNERS + "f 1 2 3\nf 1 2"), "line 5", "3 or more vertices",
         "truncated", what="an .obj whose last face is cut short")
rejected(write("bad.obj", CORNERS + "f 1 2 3\nf 1 2 4\n"), "line 5", "vertex 4",
         "3 vertices", what="an .obj face using a vertex it lacks")
good = write("good.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nusemtl a\n"
             "f 1/1/1 2/1/1 3/1/1\nusemtl b\nf 1//1 3//1 4//1\n")
surface = readers.read_surface(good)
check(surface.GetNumberOfPolys() == 2 and readers.surface_names(surface) == ["a", "b"],
      "a good .obj (texture and normal indices) reads, with its materials")

# --- STL, binary and ASCII. ---
binary = vtk_write(vtkSTLWriter(), box, "box.stl", FileType=2)
ascii_stl = vtk_write(vtkSTLWriter(), box, "box_ascii.stl", FileType=1)
check(readers.read_surface(binary).GetNumberOfCells() == 152 and
      readers.read_surface(ascii_stl).GetNumberOfCells() == 152,
      "good binary and ASCII .stl files read (152 triangles)")
data = bytearray(open(binary, "rb").read())
data[84 + 50 * 7 + 12 + 4:84 + 50 * 7 + 12 + 8] = struct.pack("<f", float("nan"))
rejected(write("nan.stl", bytes(data)), "facet 7", "non-finite", "nan",
         what="a binary .stl with a NaN in facet 7")
rejected(cut(binary, "short.stl", -30), "truncated", "announces 152 facets",
         what="a binary .stl cut short")
def bad_vertex(stl, keyword, value, name):
    """A copy of the ASCII .stl `stl` (as `name`) whose first `keyword`
    line reads `keyword 0 value 0`, and that line's number."""
    text = open(stl).read().splitlines(True)
    line = next(i for i, t in enumerate(text) if t.strip().startswith(keyword))
    text[line] = "      %s 0 %s 0\n" % (keyword, value)
    return write(name, "".join(text)), line + 1


path, line = bad_vertex(ascii_stl, "vertex", "inf", "inf_ascii.stl")
rejected(path, "line %d" % line, "'inf'", what="an ASCII .stl with inf")
rejected(cut(ascii_stl, "short_ascii.stl", len(open(ascii_stl).read()) // 2), "truncated",
         "endsolid", what="an ASCII .stl cut short")

# --- PLY, ASCII and binary. ---
ascii_ply = vtk_write(vtkPLYWriter(), box, "box_ascii.ply", FileType=1)
binary_ply = vtk_write(vtkPLYWriter(), box, "box.ply", FileType=2)
check(readers.read_surface(ascii_ply).GetNumberOfCells() == 76 and
      readers.read_surface(binary_ply).GetNumberOfCells() == 76, "good .ply files read (76 quads)")
text = open(ascii_ply).read().splitlines(True)
first = text.index("end_header\n") + 1
text[first + 5] = "0 nan 0\n"
rejected(write("nan.ply", "".join(text)), "line %d" % (first + 6), "vertex 5", "'nan'",
         what="an ASCII .ply with nan in vertex 5")
rejected(write("short.ply", "".join(text[:-3]).replace("0 nan 0", "0 0 0")), "truncated",
         "'face' elements", what="an ASCII .ply cut short (VTK's reader aborts the process)")
raw = open(binary_ply, "rb").read()
start = raw.index(b"end_header\n") + len(b"end_header\n")
check(b"element vertex 171\nproperty float x\nproperty float y\nproperty float z\nelement face"
      in raw[:start], "vtkPLYWriter's vertices: three floats each")
data = bytearray(raw)
order = "<f" if b"little" in raw[:start] else ">f"
data[start + 3 * 12 + 8:start + 3 * 12 + 12] = struct.pack(order, float("inf"))  # z of vertex 3
rejected(write("inf.ply", bytes(data)), "z of vertex 3", "inf", what="a binary .ply with inf")
rejected(cut(binary_ply, "short_binary.ply", -10), "truncated", "'face' elements",
         what="a binary .ply cut short")

# --- VTK's own formats cut short. ---
writer = vtkXMLUnstructuredGridWriter()
writer.SetDataModeToBinary()
vtu = vtk_write(writer, pipeline.to_unstructured_grid(box), "box.vtu")
writer = vtkXMLPolyDataWriter()
writer.SetDataModeToBinary()
vtp = vtk_write(writer, box, "box.vtp")
legacy = vtk_write(vtkPolyDataWriter(), box, "box.vtk")
for path in (vtu, vtp):
    rejected(cut(path, "short" + path[-4:], len(open(path, "rb").read()) * 2 // 3), "truncated",
             "</VTKFile>", what="a %s cut short" % path[-4:])
rejected(cut(legacy, "short.vtk", 3000), "truncated?", what="a legacy .vtk cut short")
check(readers.read_surface(legacy).GetNumberOfCells() == 76, "a good legacy .vtk reads")

# --- STL: uppercase ASCII, binary files whose header starts "solid". ---
def geometry(path):
    """(cells, points as an array, cell point ids as lists) of read_surface(path)."""
    mesh = readers.read_surface(path)
    ids = [[mesh.GetCell(c).GetPointId(k) for k in range(mesh.GetCell(c).GetNumberOfPoints())]
           for c in range(mesh.GetNumberOfCells())]
    return mesh.GetNumberOfCells(), vtk_to_numpy(mesh.GetPoints().GetData()).copy(), ids


def same_geometry(path, reference):
    message = read_error(path)
    if message is not None:
        return message
    (n, p, c), (n0, p0, c0) = geometry(path), geometry(reference)
    return n == n0 and np.array_equal(p, p0) and c == c0


upper = write("upper.stl", open(ascii_stl).read().upper())  # SOLID, FACET, VERTEX, ENDSOLID
check(same_geometry(upper, ascii_stl) is True, "an uppercase ASCII .stl reads as the lowercase "
      "one (VTK reads it; it was refused as truncated): %s" % same_geometry(upper, ascii_stl))
rejected(cut(upper, "short_upper.stl", len(open(upper).read()) // 2), "truncated", "endsolid",
         what="an uppercase ASCII .stl cut short")
path, line = bad_vertex(upper, "VERTEX", "NAN", "nan_upper.stl")
rejected(path, "line %d" % line, "'NAN'", what="an uppercase ASCII .stl with NAN")
header = b"solid part, exported as binary".ljust(80, b" ")
empty_binary = write("empty_binary.stl", header + struct.pack("<I", 0))
message = read_error(empty_binary)
check(message is None and readers.read_surface(empty_binary).GetNumberOfCells() == 0,
      "a binary .stl of 0 facets, its header 'solid ...': no cells (it was 'truncated: an "
      "ASCII STL file ends with endsolid'; VTK takes it for ASCII): %s" % message)
# Two facets whose every byte is printable: VTK's reader takes the file for ASCII text.
corners = [b"AAAA", b"AABA", b"AAAB", b"BAAA", b"ABAA", b"AACA", b"CAAA", b"ACAA", b"AAAC"]
facet = b"AAAA" * 3 + b"".join(corners) + b"AA"
text_like = write("text_like_binary.stl", header + struct.pack("<I", 2) + facet + facet[::-1])
message = read_error(text_like)
expected = np.frombuffer(b"".join(corners), "<f4").reshape(3, 3)
if message is None:
    n, pts, cells = geometry(text_like)
    check(n == 2 and np.array_equal(pts[cells[0]], expected),
          "a binary .stl that looks like text reads as binary: 2 facets, the first %s" % pts[:3])
else:
    check(False, "a binary .stl that looks like text reads as binary: %s" % message)
bom_binary = write("bom_binary.stl", b"\xef\xbb\xbf" + open(binary, "rb").read()[3:])
check(same_geometry(bom_binary, binary) is True,
      "a binary .stl whose header starts with a byte order mark reads as it is")

# --- A UTF-8 byte order mark at the start of a text file: read as without it. ---
BOM = b"\xef\xbb\xbf"
plain_obj = write("plain.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 5 5 5\n"
                  "usemtl lamp\nf 1 2 3\nusemtl wall\nf 1 3 4\n")
bom_obj = write("bom.obj", BOM + open(plain_obj, "rb").read())
check(same_geometry(bom_obj, plain_obj) is True and
      readers.surface_names(readers.read_surface(bom_obj)) == ["lamp", "wall"],
      "an .obj starting with a byte order mark before 'v' reads as without it (VTK dropped "
      "vertex 1): %s" % same_geometry(bom_obj, plain_obj))
rejected(write("bom_short.obj", BOM + b"v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2"),
         "line 4", "3 or more vertices", what="an .obj with a byte order mark cut short")
rejected(write("bom_inf.obj", BOM + b"v inf 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n"), "line 1",
         "'inf' is not a finite number", what="an .obj with a byte order mark and inf on line 1")
for name, what, reference in (("ascii.stl", "an ASCII .stl", ascii_stl),
                              ("upper.stl", "an uppercase ASCII .stl", upper),
                              ("ascii.ply", "an ASCII .ply", ascii_ply),
                              ("binary.ply", "a binary .ply", binary_ply),
                              ("legacy.vtk", "a legacy .vtk", legacy)):
    bommed = write("bom_" + name, BOM + open(reference, "rb").read())
    check(same_geometry(bommed, reference) is True,
          "%s starting with a byte order mark reads as without it: %s"
          % (what, same_geometry(bommed, reference)))
rejected(write("bom_short.stl", BOM + open(ascii_stl, "rb").read()[:2000]), "truncated",
         "endsolid", what="an ASCII .stl with a byte order mark cut short")
text = (BOM + open(ascii_ply, "rb").read()).decode("utf-8").splitlines(True)
text[first + 5] = "0 nan 0\n"
rejected(write("bom_nan.ply", "".join(text).encode("utf-8")), "line %d" % (first + 6), "'nan'",
         what="an ASCII .ply with a byte order mark and nan in vertex 5")
bom_json = write("bom.json", BOM + b'{"lamp": {"emission": 1},\n "wall": {"reflectance": 0.5}}')
surface = readers.read_surface(bom_obj)
check(materials.apply(surface, bom_json) == {"lamp": 1, "wall": 1},
      "a material file starting with a byte order mark reads")
p = subprocess.run([PVPYTHON, "-m", "hemirad", bom_obj, "--materials", bom_json, "--prepare",
                    path_of("bom.vtp")], capture_output=True, text=True, timeout=300)
check(p.returncode == 0 and same_geometry(path_of("bom.vtp"), plain_obj) is True,
      "CLI: the .obj with a byte order mark, prepared: its geometry (%s)"
      % (p.stdout + p.stderr).strip()[-300:])

# --- The command line: one line, exit 2; a file without cells: a warning, exit 0. ---
p = subprocess.run([PVPYTHON, "-m", "hemirad", write("inf.obj", CORNERS.replace("1 0 0", "inf 0 0")
                    + "f 1 2 3\n"), "-o", path_of("o.vtu"), "--rays", "1000"],
                   capture_output=True, text=True, timeout=300)
check(p.returncode == 2 and p.stderr.strip() == "error: cannot read '%s': line 2: coordinate "
      "'inf' is not a finite number" % path_of("inf.obj"),
      "CLI on an .obj with inf: exit 2, one line (%s)" % p.stderr.strip()[-300:])
p = subprocess.run([PVPYTHON, "-m", "hemirad", write("comment.obj", "# nothing\n"), "-o",
                    path_of("o.vtu"), "--rays", "1000"], capture_output=True, text=True,
                   timeout=300)
check(p.returncode == 0 and "holds no cells" in p.stderr and "0 patches" in p.stdout and
      "Traceback" not in p.stderr,
      "CLI on an .obj without faces: a warning and an empty result, no traceback (%s)"
      % p.stderr.strip()[-300:])


# --- Material files: not UTF-8, nested too deep, of a wrong type. ---
def material_error(fn, *args, **kw):
    try:
        fn(*args, **kw)
    except materials.MaterialError as e:
        return str(e)
    return None


junk = write("junk.json", b'{"floor": {"reflectance": 0.5}}\n\xff\xfe\x00binary')
message = material_error(materials.load, junk)
check(message is not None and message.startswith("junk.json line 2:") and "UTF-8" in message
      and "\n" not in message, "a material file that is not UTF-8: one line (%s)" % message)
deep = write("deep.json", "[" * 100000 + "]" * 100000)
message = material_error(materials.load, deep)
check(message is not None and message.startswith("deep.json:") and "nested too deeply" in message,
      "a material file nested 100,000 deep: one line, no RecursionError (%s)" % message)
nested = {}
for _ in range(100000):
    nested = {"a": nested}
message = material_error(hemirad.solve, box, rays=1000, materials=nested)
check(message is not None and "nested too deeply" in message,
      "materials= a dict nested 100,000 deep: MaterialError (%s)" % message)
p = subprocess.run([PVPYTHON, "-m", "hemirad", "--materials", junk, "-o", path_of("o.vtu"),
                    "--rays", "1000", "--no-render"], capture_output=True, text=True, timeout=300)
check(p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1 and "junk.json" in p.stderr,
      "CLI --materials junk: exit 2, one line (%s)" % p.stderr.strip()[-300:])
for wrong in (42, 2.5, ["floor"], b"room.json"):
    try:
        hemirad.solve(box, rays=1000, materials=wrong)
        got = None
    except TypeError as e:
        got = e
    check(isinstance(got, TypeError) and isinstance(got, pipeline.PipelineError) and
          all(t in str(got) for t in ("materials is", "str or os.PathLike", "dict",
                                       "MaterialFile")),
          "hemirad.solve(materials=%r): a TypeError naming the accepted types (%s)" % (wrong, got))
try:
    materials.apply(pipeline.cornell_box(2), 42)
    got = None
except TypeError as e:
    got = str(e)
check(got is not None and "str or os.PathLike" in got and "not int" in got,
      "materials.apply(mesh, 42): TypeError (%s)" % got)
grey = write("grey.json", '{"*": {"reflectance": 0.25}}')
result = hemirad.solve(box, rays=1000, materials=pathlib.Path(grey))
check(result.stats["Iterations"] >= 1 and
      np.allclose(result.output.GetCellData().GetArray("Reflectance").GetTuple3(0), 0.25),
      "materials= a pathlib.Path is read")

# --- 100,000 keys: parsed and applied in seconds (linear). ---
n = 100000
corners = np.zeros((3 * n, 3))
corners[:, 0] = np.repeat(np.arange(n), 3) + np.tile([0, 1, 0], n)
corners[:, 1] = np.tile([0, 0, 1], n)
mesh = polydata(corners, [(3 * i, 3 * i + 1, 3 * i + 2) for i in range(n)])
readers.set_surfaces(mesh, np.arange(n), ["s%d" % i for i in range(n)])
big = write("big.json", json.dumps({"s%d" % i: {"reflectance": (i % 1000) / 1000.0}
                                    for i in range(n)}, indent=1))
start = time.time()
parsed = materials.load(big)
parsed_in = time.time() - start
counts = materials.apply(mesh, parsed)
applied_in = time.time() - start - parsed_in
refl = mesh.GetCellData().GetArray("Reflectance")
check(len(counts) == n and refl.GetTuple3(12345)[0] == 0.345 and refl.GetTuple3(99999)[0] == 0.999,
      "100,000 keys: every surface gets its own material")
check(parsed_in + applied_in < 20.0,
      "100,000 keys parsed in %.1f s and applied in %.1f s (bound 20 s; quadratic parsing took "
      "18 s for 20,000)" % (parsed_in, applied_in))
shutil.rmtree(work)
finish()
