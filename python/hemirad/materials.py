"""Surfaces and materials for users' meshes.

A mesh from a file has geometry but usually no ``Reflectance`` / ``Emission``
cell arrays. This module finds the surfaces of the mesh and gives each one a
material from a small JSON file.

Surfaces (the ``SurfaceId`` cell array, names in the field array
``SurfaceNames``, index = surface id):

- ``.obj``: the ``usemtl`` materials, in order of first use (faces before the
  first ``usemtl`` are ``NO_MATERIAL``); without ``usemtl``, the ``g`` groups.
  (ParaView 5.11's vtkOBJReader also writes ``MaterialIds``/``MaterialNames``,
  but it names the first material wrongly when no face precedes the first
  ``usemtl``; the file's own statements are used instead.)
- multiblock (``.vtm``) and partitioned-dataset-collection (``.vtpc``)
  files: every leaf block (every partitioned data set) is one surface, named
  by its block name (``block<N>`` when it has none); the blocks are merged
  into one vtkPolyData.
- ``.vtp``/``.vtu``/``.vtk``: a ``SurfaceId`` cell array when the file has one
  (names from a ``SurfaceNames`` field array, if any).
- ``.stl``/``.ply`` and files without any of these: no surfaces; only the
  ``"*"`` entry applies.

The material file maps surface names or surface ids (as strings) to
materials; ``"*"`` is every surface (or cell) not listed::

    {
      "*":       {"reflectance": 0.5},
      "floor":   {"reflectance": [0.73, 0.71, 0.68]},
      "3":       {"reflectance": 0.2},
      "lamp":    {"emission": [60, 45, 20], "reflectance": 0.0}
    }

``reflectance``: diffuse reflectance, a number or [r, g, b], each in [0, 1).
``emission``: emitted exitance in W/m^2 (with coordinates in metres), a
number or [r, g, b], each finite and >= 0. Either may be left out: a listed
surface without ``reflectance`` keeps the mesh's own (or the default), without
``emission`` it keeps the mesh's own (or 0). Mistakes are errors naming the
file, the line and the key (``materials.json line 4, key "flor": no surface
is named "flor"; the surfaces are ...``).
"""
import json
import math
import os

import numpy as np

from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkIntArray, vtkStringArray
from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet, vtkPolyData


class MaterialError(ValueError):
    """A mistake in a material file or in applying it (the message says where)."""


SURFACE_NAMES = "SurfaceNames"
PROPERTIES = ("reflectance", "emission")


# --- Surfaces -------------------------------------------------------------

def set_surfaces(polydata, ids, names, surface_array="SurfaceId"):
    """Adds the integer cell array `surface_array` (one id per cell) and the
    field array SurfaceNames (names[i] is surface i's name)."""
    ids = np.asarray(ids, dtype=np.int32)
    if len(ids) != polydata.GetNumberOfCells():
        raise MaterialError("%d surface ids for %d cells" % (len(ids), polydata.GetNumberOfCells()))
    arr = numpy_to_vtk(ids, deep=1, array_type=vtkIntArray().GetDataType())
    arr.SetName(surface_array)
    polydata.GetCellData().AddArray(arr)
    s = vtkStringArray()
    s.SetName(SURFACE_NAMES)
    for n in names:
        s.InsertNextValue(n)
    polydata.GetFieldData().AddArray(s)


def surface_names(polydata):
    """The SurfaceNames field array as a list ([] when absent)."""
    a = polydata.GetFieldData().GetAbstractArray(SURFACE_NAMES)
    if a is None or not a.IsA("vtkStringArray"):
        return []
    return [a.GetValue(i) for i in range(a.GetNumberOfValues())]


def _obj_statements(path):
    """(material name or None, group name or None) of each face ('f' line) of
    an OBJ file, in order, with '\\' line continuations joined."""
    faces = []
    material, group = None, None
    with open(path, "r", errors="replace") as f:
        pending = ""
        for raw in f:
            line = pending + raw.rstrip("\r\n")
            if line.endswith("\\"):
                pending = line[:-1] + " "
                continue
            pending = ""
            words = line.split()
            if not words:
                continue
            if words[0] == "usemtl":
                material = " ".join(words[1:]) or "NO_MATERIAL"
            elif words[0] == "g":
                group = " ".join(words[1:]) or "default"
            elif words[0] == "f":
                faces.append((material, group))
    return faces


def obj_surfaces(polydata, path, surface_array="SurfaceId"):
    """SurfaceId and SurfaceNames from an OBJ file's usemtl (or else g)
    statements; returns the names, or [] when the file has neither (or when
    its faces do not match the reader's polygons, which is then left alone)."""
    faces = _obj_statements(path)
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


def _leaves(data, name, out):
    """(name, data set) of every leaf of a composite data set, depth first."""
    it = data.NewIterator()
    it.UnRegister(None)
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        leaf = it.GetCurrentDataObject()
        info = it.GetCurrentMetaData() if it.HasCurrentMetaData() else None
        label = info.Get(vtkCompositeDataSet.NAME()) if info is not None and \
            info.Has(vtkCompositeDataSet.NAME()) else None
        out.append((label, it.GetCurrentFlatIndex(), leaf))
        it.GoToNextItem()
    return out


def merge_blocks(data, surface_array="SurfaceId"):
    """One vtkPolyData from a multiblock or partitioned data set collection:
    every block is a surface (SurfaceId = its index, SurfaceNames its name);
    a partitioned data set's partitions are one surface. Non-polygonal blocks
    contribute their outer surface. Arrays not on every block are dropped
    (vtkAppendPolyData)."""
    from vtkmodules.vtkFiltersCore import vtkAppendPolyData
    from vtkmodules.vtkFiltersGeometry import vtkDataSetSurfaceFilter

    blocks = []  # (name, [data sets])
    if data.IsA("vtkPartitionedDataSetCollection"):
        for b in range(data.GetNumberOfPartitionedDataSets()):
            pds = data.GetPartitionedDataSet(b)
            info = data.GetMetaData(b) if data.HasMetaData(b) else None
            label = info.Get(vtkCompositeDataSet.NAME()) if info is not None and \
                info.Has(vtkCompositeDataSet.NAME()) else None
            parts = [pds.GetPartition(p) for p in range(pds.GetNumberOfPartitions())]
            blocks.append((label or "block%d" % b, [p for p in parts if p is not None]))
    else:
        for label, flat, leaf in _leaves(data, None, []):
            blocks.append((label or "block%d" % flat, [leaf]))
    names = [n for n, _ in blocks]
    seen = {}
    for i, n in enumerate(names):
        if n in seen:
            raise MaterialError("blocks %d and %d are both named \"%s\": block names must be "
                                "unique to select materials by name" % (seen[n], i, n))
        seen[n] = i
    append = vtkAppendPolyData()
    count = 0
    for sid, (_, parts) in enumerate(blocks):
        for part in parts:
            if not part.IsA("vtkDataSet") or part.GetNumberOfCells() == 0:
                continue
            if part.IsA("vtkPolyData"):
                pd = vtkPolyData()
                pd.ShallowCopy(part)
            else:
                s = vtkDataSetSurfaceFilter()
                s.SetInputData(part)
                s.Update()
                pd = s.GetOutput()
            ids = numpy_to_vtk(np.full(pd.GetNumberOfCells(), sid, dtype=np.int32), deep=1,
                               array_type=vtkIntArray().GetDataType())
            ids.SetName(surface_array)
            pd.GetCellData().AddArray(ids)
            append.AddInputData(pd)
            count += 1
    merged = vtkPolyData()
    if count:
        append.Update()
        merged.ShallowCopy(append.GetOutput())
    s = vtkStringArray()
    s.SetName(SURFACE_NAMES)
    for n in names:
        s.InsertNextValue(n)
    merged.GetFieldData().AddArray(s)
    return merged


# --- The material file ----------------------------------------------------

def _key_lines(text):
    """{key path (tuple of object keys): line number} for every object key of
    a JSON text that json.loads accepted (the first occurrence of a path)."""
    lines = {}
    stack = []  # one entry per open '{' (its current key) or '[' (None marker)
    kinds = []
    i, line, n = 0, 1, len(text)
    while i < n:
        c = text[i]
        if c == "\n":
            line += 1
        elif c == "{" or c == "[":
            kinds.append(c)
            stack.append(None)
        elif c == "}" or c == "]":
            kinds.pop()
            stack.pop()
        elif c == '"':
            j = i + 1
            while text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            k = j + 1
            while k < n and text[k] in " \t\r\n":
                k += 1
            if k < n and text[k] == ":" and kinds and kinds[-1] == "{":
                key = json.loads(text[i:j + 1])
                stack[-1] = key
                path = tuple(s for s, kind in zip(stack, kinds) if kind == "{")
                lines.setdefault(path, line)
            line += text.count("\n", i, j)
            i = j
        i += 1
    return lines


class MaterialFile:
    """A parsed material file: entries {key: {"reflectance": rgb or None,
    "emission": rgb or None}} and where each key is (for messages)."""

    def __init__(self, entries, lines, source):
        self.entries = entries
        self.lines = lines
        self.source = source

    def where(self, *path):
        line = self.lines.get(tuple(path))
        keys = ", key " + " / ".join('"%s"' % p for p in path) if path else ""
        return "%s%s%s" % (self.source, " line %d" % line if line else "", keys)


def _rgb(value, low_ok, high, what):
    """(r, g, b) floats from a number or a list of 3; raises ValueError with
    what is wrong."""
    if isinstance(value, bool) or not isinstance(value, (int, float, list)):
        raise ValueError("%s is not a number or a list of 3 numbers" % json.dumps(value))
    values = value if isinstance(value, list) else [value]
    if len(values) not in (1, 3):
        raise ValueError("%s has %d values; give 1 (grey) or 3 (r, g, b)"
                         % (json.dumps(value), len(values)))
    out = []
    for c, v in enumerate(values):
        channel = "" if len(values) == 1 else " (channel %d)" % c
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ValueError("%s%s is not a number" % (json.dumps(v), channel))
        if not math.isfinite(v) or v < 0 or (high is not None and v >= high):
            raise ValueError("%s%s is out of range; %s" % (json.dumps(v), channel, what))
        out.append(float(v))
    return tuple(out * 3 if len(out) == 1 else out)


def parse(text, source="<materials>"):
    """Parses a material file's text; raises MaterialError naming the line
    and the key of the first mistake."""
    def no_duplicates(pairs):
        keys = [k for k, _ in pairs]
        for k in keys:
            if keys.count(k) > 1:
                import re
                at = [text.count("\n", 0, m.start()) + 1 for m in
                      re.finditer(re.escape(json.dumps(k)) + r"\s*:", text)]
                where = " line %d," % at[1] if len(at) > 1 else ""
                also = " (also line %d)" % at[0] if len(at) > 1 else ""
                raise MaterialError("%s%s key \"%s\" appears more than once%s"
                                    % (source, where, k, also))
        return dict(pairs)

    try:
        data = json.loads(text, object_pairs_hook=no_duplicates,
                          parse_constant=lambda c: float(c))
    except json.JSONDecodeError as e:
        raise MaterialError("%s line %d, column %d: malformed JSON: %s"
                            % (source, e.lineno, e.colno, e.msg)) from None
    lines = _key_lines(text)
    mf = MaterialFile({}, lines, source)
    if not isinstance(data, dict):
        raise MaterialError("%s: the file must be a JSON object mapping surface names or ids to "
                            "materials, e.g. {\"floor\": {\"reflectance\": 0.7}}" % source)
    for key, props in data.items():
        if not isinstance(props, dict):
            raise MaterialError("%s: the material must be an object such as "
                                "{\"reflectance\": 0.5, \"emission\": [10, 10, 10]}, not %s"
                                % (mf.where(key), json.dumps(props)))
        entry = {}
        for prop, value in props.items():
            if prop not in PROPERTIES:
                raise MaterialError("%s: unknown property; a material has \"reflectance\" "
                                    "and/or \"emission\"" % mf.where(key, prop))
            try:
                if prop == "reflectance":
                    entry[prop] = _rgb(value, True, 1.0, "a reflectance is in [0, 1)")
                else:
                    entry[prop] = _rgb(value, True, None,
                                       "an emission (W/m^2) is finite and >= 0")
            except ValueError as e:
                raise MaterialError("%s: %s" % (mf.where(key, prop), e)) from None
        mf.entries[key] = entry
    return mf


def load(path):
    """Reads and parses a material file (MaterialError on any mistake)."""
    try:
        with open(path, "r") as f:
            text = f.read()
    except OSError as e:
        raise MaterialError("cannot read the material file '%s': %s" % (path, e.strerror)) from None
    return parse(text, os.path.basename(path))


def _array3(polydata, name, fill):
    """The cell array `name` as an n x 3 float array (a copy), or `fill`."""
    n = polydata.GetNumberOfCells()
    a = polydata.GetCellData().GetArray(name)
    if a is None:
        return np.tile(np.asarray(fill, dtype=float), (n, 1))
    v = vtk_to_numpy(a).astype(float).reshape(n, -1)
    if v.shape[1] == 1:
        return np.repeat(v, 3, axis=1)
    if v.shape[1] != 3:
        raise MaterialError("cell array \"%s\" has %d components; it must have 1 or 3"
                            % (name, v.shape[1]))
    return v.copy()


def apply(polydata, materials, surface_array="SurfaceId", reflectance_array="Reflectance",
          emission_array="Emission", default_reflectance=0.5):
    """Writes the cell arrays `reflectance_array` and `emission_array` (RGB)
    of `polydata` (in place) from a MaterialFile (or a dict of the same form,
    or a path). Keys are matched against SurfaceNames, then as integer ids
    against `surface_array`; "*" covers every other cell. Returns
    {key: number of cells it set}."""
    if isinstance(materials, str):
        materials = load(materials)
    elif isinstance(materials, dict):
        materials = parse(json.dumps(materials, indent=1), "<materials dict>")
    n = polydata.GetNumberOfCells()
    names = surface_names(polydata)
    sid_arr = polydata.GetCellData().GetArray(surface_array)
    sid = None if sid_arr is None else vtk_to_numpy(sid_arr).reshape(n, -1)[:, 0]
    refl = _array3(polydata, reflectance_array, [default_reflectance] * 3)
    emis = _array3(polydata, emission_array, [0.0] * 3)
    listed = np.zeros(n, dtype=bool)
    counts = {}

    def describe():
        if sid is None:
            return "the mesh has no \"%s\" cell array, so only \"*\" applies" % surface_array
        ids = sorted(set(int(v) for v in np.unique(sid)) - {-1})
        named = ["%s (%d)" % (names[i], i) for i in ids if 0 <= i < len(names)]
        return "the surfaces are " + (", ".join(named) if named else
                                      "ids " + ", ".join(str(i) for i in ids))

    selections = []
    for key, entry in materials.entries.items():
        if key == "*":
            continue
        if key in names:
            sel = sid == names.index(key) if sid is not None else np.zeros(n, dtype=bool)
        else:
            try:
                number = int(key)
            except ValueError:
                raise MaterialError("%s: no surface is named \"%s\"; %s"
                                    % (materials.where(key), key, describe())) from None
            if sid is None or not (sid == number).any():
                raise MaterialError("%s: no cell has %s %d; %s"
                                    % (materials.where(key), surface_array, number, describe()))
            sel = sid == number
        if not sel.any():
            raise MaterialError("%s: surface \"%s\" has no cells" % (materials.where(key), key))
        if (listed & sel).any():
            raise MaterialError("%s: these cells already have a material from another key (a "
                                "surface named by its name and by its id?)" % materials.where(key))
        selections.append((key, entry, sel))
        listed |= sel
    rest = ~listed
    if "*" in materials.entries:
        selections.append(("*", materials.entries["*"], rest))
    for key, entry, sel in selections:
        if "reflectance" in entry:
            refl[sel] = entry["reflectance"]
        if "emission" in entry:
            emis[sel] = entry["emission"]
        counts[key] = int(sel.sum())
    for name, values in ((reflectance_array, refl), (emission_array, emis)):
        arr = numpy_to_vtk(np.ascontiguousarray(values), deep=1)
        arr.SetName(name)
        polydata.GetCellData().RemoveArray(name)
        polydata.GetCellData().AddArray(arr)
    return counts
