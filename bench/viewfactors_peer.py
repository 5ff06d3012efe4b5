"""HemiRad's view factors against OpenFOAM's viewFactorsGen, side by side (issue 16, item 6).

Both tools get the identical facets: the boundary faces of a blockMesh box
(1 x 1 x 1 m) with a box obstacle inside it ('obstacle'), and the same box
without the obstacle ('cube'). The OpenFOAM case is written here (blockMesh,
faceAgglomerate, viewFactorsGen, run through subprocess in a scratch
directory outside the repository); the same boundary quads, reversed so that
their normals point into the fluid (OpenFOAM's boundary normals point out of
the domain, HemiRad emits on a patch's front), go to a .vtp for HemiRad.

The compared quantity: factors aggregated to whole surfaces (the box's six
walls and the obstacle's six faces), F_IJ = sum_{i in I} A_i sum_{j in J}
F_ij / A_I, on which viewFactorsGen's agglomerated patches and HemiRad's
per-facet factors meet; plus per-row row sums (viewFactorsGen's coarse
faces, HemiRad's facets). The reference: the cube's analytic factors, and for
the obstacle HemiRad with many rays on the finest mesh (independent seeds
give its standard error), checked against the analytic factors of the
parallel, unobstructed pairs.

Every tool runs in its own process under /usr/bin/time -v (wall time, peak
resident set size), pinned with taskset (one core; HemiRad also on two).

Run from the repository root:
    PYTHONPATH=build/python pvpython bench/viewfactors_peer.py [--scratch DIR] [--quick]
"""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# The obstacle: [0.25, 0.75] x [0.25, 0.75] x [0.25, 0.5] (m), floating in the
# unit box; grid lines at quarters so that n (cells per metre) divisible by 4
# resolves it.
OBSTACLE = ((0.25, 0.75), (0.25, 0.75), (0.25, 0.5))
WALLS = ["minX", "maxX", "minY", "maxY", "minZ", "maxZ"]
OBST = ["obstacle_" + w for w in WALLS]   # obstacle_minX: its face at x = 0.25 (normal -x into the fluid)


# ---------------------------------------------------------------------------
# The OpenFOAM case
# ---------------------------------------------------------------------------

HEADER = """FoamFile
{
    version     2.0;
    format      ascii;
    class       %s;
    location    "%s";
    object      %s;
}
"""


def foam_file(path, cls, location, obj, body):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as out:
        out.write(HEADER % (cls, location, obj) + body)


def segments(n, obstacle):
    """Per axis: grid coordinates and cells per segment, n cells per metre."""
    result = []
    for axis in range(3):
        if obstacle:
            lo, hi = OBSTACLE[axis]
            xs = [0.0, lo, hi, 1.0]
        else:
            xs = [0.0, 1.0]
        cells = [int(round((b - a) * n)) for a, b in zip(xs, xs[1:])]
        assert all(c >= 1 and abs(c - (b - a) * n) < 1e-9 for c, a, b in zip(cells, xs, xs[1:])), \
            "n must resolve the obstacle's grid lines"
        result.append((xs, cells))
    return result


# hex faces (OpenFOAM's vertex numbering), normals out of the block
HEX_FACES = {"minX": (0, 4, 7, 3), "maxX": (1, 2, 6, 5), "minY": (0, 1, 5, 4),
             "maxY": (3, 7, 6, 2), "minZ": (0, 3, 2, 1), "maxZ": (4, 5, 6, 7)}


def block_mesh_dict(n, obstacle):
    seg = segments(n, obstacle)
    nx, ny, nz = (len(s[0]) for s in seg)
    vid = lambda i, j, k: i + nx * (j + ny * k)
    verts = [(seg[0][0][i], seg[1][0][j], seg[2][0][k])
             for k in range(nz) for j in range(ny) for i in range(nx)]
    hole = (1, 1, 1) if obstacle else None
    blocks, faces = [], {name: [] for name in WALLS + (OBST if obstacle else [])}
    for k in range(nz - 1):
        for j in range(ny - 1):
            for i in range(nx - 1):
                if (i, j, k) == hole:
                    continue
                h = [vid(i, j, k), vid(i + 1, j, k), vid(i + 1, j + 1, k), vid(i, j + 1, k),
                     vid(i, j, k + 1), vid(i + 1, j, k + 1), vid(i + 1, j + 1, k + 1), vid(i, j + 1, k + 1)]
                blocks.append("    hex (%s) (%d %d %d) simpleGrading (1 1 1)"
                              % (" ".join(map(str, h)), seg[0][1][i], seg[1][1][j], seg[2][1][k]))
                idx = (i, j, k)
                for axis, (lo_name, hi_name) in enumerate((("minX", "maxX"), ("minY", "maxY"), ("minZ", "maxZ"))):
                    last = len(seg[axis][0]) - 2
                    if idx[axis] == 0:
                        faces[lo_name].append([h[v] for v in HEX_FACES[lo_name]])
                    if idx[axis] == last:
                        faces[hi_name].append([h[v] for v in HEX_FACES[hi_name]])
                    if hole is not None:
                        for step, face_name, obst_name in ((1, hi_name, lo_name), (-1, lo_name, hi_name)):
                            nb = list(idx)
                            nb[axis] += step
                            if tuple(nb) == hole:
                                # the block's face towards the obstacle is the obstacle's
                                # face on the other side (obstacle_minX for the block at x-)
                                faces["obstacle_" + obst_name].append([h[v] for v in HEX_FACES[face_name]])
    body = "convertToMeters 1;\n\nvertices\n(\n%s\n);\n\nblocks\n(\n%s\n);\n\nedges ();\n\nboundary\n(\n" % (
        "\n".join("    (%r %r %r)" % v for v in verts), "\n".join(blocks))
    for name, fl in faces.items():
        body += "    %s\n    {\n        type wall;\n        inGroups 2(wall viewFactorWall);\n        faces\n        (\n%s\n        );\n    }\n" % (
            name, "\n".join("            (%s)" % " ".join(map(str, f)) for f in fl))
    body += ");\n\nmergePatchPairs ();\n"
    return body


CONTROL = """application     viewFactorsGen;
startFrom       startTime;
startTime       0;
stopAt          endTime;
endTime         1;
deltaT          1;
writeControl    timeStep;
writeInterval   1;
writeFormat     ascii;
writePrecision  17;
writeCompression off;
timeFormat      general;
timePrecision   6;
runTimeModifiable false;
"""
SCHEMES = """ddtSchemes { default steadyState; }
gradSchemes { default Gauss linear; }
divSchemes { default none; }
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
"""
SOLUTION = "solvers {}\n"


def write_case(case, n, obstacle, coarsest, max_rays):
    """An OpenFOAM case in `case`: the box (with the obstacle) at n cells per
    metre (system/blockMeshDict) and write_case_dicts."""
    if os.path.isdir(case):
        shutil.rmtree(case)
    foam_file(os.path.join(case, "system/blockMeshDict"), "dictionary", "system", "blockMeshDict",
              block_mesh_dict(n, obstacle))
    write_case_dicts(case, coarsest, max_rays)


def write_case_dicts(case, coarsest, max_rays):
    """controlDict, fvSchemes, fvSolution; viewFactorsDict with
    nFacesInCoarsestLevel `coarsest` on every patch (None: none, the caller
    writes finalAgglom as the identity) and maxDynListLength max_rays (the
    most candidate rays viewFactorsGen accepts; default 1e5)."""
    foam_file(os.path.join(case, "system/controlDict"), "dictionary", "system", "controlDict", CONTROL)
    foam_file(os.path.join(case, "system/fvSchemes"), "dictionary", "system", "fvSchemes", SCHEMES)
    foam_file(os.path.join(case, "system/fvSolution"), "dictionary", "system", "fvSolution", SOLUTION)
    body = "writeViewFactorMatrix true;\nwriteFacesAgglomeration false;\nwritePatchViewFactors false;\n" \
           "debug 0;\ndumpRays false;\nmaxDynListLength %d;\n\n" % max_rays
    if coarsest is not None:
        body += '".*"\n{\n    nFacesInCoarsestLevel %d;\n    featureAngle 10;\n}\n' % coarsest
    foam_file(os.path.join(case, "constant/viewFactorsDict"), "dictionary", "constant", "viewFactorsDict", body)


# ---------------------------------------------------------------------------
# Reading OpenFOAM's files
# ---------------------------------------------------------------------------

def _foam_body(path):
    """The text of an OpenFOAM file without comments and the FoamFile header."""
    with open(path) as f:
        text = f.read()
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    text = re.sub(r"FoamFile\s*\{[^}]*\}", " ", text, count=1)
    return text


def read_list_list(path, kind=float):
    """A List<List<T>> (labelListIOList, scalarListIOList) in ASCII; handles the
    uniform form n{v}."""
    text = _foam_body(path)
    tokens = re.findall(r"\d+\{[^}]*\}|[()]|[^\s(){}]+", text)
    pos = 0
    outer = int(tokens[pos]); pos += 1
    assert tokens[pos] == "("; pos += 1
    result = []
    for _ in range(outer):
        tok = tokens[pos]
        m = re.match(r"(\d+)\{([^}]*)\}", tok)
        if m:
            result.append(np.full(int(m.group(1)), kind(m.group(2))))
            pos += 1
            continue
        size = int(tok)
        assert tokens[pos + 1] == "(", (path, tokens[pos:pos + 3])
        values = tokens[pos + 2: pos + 2 + size]
        assert tokens[pos + 2 + size] == ")"
        result.append(np.array(values, dtype=kind))
        pos += size + 3
    return result


def read_boundary(case):
    """{patch name: (start, nFaces)} in the file's order, and the
    viewFactorWall patches (in that order)."""
    text = _foam_body(os.path.join(case, "constant/polyMesh/boundary"))
    patches, vf = [], []
    for name, body in re.findall(r"(\w+)\s*\{([^}]*)\}", text):
        start = int(re.search(r"startFace\s+(\d+)", body).group(1))
        size = int(re.search(r"nFaces\s+(\d+)", body).group(1))
        patches.append((name, start, size))
        if "viewFactorWall" in body:
            vf.append(name)
    return patches, vf


def read_boundary_faces(case):
    """The viewFactorWall patches' faces: (points (P x 3), faces (list of
    index arrays, OpenFOAM's order: normal out of the domain), patch index per
    face, patch names)."""
    patches, vf = read_boundary(case)
    pts_text = _foam_body(os.path.join(case, "constant/polyMesh/points"))
    points = np.array(re.findall(r"\(\s*([-+0-9.eE]+)\s+([-+0-9.eE]+)\s+([-+0-9.eE]+)\s*\)", pts_text),
                      dtype=float)
    # ASCII faceList: the count, "(", then one face "n(a b c ...)" a line
    with open(os.path.join(case, "constant/polyMesh/faces")) as f:
        lines = f.read().split("\n")
    first = next(k for k, line in enumerate(lines)
                 if line.strip() == "(" and k > 0 and lines[k - 1].strip().isdigit()) + 1
    faces, patch_of = [], []
    for p, (name, start, size) in enumerate(patches):
        if name not in vf:
            continue
        for line in lines[first + start:first + start + size]:
            m = re.match(r"\s*(\d+)\(([^)]*)\)\s*$", line)
            f = np.array(m.group(2).split(), dtype=np.int64)
            assert len(f) == int(m.group(1))
            faces.append(f)
            patch_of.append(vf.index(name))
    return points, faces, np.array(patch_of), vf


def face_area_vectors(points, faces):
    """Area vectors (the polygon's vector area), OpenFOAM's orientation."""
    out = np.zeros((len(faces), 3))
    for k, f in enumerate(faces):
        p = points[f]
        out[k] = 0.5 * np.cross(p, np.roll(p, -1, axis=0)).sum(axis=0)
    return out


def write_vtp(points, faces, patch_of, path):
    """The faces as a vtkPolyData for HemiRad, vertex order reversed (front
    face into the fluid), cell array SurfaceId = patch index."""
    from vtkmodules.vtkCommonCore import vtkPoints, vtkIntArray
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
    used = np.unique(np.concatenate(faces))
    remap = -np.ones(len(points), dtype=np.int64)
    remap[used] = np.arange(len(used))
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    for p in points[used]:
        pts.InsertNextPoint(*p)
    cells = vtkCellArray()
    for f in faces:
        ids = [int(remap[v]) for v in f[::-1]]
        cells.InsertNextCell(len(ids), ids)
    sid = vtkIntArray()
    sid.SetName("SurfaceId")
    for p in patch_of:
        sid.InsertNextValue(int(p))
    pd = vtkPolyData()
    pd.SetPoints(pts)
    pd.SetPolys(cells)
    pd.GetCellData().AddArray(sid)
    w = vtkXMLPolyDataWriter()
    w.SetFileName(path)
    w.SetInputData(pd)
    w.SetDataModeToBinary()
    if not w.Write():
        raise RuntimeError("could not write " + path)


def foam_coarse_rows(case):
    """viewFactorsGen's rows: per coarse face (its row order) the fine boundary
    faces (indices into read_boundary_faces' list) it agglomerates.
    The order: viewFactorWall patches in boundary order, in each the
    agglomerations in the order of their first fine face (singleCellFvMesh's
    patchFaceMap)."""
    patches, vf = read_boundary(case)
    agglom = read_list_list(os.path.join(case, "constant/finalAgglom"), int)
    rows = []
    offset = 0
    for p, (name, start, size) in enumerate(patches):
        if name not in vf:
            continue
        a = agglom[p]
        assert len(a) == size
        order = []
        seen = {}
        members = {}
        for i, g in enumerate(a):
            if g not in seen:
                seen[g] = len(order)
                order.append(g)
                members[g] = []
            members[g].append(offset + i)
        rows.extend(np.array(members[g]) for g in order)
        offset += size
    return rows


def foam_result(case, fine_area, patch_of, surfaces):
    """viewFactorsGen's F (constant/F, constant/globalFaceFaces) aggregated:
    (surface matrix S x S, row sums per coarse face, coarse faces, entries)."""
    rows = foam_coarse_rows(case)
    F = read_list_list(os.path.join(case, "constant/F"), float)
    cols = read_list_list(os.path.join(case, "constant/globalFaceFaces"), int)
    assert len(F) == len(rows) == len(cols), (len(F), len(rows), len(cols))
    coarse_area = np.array([fine_area[r].sum() for r in rows])
    coarse_surface = np.array([patch_of[r[0]] for r in rows])
    assert all((patch_of[r] == patch_of[r[0]]).all() for r in rows)
    S = len(surfaces)
    G = np.zeros((S, S))
    row_sum = np.zeros(len(rows))
    for r, (f, c) in enumerate(zip(F, cols)):
        row_sum[r] = f.sum()
        np.add.at(G[coarse_surface[r]], coarse_surface[c], f * coarse_area[r])
    surface_area = np.bincount(patch_of, weights=fine_area, minlength=S)
    return G / surface_area[:, None], row_sum, len(rows), int(sum(len(f) for f in F))


def aggregate(matrix, area, patch_of, S):
    """S^T diag(area) F S / A_surface for a CSR matrix F (facets x facets)."""
    import scipy.sparse
    n = len(patch_of)
    P = scipy.sparse.csr_matrix((np.ones(n), (np.arange(n), patch_of)), shape=(n, S))
    G = (P.T @ scipy.sparse.diags(area) @ matrix @ P).toarray()
    surface_area = np.bincount(patch_of, weights=area, minlength=S)
    return G / surface_area[:, None]


# ---------------------------------------------------------------------------
# Analytic factors
# ---------------------------------------------------------------------------

def _g_parallel(x, y, z):
    a, b = math.sqrt(y * y + z * z), math.sqrt(x * x + z * z)
    return (x * a * math.atan2(x, a) + y * b * math.atan2(y, b)
            - 0.5 * z * z * math.log(x * x + y * y + z * z))


def parallel_rectangles(r1, r2, z):
    """F_12 of aligned parallel rectangles r = ((x0, x1), (y0, y1)) a distance
    z apart (Howell's catalogue C-11: the sum over the corners of G)."""
    (x0, x1), (y0, y1) = r1
    (u0, u1), (v0, v1) = r2
    total = 0.0
    for i, x in enumerate((x0, x1)):
        for j, y in enumerate((y0, y1)):
            for k, u in enumerate((u0, u1)):
                for l, v in enumerate((v0, v1)):
                    total += (-1) ** (i + j + k + l) * _g_parallel(x - u, y - v, z)
    return total / (2 * math.pi * (x1 - x0) * (y1 - y0))


def analytic_pairs(obstacle):
    """{(surface I, surface J): F_IJ} for the pairs with a closed form:
    the cube's every pair; with the obstacle, its faces to the walls they
    face (parallel, nothing in between)."""
    idx = {name: k for k, name in enumerate(WALLS + (OBST if obstacle else []))}
    out = {}
    if not obstacle:
        opp = parallel_rectangles(((0, 1), (0, 1)), ((0, 1), (0, 1)), 1.0)
        adj = (1 - opp) / 4
        for a in range(6):
            for b in range(6):
                if a != b:
                    out[(a, b)] = opp if a // 2 == b // 2 else adj
        return out
    for axis, pair in enumerate((("minX", "maxX"), ("minY", "maxY"), ("minZ", "maxZ"))):
        others = [a for a in range(3) if a != axis]
        rect = tuple(OBSTACLE[a] for a in others)
        wall = ((0.0, 1.0), (0.0, 1.0))
        lo, hi = OBSTACLE[axis]
        for side, gap in ((0, lo), (1, 1.0 - hi)):
            f = parallel_rectangles(rect, wall, gap)
            i, j = idx["obstacle_" + pair[side]], idx[pair[side]]
            out[(i, j)] = f
            # reciprocity: A_wall F_wall,obst = A_obst F_obst,wall
            out[(j, i)] = f * (rect[0][1] - rect[0][0]) * (rect[1][1] - rect[1][0])
    return out


# ---------------------------------------------------------------------------
# Running the tools
# ---------------------------------------------------------------------------

FOAM_ENV = dict(os.environ, WM_PROJECT_DIR="/usr/share/openfoam", WM_PROJECT="OpenFOAM",
                WM_PROJECT_VERSION="v1912")


def write_identity_agglomeration(case):
    """constant/finalAgglom with every face its own coarse face (no
    agglomeration: viewFactorsGen then works on the facets themselves)."""
    patches, _ = read_boundary(case)
    lines = ["%d\n(" % len(patches)]
    for name, start, size in patches:
        lines.append("%d\n(\n%s\n)" % (size, "\n".join(str(i) for i in range(size))))
    lines.append(")\n")
    foam_file(os.path.join(case, "constant/finalAgglom"), "labelListList", "constant", "finalAgglom",
              "\n".join(lines))


def timed(cmd, cwd, cpus, log, env=None, timeout=None):
    """Runs cmd under nice, taskset -c cpus and /usr/bin/time -v; returns
    (wall seconds, peak RSS MiB, exit code)."""
    full = ["/usr/bin/time", "-v", "nice", "taskset", "-c", cpus] + cmd
    with open(log, "w") as out:
        t = time.time()
        try:
            rc = subprocess.run(full, cwd=cwd, stdout=out, stderr=subprocess.STDOUT,
                                env=env, timeout=timeout).returncode
        except subprocess.TimeoutExpired:
            rc = "timeout"
        wall = time.time() - t
    with open(log) as f:
        text = f.read()
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", text)
    e = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): ([\d:.]+)", text)
    if e:
        parts = [float(x) for x in e.group(1).split(":")]
        wall = sum(p * 60 ** k for k, p in enumerate(reversed(parts)))
    return wall, (int(m.group(1)) / 1024.0 if m else float("nan")), rc


def hemirad_worker(vtp, rays, seed, threads, out_json, points, surfaces):
    """In its own process: HemiRad's view factors of vtp, aggregated; the
    summary to out_json."""
    import hemirad
    from hemirad import pipeline
    from vtkmodules.util.numpy_support import vtk_to_numpy
    t0 = time.time()
    pd = pipeline.read_surface(vtp)
    t1 = time.time()
    vf = hemirad.view_factors(pd, view_factor_rays=rays, seed=seed, threads=threads,
                              points=points, view_factor_closure=False)
    t2 = time.time()
    po = vtk_to_numpy(vf.output.GetCellData().GetArray("SurfaceId")).astype(np.int64)
    G = aggregate(vf.matrix, vf.area, po, surfaces)
    dev = vf.row_sum - 1.0
    result = {
        "patches": int(pd.GetNumberOfCells()), "rays": rays, "seed": seed, "threads": threads,
        "points": points, "entries": int(vf.matrix.nnz),
        "engine_seconds": float(vf.stats.get("ViewFactorSeconds", float("nan"))),
        "call_seconds": t2 - t1, "read_seconds": t1 - t0,
        "row_sum_rms": float(np.sqrt(np.mean(dev ** 2))), "row_sum_max": float(np.abs(dev).max()),
        "sky_max": float(vf.sky.max()), "back_max": float(vf.back_face.max()),
        "settings": {k: vf.settings[k] for k in ("strategy", "estimator", "points", "batches")},
        "G": G.tolist(),
    }
    with open(out_json, "w") as f:
        json.dump(result, f)


class Runner:
    def __init__(self, scratch, force=False):
        self.scratch, self.force = scratch, force
        os.makedirs(scratch, exist_ok=True)

    def mesh(self, n, obstacle):
        """The case directory with blockMesh run, the facets and the .vtp."""
        name = "%s_n%d" % ("obstacle" if obstacle else "cube", n)
        base = os.path.join(self.scratch, name, "mesh")
        vtp = os.path.join(self.scratch, name, "surface.vtp")
        if self.force or not os.path.exists(vtp):
            write_case(base, n, obstacle, None, 1)
            wall, rss, rc = timed(["blockMesh"], base, "1", os.path.join(base, "log.blockMesh"), env=FOAM_ENV)
            if rc != 0:
                raise RuntimeError("blockMesh failed in " + base)
        points, faces, patch_of, names = read_boundary_faces(base)
        area_vec = face_area_vectors(points, faces)
        if not os.path.exists(vtp):
            write_vtp(points, faces, patch_of, vtp)
        return dict(name=name, n=n, obstacle=obstacle, base=base, vtp=vtp, facets=len(faces),
                    patch_of=patch_of, area=np.linalg.norm(area_vec, axis=1), names=names)

    def foam(self, mesh, coarsest, timeout=None):
        """faceAgglomerate (unless coarsest is None: the identity) and
        viewFactorsGen on a copy of the mesh case; cached in result.json."""
        tag = "vfgen_identity" if coarsest is None else "vfgen_c%d" % coarsest
        case = os.path.join(self.scratch, mesh["name"], tag)
        out = os.path.join(case, "result.json")
        if not self.force and os.path.exists(out):
            with open(out) as f:
                return json.load(f)
        if os.path.isdir(case):
            shutil.rmtree(case)
        shutil.copytree(os.path.join(mesh["base"], "constant/polyMesh"), os.path.join(case, "constant/polyMesh"))
        write_case_dicts(case, coarsest, 2 * 10 ** 9)
        res = {"tool": "viewFactorsGen", "config": tag, "coarsest": coarsest}
        if coarsest is None:
            write_identity_agglomeration(case)
            res["agglomerate_seconds"], res["agglomerate_rss_mib"] = 0.0, 0.0
        else:
            wall, rss, rc = timed(["faceAgglomerate", "-dict", "constant/viewFactorsDict"], case, "1",
                                  os.path.join(case, "log.faceAgglomerate"), env=FOAM_ENV)
            if rc != 0:
                res["error"] = "faceAgglomerate exit %s (log.faceAgglomerate)" % rc
                return res
            res["agglomerate_seconds"], res["agglomerate_rss_mib"] = wall, rss
        wall, rss, rc = timed(["viewFactorsGen"], case, "1", os.path.join(case, "log.viewFactorsGen"),
                              env=FOAM_ENV, timeout=timeout)
        res["seconds"], res["rss_mib"] = wall, rss
        if rc != 0:
            res["error"] = "viewFactorsGen exit %s (see %s/log.viewFactorsGen)" % (rc, case)
            with open(out, "w") as f:
                json.dump(res, f)
            return res
        G, row_sum, coarse, entries = foam_result(case, mesh["area"], mesh["patch_of"], mesh["names"])
        dev = row_sum - 1.0
        res.update(G=G.tolist(), coarse=coarse, entries=entries,
                   row_sum_rms=float(np.sqrt(np.mean(dev ** 2))), row_sum_max=float(np.abs(dev).max()))
        # the big files are not kept
        for big in ("F", "globalFaceFaces", "visibleFaceFaces", "mapDist"):
            p = os.path.join(case, "constant", big)
            if os.path.exists(p):
                os.remove(p)
        with open(out, "w") as f:
            json.dump(res, f)
        return res

    def hemirad(self, mesh, rays, seed=1, threads=1, points="Sobol"):
        tag = "hemirad_r%d_s%d_t%d_%s" % (rays, seed, threads, points)
        d = os.path.join(self.scratch, mesh["name"], "hemirad")
        os.makedirs(d, exist_ok=True)
        out = os.path.join(d, tag + ".json")
        if not self.force and os.path.exists(out):
            with open(out) as f:
                return json.load(f)
        cpus = "1" if threads == 1 else "0,1"
        cmd = [shutil.which("pvpython") or "pvpython", os.path.abspath(__file__), "--worker", mesh["vtp"], str(rays), str(seed),
               str(threads), out, points, str(len(mesh["names"]))]
        wall, rss, rc = timed(cmd, d, cpus, os.path.join(d, tag + ".log"))
        if rc != 0:
            return {"tool": "HemiRad", "rays": rays, "threads": threads, "error": "exit %s (%s.log)" % (rc, tag)}
        with open(out) as f:
            res = json.load(f)
        res.update(tool="HemiRad", seconds=wall, rss_mib=rss)
        with open(out, "w") as f:
            json.dump(res, f)
        return res


# ---------------------------------------------------------------------------
# Errors and the report
# ---------------------------------------------------------------------------

def errors(G, ref, analytic):
    """RMS and max |G - ref| over the surface pairs either finds non-zero
    (I != J), the surface row-sum error max |sum_J G_IJ - 1|, and the max
    error on the analytic pairs."""
    G, ref = np.asarray(G), np.asarray(ref)
    mask = ((ref > 0) | (G != 0)) & ~np.eye(len(G), dtype=bool)
    d = (G - ref)[mask]
    an = max(abs(G[i][j] - f) for (i, j), f in analytic.items())
    return dict(rms=float(np.sqrt(np.mean(d ** 2))), max=float(np.abs(d).max()), pairs=int(mask.sum()),
                surface_row_sum=float(np.abs(G.sum(axis=1) - 1).max()), analytic_max=float(an))


def time_to_error(ladder, target, key="seconds", error=lambda r: r["err"]["rms"]):
    """Interpolates (log-log) HemiRad's time to reach error `target` (the
    surface RMS error, or error(run)) on its ladder of runs (increasing
    rays); returns (seconds, note)."""
    pts = sorted((r["rays"], r[key], error(r)) for r in ladder)
    if pts[0][2] <= target:
        return pts[0][1], "<="
    for (r0, t0, e0), (r1, t1, e1) in zip(pts, pts[1:]):
        if e1 <= target < e0:
            # error ~ rays^a, time linear in rays between the two runs
            a = math.log(e1 / e0) / math.log(r1 / r0)
            rays = r0 * (target / e0) ** (1 / a)
            w = (rays - r0) / (r1 - r0)
            return t0 + w * (t1 - t0), "~"
    return pts[-1][1], ">"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scratch", default="/work/scratch/vfpeer/run",
                    help="where the OpenFOAM cases and the runs go (outside the repository)")
    ap.add_argument("--out", default=os.path.join(HERE, "results", "viewfactors_peer.md"))
    ap.add_argument("--quick", action="store_true", help="the smallest mesh only")
    ap.add_argument("--force", action="store_true", help="rerun what is cached in --scratch")
    ap.add_argument("--no-big", action="store_true", help="skip the 1e5-patch HemiRad run")
    args = ap.parse_args()
    run = Runner(args.scratch, args.force)
    log = lambda *a: print(*a, flush=True)

    # (scene, n, viewFactorsGen configurations, HemiRad ladder, rays of the 2-thread run)
    plan = [("cube", 8, [None, 30], [8, 16, 64, 256, 1024, 4096, 16384], 4096),
            ("obstacle", 8, [None, 30], [8, 16, 64, 256, 1024, 4096, 16384], 4096)]
    if not args.quick:
        plan += [("cube", 28, [30], [8, 16, 64, 256, 1024, 4096], 1024),
                 ("obstacle", 28, [None, 30], [8, 16, 64, 256, 1024, 4096], 1024),
                 ("obstacle", 56, [30, 400], [8, 16, 64, 256, 1024, 4096], 1024)]
    ref_rays, ref_seeds = (2 ** 17, 4) if not args.quick else (2 ** 14, 4)

    # the obstacle's reference: HemiRad with many rays on the smallest mesh, independent seeds
    ref_mesh = run.mesh(8, True)
    log("reference: %d rays per patch x %d seeds on %d facets" % (ref_rays, ref_seeds, ref_mesh["facets"]))
    ref_runs = [run.hemirad(ref_mesh, ref_rays, seed=100 + s) for s in range(ref_seeds)]
    for r in ref_runs:
        if "error" in r:
            raise RuntimeError("reference run failed: %s" % r["error"])
    Gs = np.array([r["G"] for r in ref_runs])
    ref_obstacle = Gs.mean(axis=0)
    ref_se = Gs.std(axis=0, ddof=1) / math.sqrt(ref_seeds)
    analytic = {True: analytic_pairs(True), False: analytic_pairs(False)}
    ref_cube = np.zeros((6, 6))
    for (i, j), f in analytic[False].items():
        ref_cube[i, j] = f
    mask = (ref_obstacle > 0) & ~np.eye(12, dtype=bool)
    ref_check = [(i, j, f, ref_obstacle[i, j], ref_se[i, j]) for (i, j), f in sorted(analytic[True].items())]

    rows = []
    for scene, n, configs, ladder, rays2 in plan:
        obstacle = scene == "obstacle"
        mesh = run.mesh(n, obstacle)
        ref = ref_obstacle if obstacle else ref_cube
        log("%s n=%d: %d facets" % (scene, n, mesh["facets"]))
        entry = dict(scene=scene, n=n, facets=mesh["facets"], foam=[], hemirad=[], two=None)
        for c in configs:
            log("  viewFactorsGen %s" % ("identity" if c is None else "nFacesInCoarsestLevel %d" % c))
            r = run.foam(mesh, c)
            if "error" not in r:
                r["err"] = errors(r["G"], ref, analytic[obstacle])
            log("   ", {k: r.get(k) for k in ("seconds", "rss_mib", "coarse", "error")}, r.get("err"))
            entry["foam"].append(r)
        for rays in ladder:
            r = run.hemirad(mesh, rays)
            if "error" not in r:
                r["err"] = errors(r["G"], ref, analytic[obstacle])
            log("  HemiRad %d rays:" % rays, {k: r.get(k) for k in ("seconds", "engine_seconds", "rss_mib", "error")},
                r.get("err", {}).get("rms"))
            entry["hemirad"].append(r)
        r = run.hemirad(mesh, rays2, threads=2)
        if "error" not in r:
            r["err"] = errors(r["G"], ref, analytic[obstacle])
        entry["two"] = r
        rows.append(entry)

    big = None
    if not args.quick and not args.no_big:
        mesh = run.mesh(120, True)
        log("1e5: %d facets" % mesh["facets"])
        big = run.hemirad(mesh, 256, threads=1)
        if "error" not in big:
            big["err"] = errors(big["G"], ref_obstacle, analytic[True])
        log("   ", {k: big.get(k) for k in ("seconds", "engine_seconds", "rss_mib", "entries", "error")})

    report(args, rows, big, ref_rays, ref_seeds, ref_mesh, ref_obstacle, ref_se, mask, ref_check)


NOTES = """## Notes

Written from the run of 2026-12-17 (the numbers cited are those of the tables; a rerun changes them a little).

- viewFactorsGen's error is systematic, HemiRad's is noise. viewFactorsGen sums the point kernel
  between facet centres, which overestimates the exchange of facets that meet at an edge: in the
  empty cube its surface factors are off by up to 0.0167 on 384 facets and 0.0048 on 4704 (about
  1/n), its row sums reach 1.24 on facets along the edges, and the agglomeration changes nothing
  there (identity and c = 30 agree to 1e-15: without obstruction only the visibility depends on it).
  With the obstacle, the one visibility ray per coarse pair adds all-or-nothing shadow errors: max
  0.030 (c = 30) against 0.018 (identity) on 448 facets, 0.012 (c = 30) against 0.0024 (c = 400) on
  21952.
- The surface-level speed-ups are large because HemiRad reaches viewFactorsGen's surface accuracy
  with 8 to 16 rays per patch (errors averaged over a whole surface's facets), where each facet's
  row is still noisy (row-sum RMS 0.12 at 16 rays). The per-facet table is the fairer one for a
  user who needs facet rows: 42x (wall) and 200x (engine) at 5488 facets. The ladder's errors are
  single-seed values, so the interpolated times are rough.
- The 10x target is met in engine time in every row but one (5488 facets, c = 30: 7.5x), and in
  wall time only where viewFactorsGen is expensive (5488 facets unagglomerated: 57x; 21952 facets
  with c = 400: 19x; with c = 30: at least 4.9x, HemiRad's cheapest run already more accurate). On
  the 384- and 448-facet meshes, and with c = 30 on 4704 and 5488 facets, viewFactorsGen takes 0.1
  to 1.3 s and HemiRad's process 1.6 to 2.4 s, most of it pvpython's start and the VTK imports (its
  engine time is 5 to 130 ms): there HemiRad is about 2 to 11x slower in wall time.
- viewFactorsGen's cost: its candidate rays are all facing coarse pairs, O(N^2): 5488 unagglomerated
  facets took 105 s and 2.4 GB (249 s in a trial run of the same case under heavier load), so 21952
  unagglomerated facets were not attempted (about 16x the rays and memory). Its default
  maxDynListLength (1e5 candidate rays) stops it with a fatal error beyond a few hundred coarse
  faces; this bench sets 2e9.
- HemiRad's memory follows the entries it stores: 5.9 GB for 9.2e7 entries (21952 facets, 4096 rays
  per patch), 4.3 GB for 4.9e7 (the 1e5-patch run), i.e. about 65 to 90 bytes per entry in the
  pvpython process (the core's arrays, the vtkTable, two scipy CSR matrices), against viewFactorsGen's
  955 MB for 6e6 entries. 1e5 patches at 256 rays per patch fit easily; 1024 rays would need about
  4x the entries.
- Two threads gained nothing here (21952 facets, 1024 rays: 17.5 s engine on two cores against
  14.2 s on one): the second core was busy with other work (load average about 2.3); this is not a
  scaling measurement.
- A closed enclosure with every front inwards should give back-face factors of exactly 0, but a few
  rays hit a back face: 1 of 1024 rays of one floor facet in the 4704-facet cube (facet 3916, on the
  edge where the floor meets the wall x = 1), 1/256 at most on 100800 facets. Negligible for the
  factors, reported for the engine's robustness at shared edges.
- The reference agrees with the analytic pairs within 1.6 standard errors except one pair (minY ->
  obstacle_minY, +3.1 SE with an SE from only 4 seeds; 1.6e-4 on the 0.794 factor). Its errors
  (SE RMS 1.8e-5) are 70x below viewFactorsGen's best RMS error (1.2e-3), but of the order of
  HemiRad's own at 4096 rays, whose RMS errors there are partly the reference's.
"""


def fmt(x, spec="%.3g"):
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else spec % x


def report(args, rows, big, ref_rays, ref_seeds, ref_mesh, ref, ref_se, mask, ref_check):
    out = []
    w = out.append
    w("# HemiRad view factors against OpenFOAM viewFactorsGen (issue 16, item 6)\n")
    w("Generated by `bench/viewfactors_peer.py` on %s (%d cores, shared). Rerun from the repository root:\n"
      % (time.strftime("%Y-%m-%d"), os.cpu_count()))
    w("    PYTHONPATH=build/python pvpython bench/viewfactors_peer.py --scratch /work/scratch/vfpeer/run\n")
    w("(the runs are cached in --scratch as JSON; `--force` reruns them). OpenFOAM: Debian's `openfoam` "
      "1912.200626 (viewFactorsGen v1912).\n")
    w("## Set-up\n")
    w("- Enclosure: blockMesh box 1 x 1 x 1 m; 'obstacle': with a box [0.25, 0.75] x [0.25, 0.75] x "
      "[0.25, 0.5] m cut out (26 blocks), 12 surfaces (6 walls, 6 obstacle faces); 'cube': without it, 6 "
      "surfaces. n cells per metre; the facets are the boundary quads, every patch in group viewFactorWall.")
    w("- HemiRad gets the identical quads (read back from constant/polyMesh, vertex order reversed so "
      "that the front faces into the fluid; every run's sky and back-face factors are 0 up to rounding, "
      "max over runs in the tables' notes). Defaults: strategy Uniform, Sobol points, Bidirectional "
      "estimator, 8 batches, closure off, seed 1.")
    w("- viewFactorsGen: `faceAgglomerate -dict constant/viewFactorsDict` with nFacesInCoarsestLevel c "
      "(featureAngle 10) on every patch, or 'identity': finalAgglom written as one coarse face per facet "
      "(no agglomeration); maxDynListLength 2e9 (its default, 1e5 candidate rays, stops it at a few "
      "hundred coarse faces). It tests visibility with one ray between coarse-face centres (all or "
      "nothing per coarse pair) and sums the point kernel cos cos dA dA / (pi r^2) over the facet pairs "
      "of each visible coarse pair.")
    w("- Compared quantity: factors aggregated to whole surfaces, F_IJ = sum_{i in I} A_i sum_{j in J} "
      "F_ij / A_I (viewFactorsGen's coarse rows, HemiRad's facet rows), over the surface pairs either "
      "tool or the reference finds non-zero (I != J). 'row sum' columns: RMS and max |sum_j F_ij - 1| "
      "over the tool's own rows (coarse faces for viewFactorsGen, facets for HemiRad); 'surf. row sum': "
      "max |sum_J F_IJ - 1| over surfaces; 'analytic': max error on the pairs with a closed form "
      "(obstacle: each obstacle face to the wall it faces and back, parallel and unobstructed; cube: "
      "all pairs, 0.2000438 adjacent and 0.1998249 opposite).")
    w("- Every run is its own process under `/usr/bin/time -v nice taskset -c 1` (two threads: "
      "`taskset -c 0,1`): 'wall s' is the process's elapsed time (HemiRad's includes pvpython's start "
      "and reading the .vtp; 'engine s' is its ViewFactorSeconds), 'RSS MiB' the maximum resident set "
      "size. viewFactorsGen's time excludes faceAgglomerate (given separately).\n")
    # reference
    w("## Reference\n")
    w("Cube: analytic. Obstacle: HemiRad, %d rays per patch x %d seeds (100..%d) on the %d-facet mesh "
      "(the surface factors do not depend on the meshing); standard error from the seeds' spread: RMS %s, "
      "max %s over the %d non-zero pairs. Against the analytic pairs:\n"
      % (ref_rays, ref_seeds, 99 + ref_seeds, ref_mesh["facets"], fmt(float(np.sqrt(np.mean(ref_se[mask] ** 2)))),
         fmt(float(ref_se[mask].max())), int(mask.sum())))
    names = WALLS + OBST
    w("| pair | analytic | reference | difference | std. error | difference / SE |")
    w("|---|---|---|---|---|---|")
    for i, j, f, g, se in ref_check:
        w("| %s -> %s | %.6f | %.6f | %+.2e | %.1e | %+.1f |" % (names[i], names[j], f, g, g - f, se,
                                                               (g - f) / se if se > 0 else float("nan")))
    w("")
    # main table
    w("## Side by side\n")
    w("| scene | facets | tool | configuration | rows | wall s | engine s | RSS MiB | entries | RMS error | "
      "max error | analytic max | row sum RMS / max | surf. row sum |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    notes = []
    for e in rows:
        for r in e["foam"]:
            cfg = "identity" if r["coarsest"] is None else "c = %d" % r["coarsest"]
            if "error" in r:
                w("| %s | %d | viewFactorsGen | %s | - | %s | - | %s | - | failed: %s | | | | |"
                  % (e["scene"], e["facets"], cfg, fmt(r.get("seconds")), fmt(r.get("rss_mib"), "%.0f"), r["error"]))
                continue
            w("| %s | %d | viewFactorsGen | %s (+ faceAgglomerate %s s) | %d | %s | - | %s | %d | %s | %s | %s | %s / %s | %s |"
              % (e["scene"], e["facets"], cfg, fmt(r["agglomerate_seconds"], "%.2f"), r["coarse"],
                 fmt(r["seconds"], "%.2f"), fmt(r["rss_mib"], "%.0f"), r["entries"], fmt(r["err"]["rms"]),
                 fmt(r["err"]["max"]), fmt(r["err"]["analytic_max"]), fmt(r["row_sum_rms"]), fmt(r["row_sum_max"]),
                 fmt(r["err"]["surface_row_sum"])))
        for r in e["hemirad"] + [e["two"]]:
            if "error" in r:
                w("| %s | %d | HemiRad | %d rays, %d thr. | - | - | - | - | - | failed: %s | | | | |"
                  % (e["scene"], e["facets"], r["rays"], r["threads"], r["error"]))
                continue
            w("| %s | %d | HemiRad | %d rays, %d thr. | %d | %s | %s | %s | %d | %s | %s | %s | %s / %s | %s |"
              % (e["scene"], e["facets"], r["rays"], r["threads"], r["patches"], fmt(r["seconds"], "%.2f"),
                 fmt(r["engine_seconds"], "%.2f"), fmt(r["rss_mib"], "%.0f"), r["entries"], fmt(r["err"]["rms"]),
                 fmt(r["err"]["max"]), fmt(r["err"]["analytic_max"]), fmt(r["row_sum_rms"]), fmt(r["row_sum_max"]),
                 fmt(r["err"]["surface_row_sum"])))
            notes.append(max(r["sky_max"], r["back_max"]))
    w("")
    if notes:
        w("Largest sky or back-face factor of any HemiRad facet in these runs: %s.\n" % fmt(max(notes)))
    # time to accuracy
    w("## HemiRad's time to viewFactorsGen's accuracy\n")
    w("HemiRad's one-thread ladder (rays per patch as above, seed 1) interpolated log-log to the RMS "
      "surface error of each viewFactorsGen run on the same mesh ('<=': HemiRad's cheapest run is already "
      "at least as accurate; '>': not reached). Speed-up = viewFactorsGen's wall time (faceAgglomerate "
      "included) / HemiRad's.\n")
    w("| scene | facets | viewFactorsGen | its RMS error | its s (with agglom.) | HemiRad wall s | speed-up | "
      "HemiRad engine s | speed-up (engine) |")
    w("|---|---|---|---|---|---|---|---|---|")
    for e in rows:
        ladder = [r for r in e["hemirad"] if "error" not in r]
        for r in e["foam"]:
            if "error" in r or not ladder:
                continue
            target = r["err"]["rms"]
            t, how = time_to_error(ladder, target)
            te, how_e = time_to_error(ladder, target, "engine_seconds")
            total = r["seconds"] + r["agglomerate_seconds"]
            cfg = "identity" if r["coarsest"] is None else "c = %d" % r["coarsest"]
            w("| %s | %d | %s | %s | %.2f | %s %.3g | %s%.2g | %s %.3g | %s%.2g |"
              % (e["scene"], e["facets"], cfg, fmt(target), total, how, t, "<=" if how == ">" else ">=" if how == "<=" else "",
                 total / t, how_e, te, "<=" if how_e == ">" else ">=" if how_e == "<=" else "", total / te))
    w("")
    w("Per facet instead of per surface: the RMS row-sum error |sum_j F_ij - 1| over the facets, where "
      "viewFactorsGen's rows are the facets (identity). HemiRad's is noise, falling as its rays grow; "
      "viewFactorsGen's is the point kernel's bias near edges and corners (row sums up to 1.24).\n")
    w("| scene | facets | viewFactorsGen row sum RMS | its s | HemiRad wall s | speed-up | HemiRad engine s | "
      "speed-up (engine) |")
    w("|---|---|---|---|---|---|---|---|")
    for e in rows:
        ladder = [r for r in e["hemirad"] if "error" not in r]
        for r in e["foam"]:
            if "error" in r or not ladder or r["coarsest"] is not None:
                continue
            target = r["row_sum_rms"]
            per_row = lambda h: h["row_sum_rms"]
            t, how = time_to_error(ladder, target, error=per_row)
            te, how_e = time_to_error(ladder, target, "engine_seconds", error=per_row)
            total = r["seconds"] + r["agglomerate_seconds"]
            w("| %s | %d | %s | %.2f | %s %.3g | %s%.2g | %s %.3g | %s%.2g |"
              % (e["scene"], e["facets"], fmt(target), total, how, t, "<=" if how == ">" else ">=" if how == "<=" else "",
                 total / t, how_e, te, "<=" if how_e == ">" else ">=" if how_e == "<=" else "", total / te))
    w("")
    w(NOTES)
    if big is not None:
        w("## 1e5 patches (HemiRad alone)\n")
        if "error" in big:
            w("Failed: %s\n" % big["error"])
        else:
            w("Obstacle, n = 120: %d facets, 256 rays per patch, one thread: wall %.1f s (engine %.1f s), "
              "peak RSS %.0f MiB, %d non-zero factors (%.0f per row); surface RMS error %s, row sum RMS %s "
              "(max %s).\n" % (big["patches"], big["seconds"], big["engine_seconds"], big["rss_mib"],
                               big["entries"], big["entries"] / big["patches"], fmt(big["err"]["rms"]),
                               fmt(big["row_sum_rms"]), fmt(big["row_sum_max"])))
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out, "w") as f:
        f.write("\n".join(out) + "\n")
    print("wrote", args.out)


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--worker":
        vtp, rays, seed, threads, out_json, points, surfaces = sys.argv[2:9]
        hemirad_worker(vtp, int(rays), int(seed), int(threads), out_json, points, int(surfaces))
    else:
        main()
