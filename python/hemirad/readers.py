"""Meshes for the filter: mesh files, the Cornell box, and their surfaces.

Surfaces (for material files, see :mod:`hemirad.materials`) are the integer
cell array ``SurfaceId`` with their names in the field array
``SurfaceNames`` (index = surface id):

- ``.obj``: the ``usemtl`` materials, in order of first use (faces before the
  first ``usemtl`` are ``NO_MATERIAL``); without ``usemtl``, the ``g`` groups.
  (ParaView 5.11's vtkOBJReader also writes ``MaterialIds``/``MaterialNames``,
  but it names the first material wrongly when no face precedes the first
  ``usemtl``; the file's own statements are used instead.)
- multiblock (``.vtm``) and partitioned-dataset-collection (``.vtpc``)
  files: every leaf block (every partitioned data set) is one surface, named
  by its block name (``block<N>`` when it has none); the blocks are merged
  into one vtkPolyData (a material array only some blocks have is filled
  for the others, see merge_blocks).
- ``.vtp``/``.vtu``/``.vtk``: a ``SurfaceId`` cell array when the file has one
  (names from a ``SurfaceNames`` field array, if any).
- ``.stl``/``.ply`` and files without any of these: no surfaces.
"""
import contextlib
import io
import os
import shutil
import tempfile

import numpy as np

from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkCommand, vtkIntArray, vtkStringArray
from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet, vtkPolyData

from .HemiRadFilters import vtkCornellBoxSource
from .errors import PipelineError, collect, strip_vtk_prefix
from .mesh_checks import (check_file, check_ply, check_stl, check_xml_end, obj_statements,
                          vtk_copy_start)

READERS = {
    ".vtp": ("vtkmodules.vtkIOXML", "vtkXMLPolyDataReader"),
    ".vtu": ("vtkmodules.vtkIOXML", "vtkXMLUnstructuredGridReader"),
    ".vtk": ("vtkmodules.vtkIOLegacy", "vtkDataSetReader"),
    ".stl": ("vtkmodules.vtkIOGeometry", "vtkSTLReader"),
    ".ply": ("vtkmodules.vtkIOPLY", "vtkPLYReader"),
    ".obj": ("vtkmodules.vtkIOGeometry", "vtkOBJReader"),
    ".vtm": ("vtkmodules.vtkIOXML", "vtkXMLMultiBlockDataReader"),
    ".vtpc": ("vtkmodules.vtkIOXML", "vtkXMLPartitionedDataSetCollectionReader"),
}
SURFACE_NAMES = "SurfaceNames"
#: The checks made before VTK reads a file (see hemirad.mesh_checks); the
#: .obj one also returns each face's usemtl and g names.
CHECKS = {".obj": obj_statements, ".stl": check_stl, ".ply": check_ply, ".vtp": check_xml_end,
          ".vtu": check_xml_end, ".vtm": check_xml_end, ".vtpc": check_xml_end}


# --- Files and sources ----------------------------------------------------

def read_surface(path, surface_array="SurfaceId", fills=None):
    """Reads a mesh file and returns its surface as vtkPolyData.

    Surfaces for materials: an .obj file's usemtl materials (or g groups)
    and a multiblock (.vtm) or partitioned data set collection's (.vtpc)
    blocks become the integer cell array `surface_array` with their names in
    the field array SurfaceNames; blocks are merged into one vtkPolyData
    (merge_blocks: `fills` for the material arrays only some blocks have, a
    HemiRadWarning for other arrays it drops). Other data sets: their outer
    surface. Raises PipelineError for a file
    that is missing, a directory, empty, of an unknown kind or unreadable,
    and for an .obj, .stl or .ply file with a non-finite number or cut short
    (naming the line or the element: hemirad.mesh_checks).
    """
    ext = os.path.splitext(path)[1].lower()
    if ext not in READERS:
        raise PipelineError("cannot read '%s': the extension must be one of %s"
                            % (path, " ".join(sorted(READERS))))
    check_file(path)
    checked = CHECKS[ext](path) if ext in CHECKS else None
    data = _read(path, ext)
    if data.IsA("vtkCompositeDataSet"):
        try:
            return merge_blocks(data, surface_array, fills, source=path)
        except PipelineError as e:
            raise PipelineError("'%s': %s" % (path, e)) from None
    if isinstance(data, vtkPolyData) and ext == ".obj":
        obj_surfaces(data, path, surface_array, faces=checked)
    return as_surface(data, surface_array)


def _read(path, ext):
    """The data object of a mesh file (PipelineError with the reader's message).
    A file VTK would misread as it is (mesh_checks.vtk_copy_start: a UTF-8
    byte order mark, a binary .stl that looks like text) is read through a
    corrected copy in a temporary directory."""
    start = vtk_copy_start(path, ext)
    if start is None:
        return _read_as(path, path, ext)
    with tempfile.TemporaryDirectory(prefix="hemirad-read-") as directory:
        copy = os.path.join(directory, os.path.basename(path))
        with open(path, "rb") as src, open(copy, "wb") as dst:
            src.seek(start[0])
            dst.write(start[1])
            shutil.copyfileobj(src, dst, 1 << 24)
        return _read_as(copy, path, ext)


def _read_as(source, path, ext):
    """_read of the file `source`, its messages naming `path`."""
    module, cls = READERS[ext]
    reader = getattr(__import__(module, fromlist=[cls]), cls)()
    reader.SetFileName(source)
    errors = collect(reader, vtkCommand.ErrorEvent)
    failed = collect(reader.GetExecutive(), vtkCommand.ErrorEvent)  # its dump: not printed
    with _output_window() as shown:
        reader.Update()
    # The legacy reader's inner reader (not observable) only warns "Error
    # reading ascii data. Possible mismatch of datasize with declaration."
    # for a file cut short, and returns what it read.
    errors += ["%s (truncated?)" % line for line in shown.getvalue().splitlines()
               if line.startswith("Error reading")]
    errors = [e.replace(source, path) for e in errors]
    data = reader.GetOutputDataObject(0)
    if errors or failed or data is None:
        hint = ""
        if ext in (".vtp", ".vtu") and _has_appended_data(path):
            hint = (" (a known problem of ParaView 5.11 with Debian 12's expat: XML files with"
                    " appended data do not parse; save the file with binary or ascii data mode)")
        raise PipelineError("cannot read '%s': %s%s" % (
            path, strip_vtk_prefix(errors[-1]) if errors else "no data", hint))
    return data


@contextlib.contextmanager
def _output_window():
    """What VTK's objects without an observer say meanwhile, as a StringIO
    (its messages are also logged on the terminal by vtkLogger, as before)."""
    from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow
    before = vtkOutputWindow.GetInstance()
    window = vtkStringOutputWindow()
    vtkOutputWindow.SetInstance(window)
    text = io.StringIO()
    try:
        yield text
    finally:
        vtkOutputWindow.SetInstance(before)
        text.write(window.GetOutput())


def _has_appended_data(path):
    with open(path, "rb") as f:
        return b"<AppendedData" in f.read(1 << 20)


def cornell_box(resolution=8):
    """The Cornell box (vtkCornellBoxSource) with `resolution` patches per face edge."""
    src = vtkCornellBoxSource()
    src.SetResolution(resolution)
    src.Update()
    return src.GetOutput()


def as_surface(data, surface_array="SurfaceId", fills=None):
    """A vtkPolyData for the filter: polydata as is, composite data merged
    (one surface per block, merge_blocks with `fills`), other data sets'
    outer surface."""
    if data is None:
        raise PipelineError("no input data (None)")
    if isinstance(data, vtkPolyData):
        return data
    if data.IsA("vtkCompositeDataSet"):
        return merge_blocks(data, surface_array, fills)
    if data.IsA("vtkDataSet"):
        return _outer_surface(data)
    raise PipelineError("cannot solve a %s: give a vtkPolyData, another data set or a "
                        "multiblock of them" % data.GetClassName())


def _outer_surface(data):
    from vtkmodules.vtkFiltersGeometry import vtkDataSetSurfaceFilter
    s = vtkDataSetSurfaceFilter()
    s.SetInputData(data)
    s.Update()
    return s.GetOutput()


# --- Surfaces -------------------------------------------------------------

def set_surfaces(polydata, ids, names, surface_array="SurfaceId"):
    """Adds the integer cell array `surface_array` (one id per cell) and the
    field array SurfaceNames (names[i] is surface i's name)."""
    ids = np.asarray(ids, dtype=np.int32)
    if len(ids) != polydata.GetNumberOfCells():
        raise PipelineError("%d surface ids for %d cells" % (len(ids), polydata.GetNumberOfCells()))
    arr = numpy_to_vtk(ids, deep=1, array_type=vtkIntArray().GetDataType())
    arr.SetName(surface_array)
    polydata.GetCellData().AddArray(arr)
    polydata.GetFieldData().AddArray(_names_array(names))


def _names_array(names):
    s = vtkStringArray()
    s.SetName(SURFACE_NAMES)
    for n in names:
        s.InsertNextValue(n)
    return s


def surface_names(polydata):
    """The SurfaceNames field array as a list ([] when absent)."""
    a = polydata.GetFieldData().GetAbstractArray(SURFACE_NAMES)
    if a is None or not a.IsA("vtkStringArray"):
        return []
    return [a.GetValue(i) for i in range(a.GetNumberOfValues())]


def obj_surfaces(polydata, path, surface_array="SurfaceId", faces=None):
    """SurfaceId and SurfaceNames from an OBJ file's usemtl (or else g)
    statements (`faces`: mesh_checks.obj_statements(path), read again when
    None); returns the names, or [] when the file has neither (or when its
    faces do not match the reader's polygons, which is then left alone)."""
    faces = obj_statements(path) if faces is None else faces
    nv, nl = polydata.GetNumberOfVerts(), polydata.GetNumberOfLines()
    if not faces or len(faces) != polydata.GetNumberOfPolys() or polydata.GetNumberOfStrips():
        return []
    if any(m is not None for m, _ in faces):
        keys = [m or "NO_MATERIAL" for m, _ in faces]
    elif len({g for _, g in faces}) > 1:
        keys = [g or "default" for _, g in faces]
    else:
        return []
    names = list(dict.fromkeys(keys))
    index = {n: i for i, n in enumerate(names)}
    # Vertex and line cells come first in a vtkPolyData; the filter drops them.
    ids = [-1] * (nv + nl) + [index[k] for k in keys]
    set_surfaces(polydata, ids, names, surface_array)
    return names


def obj_reader_surfaces(polydata, surface_array="SurfaceId"):
    """SurfaceId and SurfaceNames from vtkOBJReader's MaterialIds cell array
    and MaterialNames field array, when the file itself is not at hand.

    ParaView 5.11's reader misnames the first material when no face comes
    before the first usemtl: its faces get id 1, whose name is NO_MATERIAL,
    while the name is at index 0 (which later uses of it get). Ids 1 are
    then renumbered 0. Returns the names ([] without those arrays)."""
    ids = polydata.GetCellData().GetArray("MaterialIds")
    names = polydata.GetFieldData().GetAbstractArray("MaterialNames")
    if ids is None or names is None or not names.IsA("vtkStringArray"):
        return []
    names = [names.GetValue(i) for i in range(names.GetNumberOfValues())]
    values = vtk_to_numpy(ids).reshape(-1).astype(np.int32)
    if len(names) > 1 and names[1] == "NO_MATERIAL" and names[0] != "NO_MATERIAL":
        values = np.where(values == 1, 0, values)
    set_surfaces(polydata, values, names, surface_array)
    return names


def is_obj_reader_output(polydata, surface_array="SurfaceId"):
    """True for vtkOBJReader output not read by read_surface: MaterialIds and
    MaterialNames, but no `surface_array`."""
    return (polydata.GetCellData().GetArray(surface_array) is None and
            polydata.GetCellData().GetArray("MaterialIds") is not None and
            polydata.GetFieldData().GetAbstractArray("MaterialNames") is not None)


# --- Composite data -------------------------------------------------------

def _block_name(info):
    if info is not None and info.Has(vtkCompositeDataSet.NAME()):
        return info.Get(vtkCompositeDataSet.NAME())
    return None


def _leaves(data):
    """(name or None, flat index, data set) of every leaf of a composite
    data set, depth first."""
    out = []
    it = data.NewIterator()
    it.UnRegister(None)
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        info = it.GetCurrentMetaData() if it.HasCurrentMetaData() else None
        out.append((_block_name(info), it.GetCurrentFlatIndex(), it.GetCurrentDataObject()))
        it.GoToNextItem()
    return out


def _blocks(data):
    """[(surface name, [data sets])]: a partitioned data set collection's
    partitioned data sets, or a multiblock's leaves."""
    if not data.IsA("vtkPartitionedDataSetCollection"):
        return [(label or "block%d" % flat, [leaf]) for label, flat, leaf in _leaves(data)]
    blocks = []
    for b in range(data.GetNumberOfPartitionedDataSets()):
        pds = data.GetPartitionedDataSet(b)
        label = _block_name(data.GetMetaData(b) if data.HasMetaData(b) else None)
        parts = [pds.GetPartition(p) for p in range(pds.GetNumberOfPartitions())]
        blocks.append((label or "block%d" % b, [p for p in parts if p is not None]))
    return blocks


def _check_unique(names):
    seen = {}
    for i, n in enumerate(names):
        if n in seen:
            raise PipelineError("blocks %d and %d are both named \"%s\": block names must be "
                                "unique to select materials by name" % (seen[n], i, n))
        seen[n] = i


def _tagged_polydata(part, sid, surface_array):
    """A block's polydata (its outer surface if not polygonal) with every
    cell's `surface_array` = sid."""
    if part.IsA("vtkPolyData"):
        pd = vtkPolyData()
        pd.ShallowCopy(part)
    else:
        pd = _outer_surface(part)
    ids = numpy_to_vtk(np.full(pd.GetNumberOfCells(), sid, dtype=np.int32), deep=1,
                       array_type=vtkIntArray().GetDataType())
    ids.SetName(surface_array)
    pd.GetCellData().AddArray(ids)
    return pd


def block_fills(reflectance_array="Reflectance", emission_array="Emission",
                default_reflectance=0.5, temperature_array="Temperature",
                emissivity_array="Emissivity"):
    """{material cell array: the value of a cell without it}: what the filter
    takes when the array is absent (DefaultReflectance, no emission,
    emissivity 1), and no temperature (NaN: a material file must give one, or
    the filter refuses the cell), for merge_blocks' blocks that lack an
    array another block has."""
    fills = {reflectance_array: default_reflectance, emission_array: 0.0,
             temperature_array: float("nan"), emissivity_array: 1.0}
    return {name: value for name, value in fills.items() if name}


def _fill_materials(parts, fills, surface_array):
    """Gives every part (polydata, ShallowCopy'd: its arrays can be replaced)
    each material array of `fills` that some part has: a part's own values,
    else the fill, all of them doubles of the same components (1, or 3 when
    any part has 3), so that vtkAppendPolyData keeps the array. An array
    with other components (the filter refuses them) is left alone."""
    for name, fill in fills.items():
        if name == surface_array:
            continue
        arrays = [pd.GetCellData().GetArray(name) for pd in parts]
        components = {a.GetNumberOfComponents() for a in arrays if a is not None}
        if not components or not components <= {1, 3}:
            continue
        width = max(components)
        for pd, a in zip(parts, arrays):
            n = pd.GetNumberOfCells()
            if a is None:
                values = np.full((n, width), fill, dtype=np.float64)
            else:
                values = vtk_to_numpy(a).astype(np.float64).reshape(n, -1)
                values = np.repeat(values, width // values.shape[1], axis=1)
            filled = numpy_to_vtk(np.ascontiguousarray(values), deep=1)
            filled.SetName(name)
            pd.GetCellData().RemoveArray(name)
            pd.GetCellData().AddArray(filled)


def _warn_dropped(parts, labels, merged, source):
    """A HemiRadWarning for each cell or point array of a part that the
    merged mesh lacks (vtkAppendPolyData keeps only the arrays every part
    has, of one type and number of components), naming the array and the
    blocks without it."""
    import warnings
    from .errors import HemiRadWarning
    where = "'%s': " % source if source else ""
    for kind, of in (("cell", lambda d: d.GetCellData()), ("point", lambda d: d.GetPointData())):
        kept = of(merged)
        names = {}
        for pd, label in zip(parts, labels):
            attributes = of(pd)
            for i in range(attributes.GetNumberOfArrays()):
                names.setdefault(attributes.GetAbstractArray(i).GetName(), []).append(label)
        for name, having in names.items():
            if name is None or kept.GetAbstractArray(name) is not None:
                continue
            lacking = list(dict.fromkeys(lb for pd, lb in zip(parts, labels)
                                         if of(pd).GetAbstractArray(name) is None))
            if lacking:
                why = "%s %s %s none" % ("block" if len(lacking) == 1 else "blocks",
                                         ", ".join("'%s'" % b for b in lacking),
                                         "has" if len(lacking) == 1 else "have")
            else:
                why = "the blocks' arrays differ in type or number of components"
            warnings.warn("%s%s array '%s' of %s %s is dropped from the merged mesh: %s"
                          % (where, kind, name, "block" if len(set(having)) == 1 else "blocks",
                             ", ".join("'%s'" % b for b in dict.fromkeys(having)), why),
                          HemiRadWarning, stacklevel=4)


def merge_blocks(data, surface_array="SurfaceId", fills=None, source=None):
    """One vtkPolyData from a multiblock or partitioned data set collection:
    every block is a surface (SurfaceId = its index, SurfaceNames its name);
    a partitioned data set's partitions are one surface. Non-polygonal blocks
    contribute their outer surface.

    The material arrays of `fills` (default block_fills()) that some block
    has are given to the blocks without them, with the value the filter
    takes when the array is absent (Emission 0, Reflectance the default
    reflectance, Emissivity 1; Temperature NaN, which a material file must
    fill); other arrays not on every block are dropped (vtkAppendPolyData),
    each with a HemiRadWarning naming the array and the blocks without it
    (prefixed "'<source>': "). Raises PipelineError for two blocks of one
    name."""
    from vtkmodules.vtkFiltersCore import vtkAppendPolyData
    blocks = _blocks(data)
    names = [n for n, _ in blocks]
    _check_unique(names)
    parts, labels = [], []
    for sid, (name, pieces) in enumerate(blocks):
        for part in pieces:
            if part.IsA("vtkDataSet") and part.GetNumberOfCells() > 0:
                parts.append(_tagged_polydata(part, sid, surface_array))
                labels.append(name)
    _fill_materials(parts, block_fills() if fills is None else fills, surface_array)
    merged = vtkPolyData()
    if parts:
        append = vtkAppendPolyData()
        for pd in parts:
            append.AddInputData(pd)
        append.Update()
        merged.ShallowCopy(append.GetOutput())
        _warn_dropped(parts, labels, merged, source)
    merged.GetFieldData().AddArray(_names_array(names))
    return merged
