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
``emission`` it keeps the mesh's own (or 0).

Grey bodies (thermal radiation): ``temperature`` in K (finite, >= 0) and
``emissivity`` in (0, 1] (default 1) instead, e.g. ``{"*": {"temperature":
300, "emissivity": 0.9}, "heater": {"temperature": 450}}``; the filter then
emits emissivity sigma T^4 and reflects 1 - emissivity (and outputs
NetRadiativeFlux). A file is one kind or the other, every cell then needs a
temperature, and the mesh must not have Reflectance or Emission arrays.
Mistakes are errors naming the
file, the line and the key (``materials.json line 4, key "flor": no surface
is named "flor"; the surfaces are ...``).
"""
import json
import math
import os
import re

import numpy as np

from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy

from .readers import surface_names


class MaterialError(ValueError):
    """A mistake in a material file or in applying it (the message says where)."""


PROPERTIES = ("reflectance", "emission", "temperature", "emissivity")
#: The grey-body properties: a file that uses them uses no other.
GREY_BODY = ("temperature", "emissivity")


# --- The material file ----------------------------------------------------

#: The tokens _key_lines needs: strings (and the colon after a key), brackets, newlines.
_TOKENS = re.compile(r'("(?:[^"\\]|\\.)*")(\s*:)?|[{}\[\]\n]')


def _key_lines(text):
    """{key path (tuple of object keys): line number} for every object key of
    a JSON text that json.loads accepted (the first occurrence of a path).
    One pass of a regular expression over the text: linear in its size."""
    lines = {}
    stack = []  # one entry per open '{' (its current key) or '[' (None marker)
    kinds = []
    line = 1
    for m in _TOKENS.finditer(text):
        c = m.group(0)[0]
        if c == "\n":
            line += 1
        elif c == "{" or c == "[":
            kinds.append(c)
            stack.append(None)
        elif c == "}" or c == "]":
            kinds.pop()
            stack.pop()
        else:  # a string; a key when a colon follows it inside an object
            if m.group(2) and kinds and kinds[-1] == "{":
                stack[-1] = json.loads(m.group(1))
                path = tuple(s for s, kind in zip(stack, kinds) if kind == "{")
                lines.setdefault(path, line)
            line += (m.group(2) or "").count("\n")
    return lines


class MaterialFile:
    """A parsed material file: entries {key: {"reflectance": rgb,
    "emission": rgb} or {"temperature": (t,) * 3, "emissivity": (e,) * 3}, those
    given} and where each key is (for messages); grey_body: the second kind."""

    def __init__(self, entries, lines, source):
        self.entries = entries
        self.lines = lines
        self.source = source

    @property
    def grey_body(self):
        return any(p in GREY_BODY for e in self.entries.values() for p in e)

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


def _grey(value, prop):
    """A temperature (K, finite, >= 0) or an emissivity (in (0, 1]) as (v,) * 3;
    raises ValueError with what is wrong."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError("%s is not a number; a grey body's %s is one number"
                         % (json.dumps(value), prop))
    if prop == "temperature" and not (math.isfinite(value) and value >= 0):
        raise ValueError("%s is out of range; a temperature (K) is finite and >= 0"
                         % json.dumps(value))
    if prop == "emissivity" and not 0 < value <= 1:
        raise ValueError("%s is out of range; an emissivity is in (0, 1]" % json.dumps(value))
    return (float(value),) * 3


def parse(text, source="<materials>"):
    """Parses a material file's text; raises MaterialError naming the line
    and the key of the first mistake. Linear in the size of the text."""
    try:
        data = json.loads(text, object_pairs_hook=_unique_keys(text, source),
                          parse_constant=lambda c: float(c))
    except json.JSONDecodeError as e:
        raise MaterialError("%s line %d, column %d: malformed JSON: %s"
                            % (source, e.lineno, e.colno, e.msg)) from None
    except RecursionError:
        raise MaterialError("%s: nested too deeply; a material file is an object of materials, "
                            "each an object of numbers or lists of 3" % source) from None
    mf = MaterialFile({}, _key_lines(text), source)
    if not isinstance(data, dict):
        raise MaterialError("%s: the file must be a JSON object mapping surface names or ids to "
                            "materials, e.g. {\"floor\": {\"reflectance\": 0.7}}" % source)
    for key, props in data.items():
        mf.entries[key] = _entry(mf, key, props)
    _one_kind(mf)
    return mf


def _one_kind(mf):
    """MaterialError when a file mixes grey-body materials with the others."""
    kinds = {}
    for key, entry in mf.entries.items():
        for prop in entry:
            kinds.setdefault(prop in GREY_BODY, (key, prop))
    if len(kinds) == 2:
        (k1, p1), (k2, p2) = kinds[False], kinds[True]
        raise MaterialError("%s and %s: a material file gives either reflectance and emission or "
                            "temperature and emissivity (grey bodies), not both"
                            % (mf.where(k1, p1), mf.where(k2, p2)))


def _unique_keys(text, source):
    """json.loads' object_pairs_hook: the object as a dict; MaterialError
    naming the lines of a key that appears twice in one object."""
    def hook(pairs):
        out = dict(pairs)
        if len(out) == len(pairs):
            return out
        seen = set()
        for k, _ in pairs:
            if k in seen:
                at = [text.count("\n", 0, m.start()) + 1 for m in
                      re.finditer(re.escape(json.dumps(k)) + r"\s*:", text)]
                where = " line %d," % at[1] if len(at) > 1 else ""
                also = " (also line %d)" % at[0] if len(at) > 1 else ""
                raise MaterialError("%s%s key \"%s\" appears more than once%s"
                                    % (source, where, k, also))
            seen.add(k)
    return hook


def _entry(mf, key, props):
    """One material: {"reflectance": rgb, "emission": rgb} (those given)."""
    if not isinstance(props, dict):
        raise MaterialError("%s: the material must be an object such as "
                            "{\"reflectance\": 0.5, \"emission\": [10, 10, 10]}, not %s"
                            % (mf.where(key), json.dumps(props)))
    entry = {}
    for prop, value in props.items():
        if prop not in PROPERTIES:
            raise MaterialError("%s: unknown property; a material has \"reflectance\" "
                                "and/or \"emission\", or \"temperature\" and/or "
                                "\"emissivity\"" % mf.where(key, prop))
        try:
            if prop == "reflectance":
                entry[prop] = _rgb(value, True, 1.0, "a reflectance is in [0, 1)")
            elif prop == "emission":
                entry[prop] = _rgb(value, True, None, "an emission (W/m^2) is finite and >= 0")
            else:
                entry[prop] = _grey(value, prop)
        except ValueError as e:
            raise MaterialError("%s: %s" % (mf.where(key, prop), e)) from None
    return entry


def load(path):
    """Reads and parses a material file, JSON in UTF-8 (MaterialError on any
    mistake, naming the file)."""
    name = os.path.basename(path)
    try:
        with open(path, "rb") as f:
            raw = f.read()
    except OSError as e:
        raise MaterialError("cannot read the material file '%s': %s" % (path, e.strerror)) from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise MaterialError("%s line %d: byte 0x%02x is not UTF-8 text; a material file is JSON "
                            "in UTF-8" % (name, raw.count(b"\n", 0, e.start) + 1, raw[e.start])
                            ) from None
    return parse(text, name)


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


def material_file(materials):
    """A MaterialFile from a MaterialFile, a dict of the same form or a
    path (str or os.PathLike); TypeError naming the accepted types otherwise."""
    if isinstance(materials, MaterialFile):
        return materials
    if isinstance(materials, (str, os.PathLike)):
        return load(os.fspath(materials))
    if isinstance(materials, dict):
        try:
            text = json.dumps(materials, indent=1)
        except RecursionError:
            raise MaterialError("<materials dict>: nested too deeply") from None
        except (TypeError, ValueError) as e:
            raise MaterialError("<materials dict>: not JSON data: %s" % e) from None
        return parse(text, "<materials dict>")
    raise TypeError("materials must be a material file's path (str or os.PathLike), a dict of "
                    "its form or a hemirad.materials.MaterialFile, not %s"
                    % type(materials).__name__)


def apply(polydata, materials, surface_array="SurfaceId", reflectance_array="Reflectance",
          emission_array="Emission", default_reflectance=0.5, temperature_array="Temperature",
          emissivity_array="Emissivity"):
    """Writes the cell arrays `reflectance_array` and `emission_array` (RGB)
    of `polydata` (in place), or for a grey-body file `temperature_array` and
    `emissivity_array` (1 component), from a MaterialFile (or a dict of the same form,
    or a path; TypeError for anything else). Keys are matched against
    SurfaceNames, then as integer ids against `surface_array`; "*" covers
    every other cell. Returns {key: number of patches it set}, patches being
    the polygon and strip cells (the vertex and line cells, which the filter
    drops, get the arrays too but are not counted). Linear in the number of
    keys and of cells."""
    materials = material_file(materials)
    surfaces = _Surfaces(polydata, surface_array)
    # Vertex and line cells come first in a vtkPolyData; the filter drops them.
    patch = np.arange(surfaces.cells) >= polydata.GetNumberOfVerts() + polydata.GetNumberOfLines()
    keys = [k for k in materials.entries if k != "*"]
    slot = np.full(len(surfaces.ids), -1, dtype=np.int64)  # the key of each surface
    patches = np.bincount(surfaces.inverse[patch[:len(surfaces.inverse)]],
                          minlength=len(surfaces.ids))  # of each surface
    counts = {}
    for k, key in enumerate(keys):
        position = surfaces.position(key, materials)
        if slot[position] >= 0:
            raise MaterialError("%s: these cells already have a material from another key (a "
                                "surface named by its name and by its id?)" % materials.where(key))
        slot[position] = k
        counts[key] = int(patches[position])
    cell_key = slot[surfaces.inverse] if len(slot) else np.full(surfaces.cells, -1)
    if "*" in materials.entries:
        keys.append("*")
        counts["*"] = int(((cell_key < 0) & patch).sum())
        cell_key = np.where(cell_key < 0, len(keys) - 1, cell_key)
    entries = [materials.entries[k] for k in keys]
    if materials.grey_body:
        _write_grey_body(polydata, materials, entries, cell_key, patch, reflectance_array,
                         emission_array, temperature_array, emissivity_array)
        return counts
    for name, prop, fill in ((reflectance_array, "reflectance", [default_reflectance] * 3),
                             (emission_array, "emission", [0.0] * 3)):
        values = _array3(polydata, name, fill)
        table = np.array([e.get(prop, (np.nan,) * 3) for e in entries] + [(np.nan,) * 3])
        given = table[cell_key]  # cell_key -1: the last row, nothing given
        chosen = ~np.isnan(given[:, 0])
        values[chosen] = given[chosen]
        arr = numpy_to_vtk(np.ascontiguousarray(values), deep=1)
        arr.SetName(name)
        polydata.GetCellData().RemoveArray(name)
        polydata.GetCellData().AddArray(arr)
    return counts


def _write_grey_body(polydata, materials, entries, cell_key, patch, reflectance_array,
                     emission_array, temperature_array, emissivity_array):
    """apply() for a grey-body file: Temperature (every patch must get one;
    `patch`: whether each cell is one) and Emissivity (default 1) cell arrays."""
    cd = polydata.GetCellData()
    for name in (reflectance_array, emission_array):
        if name and cd.GetAbstractArray(name) is not None:
            raise MaterialError("%s: a grey-body material file (temperature, emissivity) cannot "
                                "be combined with the mesh's own \"%s\" cell array; remove it "
                                "or clear its array name" % (materials.source, name))
    for name, prop, fill in ((temperature_array, "temperature", np.nan),
                             (emissivity_array, "emissivity", 1.0)):
        old = cd.GetArray(name)
        values = (vtk_to_numpy(old).astype(float).reshape(-1) if old is not None
                  else np.full(polydata.GetNumberOfCells(), fill))
        table = np.array([e.get(prop, (np.nan,) * 3)[0] for e in entries] + [np.nan])
        given = table[cell_key]
        values = np.where(np.isnan(given), values, given)
        if prop == "temperature" and (np.isnan(values) & patch).any():
            cells = np.flatnonzero(np.isnan(values) & patch)
            raise MaterialError("%s: %d cells get no temperature (the first is cell %d); give "
                                "their surfaces one, or \"*\"" % (materials.source, len(cells),
                                                                   cells[0]))
        arr = numpy_to_vtk(np.ascontiguousarray(values), deep=1)
        arr.SetName(name)
        cd.RemoveArray(name)
        cd.AddArray(arr)


class _Surfaces:
    """The surfaces of a mesh for apply(): its distinct surface ids (`ids`,
    with their cell `counts`; `inverse`: each cell's index into them) and
    names (SurfaceNames)."""

    def __init__(self, polydata, surface_array):
        self.cells = polydata.GetNumberOfCells()
        self.array = surface_array
        self.names = surface_names(polydata)
        self.by_name = {}
        for i, name in enumerate(self.names):
            self.by_name.setdefault(name, i)
        a = polydata.GetCellData().GetArray(surface_array)
        self.sid = None if a is None else vtk_to_numpy(a).reshape(self.cells, -1)[:, 0]
        values = self.sid if self.sid is not None else np.zeros(0, dtype=np.int64)
        self.ids, self.inverse, self.counts = np.unique(values, return_inverse=True,
                                                        return_counts=True)
        self.where = {int(v): i for i, v in enumerate(self.ids)}

    def position(self, key, materials):
        """The index into `ids` of the surface `key` names (a name, else an
        id); MaterialError when it names none or one without cells."""
        if key in self.by_name:
            number = self.by_name[key]
            if number not in self.where:
                raise MaterialError("%s: surface \"%s\" has no cells" % (materials.where(key), key))
            return self.where[number]
        try:
            number = int(key)
        except ValueError:
            raise MaterialError("%s: no surface is named \"%s\"; %s"
                                % (materials.where(key), key, self.describe())) from None
        if number not in self.where:
            raise MaterialError("%s: no cell has %s %d; %s"
                                % (materials.where(key), self.array, number, self.describe()))
        return self.where[number]

    def describe(self):
        if self.sid is None:
            return "the mesh has no \"%s\" cell array, so only \"*\" applies" % self.array
        ids = sorted(set(int(v) for v in self.ids) - {-1})
        named = ["%s (%d)" % (self.names[i], i) for i in ids if 0 <= i < len(self.names)]
        return "the surfaces are " + (", ".join(named) if named else
                                      "ids " + ", ".join(str(i) for i in ids))
