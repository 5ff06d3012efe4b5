"""Checks of mesh files before VTK reads them: what its readers would take
silently, or crash on.

ParaView 5.11's readers read ``inf`` and ``nan`` in an .obj as 0, keep
non-finite coordinates of .stl and .ply files, read a binary .stl cut short
as the facets that are there, and end the process (an assertion) on an
ASCII .ply cut short. These checks read the file first and raise
PipelineError ("cannot read '<path>': ...") naming the line (text files) or
the element (binary files) of the first problem; empty files are refused
for every format.

Some files VTK's readers misread as they are, but read right with their
first bytes changed (vtk_copy_start says which): a UTF-8 byte order mark
at the start of an .obj, ASCII .stl, .ply or legacy .vtk file (the .obj
reader took "\ufeffv" for an unknown statement and dropped vertex 1, the
others refused the file), and the header of a binary .stl that VTK would
take for ASCII text. The checks themselves read past a byte order mark.
The bottom of the package with :mod:`hemirad.errors`.
"""
import math
import os
import struct

import numpy as np

from .errors import PipelineError


def check_file(path):
    """A regular, non-empty file: PipelineError otherwise."""
    if os.path.isdir(path):
        raise PipelineError("cannot read '%s': is a directory" % path)
    if not os.path.isfile(path):
        raise PipelineError("no such file: '%s'" % path)
    if os.path.getsize(path) == 0:
        raise PipelineError("cannot read '%s': the file is empty" % path)


#: The UTF-8 byte order mark (U+FEFF) some editors put at the start of a text file.
BOM = b"\xef\xbb\xbf"
#: Formats whose files start with text VTK's readers parse, BOM and all.
_TEXT_HEADS = (".obj", ".stl", ".ply", ".vtk")


def vtk_copy_start(path, ext):
    """None when VTK's reader for `ext` reads the file `path` right as it
    is; otherwise (n, start): it must read a copy whose first n bytes are
    replaced by the bytes `start`. A leading UTF-8 byte order mark is left
    out (n 3, start b""), except from a binary .stl, whose 80-byte header is
    free text; a binary .stl that VTK would take for ASCII (vtkSTLReader
    decides by the first 256 bytes being text, as a header starting 'solid'
    and no or few facets are) gets a header of zeros (n 80)."""
    if ext not in _TEXT_HEADS:
        return None
    with open(path, "rb") as f:
        head = f.read(256)
    if ext == ".stl" and _stl_facets(path, head) is not None:
        return (80, b"\0" * 80) if _looks_like_text(head) else None
    return (len(BOM), b"") if head.startswith(BOM) else None


def _error(path, text, line=None):
    where = "line %d: " % line if line else ""
    return PipelineError("cannot read '%s': %s%s" % (path, where, text))


def _finite(path, word, line, what):
    """float(word), or PipelineError naming the line when it is not a finite number."""
    try:
        value = float(word)
    except ValueError:
        raise _error(path, "%s '%s' is not a number" % (what, word), line) from None
    if not math.isfinite(value):
        raise _error(path, "%s '%s' is not a finite number" % (what, word), line)
    return value


# --- OBJ --------------------------------------------------------------------

def obj_statements(path):
    """(material name or None, group name or None) of each face ('f' line) of
    an OBJ file, in order ('\\' line continuations joined), after checking
    the file: every number of a v, vn or vt line finite, every face of 3 or
    more vertices that exist."""
    faces, vertices = [], 0
    material, group = None, None
    furthest = (0, 0)  # (highest vertex index a face uses, its line)
    for number, words in _obj_lines(path):
        key = words[0]
        if key in ("v", "vn", "vt"):
            for w in words[1:]:
                _finite(path, w, number, "coordinate" if key == "v" else key + " value")
            vertices += key == "v"
        elif key == "f":
            highest = _obj_face(path, words[1:], number, vertices)
            furthest = max(furthest, (highest, number))
            faces.append((material, group))
        elif key == "usemtl":
            material = " ".join(words[1:]) or "NO_MATERIAL"
        elif key == "g":
            group = " ".join(words[1:]) or "default"
    if furthest[0] > vertices:
        raise _error(path, "the face uses vertex %d; the file has %d vertices (truncated?)"
                     % (furthest[0], vertices), furthest[1])
    return faces


def _obj_lines(path):
    """(line number, words) of every non-empty statement of an OBJ file."""
    with open(path, "r", encoding="utf-8-sig", errors="replace") as f:
        pending, start = "", 0
        for number, raw in enumerate(f, 1):
            line = pending + raw.rstrip("\r\n")
            start = start or number
            if line.endswith("\\"):
                pending = line[:-1] + " "
                continue
            pending = ""
            words = line.split()
            if words:
                yield start, words
            start = 0


def _obj_face(path, corners, number, vertices):
    """Checks an 'f' statement's corners; returns the highest absolute vertex
    index it uses (relative, negative indices count back from `vertices`)."""
    if len(corners) < 3:
        raise _error(path, "a face needs 3 or more vertices, this one has %d (truncated?)"
                     % len(corners), number)
    highest = 0
    for corner in corners:
        word = corner.split("/", 1)[0]
        try:
            index = int(word)
        except ValueError:
            raise _error(path, "face vertex '%s' is not an integer" % corner, number) from None
        if index < 0:
            index += vertices + 1
        if index < 1:
            raise _error(path, "face vertex %s does not exist" % word, number)
        highest = max(highest, index)
    return highest


# --- STL --------------------------------------------------------------------

_STL_FACET = np.dtype([("normal", "<f4", 3), ("vertices", "<f4", 9), ("attribute", "<u2")])


def check_stl(path):
    """An ASCII or binary STL file: every vertex coordinate finite, a binary
    file as long as its facet count says, an ASCII file ended by endsolid
    (any case). A file of exactly 84 + 50 n bytes, n the facet count in
    bytes 80-84, is binary (its header may start 'solid' and be text: a
    file of no facets is all header); otherwise a file whose first 256
    bytes are text (VTK's rule) is ASCII."""
    with open(path, "rb") as f:
        head = f.read(256)
    count = _stl_facets(path, head)
    if count is None and _looks_like_text(head):
        return _check_stl_ascii(path)
    size = os.path.getsize(path)
    if size < 84:
        raise _error(path, "truncated: %d bytes; a binary STL file has at least 84" % size)
    count = struct.unpack("<I", head[80:84])[0]
    if size < 84 + 50 * count:
        raise _error(path, "truncated: its header announces %d facets (%d bytes), the file "
                     "has %d bytes" % (count, 84 + 50 * count, size))
    facets = np.fromfile(path, dtype=_STL_FACET, count=count, offset=84)
    bad = np.flatnonzero(~np.isfinite(facets["vertices"]).all(axis=1))
    if len(bad):
        raise _error(path, "facet %d (counting from 0) has a non-finite vertex coordinate (%s)"
                     % (bad[0], _first_bad(facets["vertices"][bad[0]])))


def _stl_facets(path, head):
    """The facet count of a binary STL file (its size is 84 + 50 times the
    count in bytes 80-84), or None."""
    if len(head) < 84:
        return None
    count = struct.unpack("<I", head[80:84])[0]
    return count if os.path.getsize(path) == 84 + 50 * count else None


def _looks_like_text(head):
    """VTK's rule (vtksys DetectFileType): text unless more than 5% of the
    first 256 bytes are not printable ASCII."""
    text = sum(1 for b in head if 32 <= b < 127 or b in b"\t\n\r\f\v")
    return bool(head) and (len(head) - text) <= 0.05 * len(head)


def _first_bad(values):
    return next("%g" % v for v in values if not math.isfinite(v))


def _check_stl_ascii(path):
    last = ""
    with open(path, "r", encoding="utf-8-sig", errors="replace") as f:
        for number, line in enumerate(f, 1):
            words = line.split()
            if words and words[0].lower() == "vertex":
                for w in words[1:]:
                    _finite(path, w, number, "coordinate")
            if words:
                last = words[0].lower()
    if last != "endsolid":
        raise _error(path, "truncated: an ASCII STL file ends with 'endsolid'")


# --- PLY --------------------------------------------------------------------

_PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2",
              "int16": "i2", "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4",
              "uint": "u4", "uint32": "u4", "float": "f4", "float32": "f4", "double": "f8",
              "float64": "f8"}


def check_ply(path):
    """A PLY file: as many elements as its header announces (each line of an
    ASCII file as many numbers as its properties need), every number of the
    vertex element finite. A header this check does not understand is left
    to VTK's reader."""
    header = _ply_header(path)
    if header is None:
        return
    form, elements, header_lines, data_start = header
    if form == "ascii":
        _check_ply_ascii(path, elements, header_lines)
    else:
        order = "<" if form == "binary_little_endian" else ">"
        data = np.memmap(path, dtype=np.uint8, mode="r")
        position = data_start
        for element in elements:
            position = _check_ply_binary(path, data, position, element, order)


def _ply_header(path):
    """(format, [(name, count, [(property, type) or (property, count type,
    item type)])], lines in the header, bytes in the header), or None."""
    with open(path, "rb") as f:
        head = f.read(1 << 16)
    skip = len(BOM) if head.startswith(BOM) else 0  # VTK reads a copy without it
    end = head.find(b"end_header")
    newline = head.find(b"\n", end)
    if not head.startswith(b"ply", skip) or end < 0 or newline < 0:
        raise _error(path, "not a PLY file: no 'ply' ... 'end_header' header (truncated?)")
    lines = head[skip:newline].decode("ascii", "replace").splitlines()
    form, elements = None, []
    for words in (line.split() for line in lines):
        if words[:1] == ["format"] and len(words) > 1:
            form = words[1]
        elif words[:1] == ["element"] and len(words) == 3 and words[2].isdigit():
            elements.append((words[1], int(words[2]), []))
        elif words[:2] == ["property", "list"] and len(words) == 5 and elements:
            elements[-1][2].append((words[4], words[2], words[3]))
        elif words[:1] == ["property"] and len(words) == 3 and elements:
            elements[-1][2].append((words[2], words[1]))
    types = [t for _, _, props in elements for p in props for t in p[1:]]
    known = form in ("ascii", "binary_little_endian", "binary_big_endian")
    if not known or not all(t in _PLY_TYPES for t in types):
        return None
    return form, elements, len(lines), newline + 1


def _check_ply_ascii(path, elements, header_lines):
    with open(path, "r", encoding="utf-8-sig", errors="replace") as f:
        lines = enumerate(f, 1)
        for _ in range(header_lines):
            next(lines, None)
        for name, count, props in elements:
            for i in range(count):
                number, words = next(((n, l.split()) for n, l in lines if l.strip()), (0, None))
                if words is None:
                    raise _error(path, "truncated: the header announces %d '%s' elements, "
                                 "the file has %d" % (count, name, i))
                _check_ply_line(path, number, words, name, i, props)


def _check_ply_line(path, number, words, name, index, props):
    """The numbers of one element on one line of an ASCII PLY file."""
    at = 0
    for prop in props:
        needed = 1 if len(prop) == 2 else 1 + (int(words[at]) if at < len(words) and
                                              words[at].isdigit() else 0)
        if at + needed > len(words):
            raise _error(path, "'%s' element %d is cut short (truncated?)" % (name, index),
                         number)
        if name == "vertex":
            for w in words[at:at + needed]:
                _finite(path, w, number, "%s of vertex %d," % (prop[0], index))
        at += needed


def _check_ply_binary(path, data, position, element, order):
    """Checks one element of a binary PLY file at `position`; returns where the next starts."""
    name, count, props = element
    if all(len(p) == 2 for p in props):
        layout = np.dtype([(p[0], order + _PLY_TYPES[p[1]]) for p in props])
        if position + count * layout.itemsize > len(data):
            raise _error(path, "truncated: the header announces %d '%s' elements of %d bytes, "
                         "the file has %d bytes after the header's"
                         % (count, name, layout.itemsize, len(data) - position))
        if name == "vertex" and count:
            _check_binary_vertices(path, np.frombuffer(data, layout, count, position), props)
        return position + count * layout.itemsize
    return _walk_ply_lists(path, data, position, element, order)


def _check_binary_vertices(path, vertices, props):
    for prop, type_name in props:
        values = vertices[prop]
        if _PLY_TYPES[type_name][0] == "f" and not np.isfinite(values).all():
            i = int(np.flatnonzero(~np.isfinite(values))[0])
            raise _error(path, "%s of vertex %d is %g, not a finite number" % (prop, i, values[i]))


def _walk_ply_lists(path, data, position, element, order):
    """Steps over an element with list properties: at numpy speed when every
    list has the length it has in the first record, else record by record."""
    name, count, props = element
    uniform = _uniform_lists(data, position, count, props, order)
    if uniform is not None:
        return position + uniform
    for i in range(count):
        for prop in props:
            size = _size(prop[1])
            if position + size > len(data):
                raise _error(path, "truncated: the header announces %d '%s' elements, the "
                             "file has %d" % (count, name, i))
            if len(prop) == 3:
                length = int(np.frombuffer(data, order + _PLY_TYPES[prop[1]], 1, position)[0])
                size += length * _size(prop[2])
            position += size
        if position > len(data):
            raise _error(path, "truncated: the header announces %d '%s' elements, the file "
                         "has %d" % (count, name, i))
    return position


def _size(type_name):
    return np.dtype(_PLY_TYPES[type_name]).itemsize


def _uniform_lists(data, position, count, props, order):
    """The bytes of `count` records when every list in them has the length it
    has in the first one; None otherwise (or when they are cut short)."""
    fields, at = [], position
    for prop in props:
        kind = order + _PLY_TYPES[prop[1]]
        if at + _size(prop[1]) > len(data):
            return None
        if len(prop) == 2:
            fields.append((prop[0], kind))
            at += _size(prop[1])
            continue
        length = int(np.frombuffer(data, kind, 1, at)[0])
        fields += [(prop[0] + "#", kind), (prop[0], order + _PLY_TYPES[prop[2]], (length,))]
        at += _size(prop[1]) + length * _size(prop[2])
    layout = np.dtype(fields)
    if count == 0 or position + count * layout.itemsize > len(data):
        return None if count else 0
    records = np.frombuffer(data, layout, count, position)
    for prop in props:
        if len(prop) == 3 and not (records[prop[0] + "#"] == layout[prop[0]].shape[0]).all():
            return None
    return count * layout.itemsize


# --- VTK's XML files ----------------------------------------------------------

def check_xml_end(path):
    """A VTK XML file (.vtp, .vtu, .vtm, .vtpc) ends with </VTKFile>: one cut
    short is named so instead of by the XML parser's 'unclosed token'."""
    with open(path, "rb") as f:
        f.seek(max(0, os.path.getsize(path) - 256))
        tail = f.read()
    if not tail.rstrip(b" \t\r\n\0").endswith(b"</VTKFile>"):
        raise _error(path, "truncated: it does not end with </VTKFile>")

