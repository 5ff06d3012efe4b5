"""Material files: a small JSON file giving each surface of a mesh a material.

A mesh from a file has geometry but usually no ``Reflectance`` / ``Emission``
cell arrays. Its surfaces (the ``SurfaceId`` cell array with names in the
field array ``SurfaceNames``) come from the file (see :mod:`hemirad.readers`);
this module reads a material file and writes the material arrays.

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

from .readers import surface_names


class MaterialError(ValueError):
    """A mistake in a material file or in applying it (the message says where)."""


PROPERTIES = ("reflectance", "emission")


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
