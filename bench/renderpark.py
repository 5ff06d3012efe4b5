"""RenderPark (rpkCpp) stochastic Jacobi radiosity against HemiRad on the
Cornell box, one core each: rays and wall time to an area-weighted relative
RMSE of 5%, 2% and 1% against an independent reference.

    PYTHONPATH=build/python HEMIRAD_BUILD=build pvpython bench/renderpark.py \\
        --rpk /work/scratch/rpk/build/rpk [--quick] [--out DIR] \\
        [--hemirad NAME='ARGS' ...] [--meshes cornell_1814,cornell_10160] [--report-only]

The peer is built outside the repository (never vendored); this script
neither fetches nor builds it. `--rpk PATH` (or the environment variable
HEMIRAD_RPK) names the binary; without it the script says so in one line and
exits with status 2.

Building the peer (about 15 s of compiling; needs cmake, a C++ compiler and
the GL/GLU/GLUT development packages: libgl-dev libglu1-mesa-dev
freeglut3-dev on Debian 12). The measurement patch is
/work/shared/peers/renderpark/rpk_peer_patch.diff (see the README beside
it): it adds only RPK_DUMP (per-patch output), RPK_SEED (srand48),
RPK_SJ_PRNG (drand48 instead of Niederreiter local lines) and the
PEER_WALL_SECONDS line; without the variables rpk behaves as shipped.

    git clone https://github.com/OscarChavarro/rpkCpp /work/scratch/rpk/src
    #   (here, without internet: fetch github:OscarChavarro/rpkCpp gives a git
    #    directory G whose doc/ PDFs are absent, so export the tree without them:
    #    mkdir -p /work/scratch/rpk/src && git --git-dir=G archive HEAD -- . ':(exclude)doc' \\
    #        | tar -x -C /work/scratch/rpk/src )
    cd /work/scratch/rpk/src && patch -p1 < /work/shared/peers/renderpark/rpk_peer_patch.diff
    cmake -S /work/scratch/rpk/src -B /work/scratch/rpk/build -DCMAKE_BUILD_TYPE=Release
    cmake --build /work/scratch/rpk/build -j2          # -> /work/scratch/rpk/build/rpk

(measured with rpkCpp commit 37e5ff4e, 2026-12). rpk prints "'30' is not a
valid integer value" for every integer option: a bug of its parser (it
reports success as failure); the value is used, as the traced rays show.

What it runs, per mesh (make_cornell_mgf.py, --cell 50 --tri: 1,814
triangles; --cell 20 --tri: 10,160; MGF for rpk and the identical OBJ, same
face order, for HemiRad, written with a material file into
OUT/renderpark_meshes/), per ray budget (a geometric ladder) and seed:

- HemiRad through its command line, `pvpython -m hemirad MESH.obj
  --materials MESH.json --no-render --threads 1 --threshold 1e-5 --rays N
  --seed S` followed by each configuration's arguments verbatim (later
  arguments win, so a configuration may change the threshold too). Rays =
  the TransportRays + SubdivisionRays of the result, seconds = its
  SolveSeconds (the solve; file reading and the Embree scene build are
  outside it).
- rpk with `-raytracing-method none -radiance-method StochJacobi
  -srr-ray-units U -iterations 10 -srr-hierarchical no -srr-clustering none`
  and each configuration's options (RenderPark's own names); RPK_SEED=S;
  rays = its final "Radiance rays" count, seconds = PEER_WALL_SECONDS
  (the radiance iterations; file reading excluded).
- Both under `taskset -c 0` (--cpu; -1: no pinning), one after the other,
  the order alternating with the seed.

Ray units to rays (raycasting/stochasticRaytracing/mcrad.cpp and
StochasticJacobiRadianceMethod.cpp): rpk first sets
initialNumberOfRays = units x areaFrac, where areaFrac = total area / the
area of the patch at which the smallest patches first cover 10% of the total
area (about the patch count for a uniform mesh). Iteration 1 is a sequence of
incremental shooting steps, each with round(unshot fraction x
initialNumberOfRays) rays, until the unshot power is below 1% of the
emitted; every later iteration (a regular Jacobi step on the total radiance,
merged with the earlier ones by its quality weights) traces as many rays as
the whole of iteration 1. So rays = iterations x (rays of iteration 1),
linear in the units; one traced ray is one local line, used in both
directions when -srr-bidirectional is on (one ray cast either way, which is
what is counted on both sides here). The script measures the rays per unit
with one calibration run (units 1) per mesh and sets U = budget / that.

Error (strategies.metrics, the function of strategies.py): area-weighted
relative RMSE of the luminance over the non-emitting patches the reference
lights (B > 0), for both codes alike; RenderPark's radiance x pi is its
radiosity (the mesh is in mm for both codes and for the reference, whose
light emits pi W/mm^2: only ratios matter). Reference:
bench/reference_solver.cpp (`hemirad_reference`, stratified form factors
with reciprocity, Gauss-Seidel), cached in OUT/cache/ under strategies.py's
key of the scene and of the reference solver; its own relative RMS error
(from two independent halves) over the same patches is reported, and its
square is subtracted from every mean squared error before the curves are
read (E[measured MSE] = MSE + reference's, the two being independent).

A second error, "exposed", leaves out the floor triangles that lie partly or
wholly under the two blocks: those are where the two codes differ in
meaning, not in noise. rpk lets rays through back faces (it intersects front
faces only, localline.cpp); HemiRad and the reference absorb them (HemiRad's
BackFacePower: 0.31% of the emitted power at 1,814 triangles, 0.13% at
10,160). A bidirectional local line that leaves the hidden part of such a
triangle passes out through a block's wall and carries the room's light
back to it, so rpk's radiosity of those triangles converges to a different
value (checked with a scratch rpk build whose back faces absorb: its bias
there vanishes).

On these meshes the floor runs on under the blocks, and some of the floor
triangles partly under them see the light through a sliver (radiosity down
to 5e-7 of the floor's at 10,160 triangles): their relative errors are
heavy-tailed for any Monte Carlo estimate and they dominate the all-patch
error (and the reference's own: 0.97% over all patches of the large mesh,
0.25% over the exposed ones, with 960,000 rays per patch). A level is judged
only where it is at least JUDGED (3) times the reference's own RMSE.

Writes OUT/renderpark.csv (every run) and OUT/renderpark.md (per mesh and
configuration: rays and seconds to 5%/2%/1%, read off the log-log curve of
the seed means, and RenderPark's best against HemiRad's best). The full run
took 25 minutes on the shared 2-core machine, with the references cached
(solving them took 8 and 48 minutes there). --quick: the small mesh, two
budgets, one seed, into build/bench-quick/ unless --out says otherwise, in
about 30 s (with a small reference unless a larger one is cached there).
--report-only: renderpark.md again from OUT/renderpark.csv.
"""
import argparse
import csv
import datetime
import json
import math
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkFiltersVerdict import vtkCellSizeFilter
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLUnstructuredGridReader

import strategies
from targets import interp_time, write_rows

HERE = os.path.dirname(os.path.abspath(__file__))
MESH_TOOL = os.environ.get("HEMIRAD_MGF_TOOL", "/work/shared/peers/renderpark/make_cornell_mgf.py")

# (name, make_cornell_mgf.py --cell, triangles, budgets of the full run,
#  reference rays per patch of the full run). HemiRad, about 5x faster a ray,
# also runs HEMIRAD_EXTRA (1e8 rays) so that its curve reaches the lower levels.
MESHES = [
    ("cornell_1814", 50, 1814, [100000, 300000, 1000000, 3000000, 10000000, 30000000], 1280000),
    ("cornell_10160", 20, 10160, [300000, 1000000, 3000000, 10000000, 30000000], 960000),
]
HEMIRAD_EXTRA = [100000000]
QUICK_BUDGETS = [100000, 1000000]
QUICK_REF_RAYS = 40000
SEEDS, QUICK_SEEDS = [1, 2, 3], [1]
TARGETS = (0.05, 0.02, 0.01)

# RenderPark: the peer README's configuration and variants by rpk's own
# options. (label, options, environment, largest budget or None, in the
# time-to-error tables). The control variate is biased (its error stalls):
# two budgets, one seed, as a note.
RPK_BASE = ["-raytracing-method", "none", "-radiance-method", "StochJacobi", "-iterations", "10",
            "-srr-hierarchical", "no", "-srr-clustering", "none"]
RPK_CONFIGS = [
    ("bidirectional", ["-srr-bidirectional", "yes"], {}, None, True),
    ("unidirectional", ["-srr-bidirectional", "no"], {}, None, True),
    ("bidirectional, drand48 lines", ["-srr-bidirectional", "yes"], {"RPK_SJ_PRNG": "1"}, 3000000, True),
    ("bidirectional, control variate", ["-srr-bidirectional", "yes", "-srr-control-variate", "yes"], {},
     "note", False),
]
CV_BUDGETS = (1000000, 10000000)  # small mesh only

# The floor footprints of the two blocks (x, z in mm; the Cornell data of
# make_cornell_mgf.py). Floor triangles overlapping them are partly hidden.
BLOCKS = [[(130, 65), (82, 225), (240, 272), (290, 114)],
          [(423, 247), (265, 296), (314, 456), (472, 406)]]


def die(msg):
    print("renderpark.py: " + msg, file=sys.stderr, flush=True)
    sys.exit(2)


def run(cmd, env=None, cwd=None):
    r = subprocess.run(cmd, env=env, cwd=cwd, capture_output=True, text=True)
    if r.returncode != 0:
        die("%s failed (exit %d):\n%s" % (" ".join(cmd), r.returncode, (r.stdout + r.stderr)[-3000:]))
    return r


# ---------------------------------------------------------------- meshes


def make_mesh(name, cell, triangles, folder):
    """MGF + OBJ + material file + prepared VTP of one mesh; returns paths and
    the light radiance."""
    os.makedirs(folder, exist_ok=True)
    mgf, obj = os.path.join(folder, name + ".mgf"), os.path.join(folder, name + ".obj")
    if not os.path.isfile(MESH_TOOL):
        die("mesh generator not found: %s (set HEMIRAD_MGF_TOOL or --mesh-tool)" % MESH_TOOL)
    out = run(["python3", MESH_TOOL, mgf, "--cell", str(cell), "--tri", "--obj", obj]).stdout
    faces = int(re.search(r"faces: (\d+)", out).group(1))
    if faces != triangles:
        die("%s: %d faces, expected %d" % (name, faces, triangles))
    # Materials from the OBJ's own header, so they are the MGF's.
    with open(obj) as f:
        head = f.readline() + f.readline()
    radiance = float(re.search(r"light radiance ([0-9.eE+-]+)", head).group(1))
    refl = dict(re.findall(r"(white|red|green) ([0-9.,]+)", head))
    mats = {k: {"reflectance": [float(x) for x in v.split(",")]} for k, v in refl.items()}
    mats["light"] = {"emission": [math.pi * radiance] * 3, "reflectance": 0}
    materials = os.path.join(folder, name + ".json")
    with open(materials, "w") as f:
        f.write("{\n%s\n}\n" % ",\n".join("  %s: %s" % (json.dumps(k), json.dumps(v)) for k, v in mats.items()))
    vtp = os.path.join(folder, name + ".vtp")
    run(hemirad_cmd() + [obj, "--materials", materials, "--prepare", vtp])
    return dict(mgf=mgf, obj=obj, materials=materials, vtp=vtp, radiance=radiance)


def hidden_floor(obj):
    """Masks of the OBJ's faces on the floor (y = 0) that overlap a block's
    footprint (separating axis test; touching edges do not count), and of
    every floor face."""
    verts, faces = [], []
    with open(obj) as f:
        for line in f:
            if line.startswith("v "):
                verts.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("f "):
                faces.append([int(x.split("/")[0]) - 1 for x in line.split()[1:]])
    verts = np.asarray(verts)

    def overlap(P, Q):
        for poly in (P, Q):
            for k in range(len(poly)):
                e = np.subtract(poly[(k + 1) % len(poly)], poly[k])
                axis = np.array([-e[1], e[0]]) / np.hypot(*e)
                p, q = np.dot(P, axis), np.dot(Q, axis)
                if min(p.max(), q.max()) - max(p.min(), q.min()) <= 1e-6:
                    return False
        return True

    mask, floor = np.zeros(len(faces), bool), np.zeros(len(faces), bool)
    for i, f in enumerate(faces):
        P = verts[f]
        if np.all(np.abs(P[:, 1]) < 1e-9):
            floor[i] = True
            mask[i] = any(overlap(P[:, [0, 2]], np.asarray(b, float)) for b in BLOCKS)
    return mask, floor


def read_polydata(path):
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def cell_areas(data):
    f = vtkCellSizeFilter()
    f.SetInputData(data)
    f.ComputeAreaOn()
    f.Update()
    return vtk_to_numpy(f.GetOutput().GetCellData().GetArray("Area")).astype(float)


# ------------------------------------------------------------- reference


def reference(name, vtp, cache, min_rays):
    """strategies.py's cached reference of the prepared mesh, the cached one
    with the most rays per patch (at least min_rays): B (cells x 3), areas,
    per-patch standard errors (cells x 3), rays per patch."""
    pd = read_polydata(vtp)
    os.makedirs(cache, exist_ok=True)
    vtp_c, key = strategies.reference_key(name, pd, cache)
    prefix, suffix = name + "_ref_", "_" + key + ".csv"
    cached = [int(f[len(prefix):-len(suffix)]) for f in os.listdir(cache)
              if f.startswith(prefix) and f.endswith(suffix) and f[len(prefix):-len(suffix)].isdigit()]
    rays = max([min_rays] + cached)
    path = os.path.join(cache, "%s_ref_%d_%s.csv" % (name, rays, key))
    if not os.path.isfile(path):
        print("%s: reference, %d rays per patch (hemirad_reference, both cores) ..." % (name, rays), flush=True)
    t0 = time.time()
    B, area, _ = strategies.cached_reference(name, vtp_c, key, cache, rays)
    if time.time() - t0 > 5:
        print("  reference took %.0f s" % (time.time() - t0), flush=True)
    data = np.loadtxt(path, delimiter=",", skiprows=2)
    data = data[np.argsort(data[:, 0])]
    emission = vtk_to_numpy(pd.GetCellData().GetArray("Emission")).astype(float)
    return B, area, data[:, 5:8], emission.max(1) > 0, rays


def reference_rms(B, se, area, mask):
    """The reference's own relative RMS error over the patches of `mask` it
    lights, as strategies.metrics weighs them."""
    lum = B.mean(1)
    m = mask & (lum > 0)
    w = area[m] / area[m].sum()
    return math.sqrt(np.sum(w * (se[m].mean(1) / lum[m]) ** 2))


# ------------------------------------------------------------------ runs


def hemirad_cmd():
    exe = os.environ.get("PVPYTHON") or shutil.which("pvpython")
    if not exe:
        die("pvpython not found on PATH (or set PVPYTHON)")
    return [exe, "-m", "hemirad"]


def pinned(cmd, cpu):
    return (["taskset", "-c", str(cpu)] + cmd) if cpu >= 0 and shutil.which("taskset") else cmd


def run_hemirad(mesh, args, rays, seed, tmp, cpu):
    vtu = os.path.join(tmp, "hemirad.vtu")
    cmd = hemirad_cmd() + [mesh["obj"], "--materials", mesh["materials"], "-o", vtu, "--no-render",
                           "--threads", "1", "--threshold", "1e-5", "--rays", str(rays), "--seed", str(seed)]
    run(pinned(cmd + shlex.split(args), cpu))
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(vtu)
    r.Update()
    out = r.GetOutput()
    fd = out.GetFieldData()
    value = lambda name, c=0: fd.GetArray(name).GetComponent(0, c)
    emitted = sum(value("TotalEmittedPower", c) for c in range(3))
    return dict(B=vtk_to_numpy(out.GetCellData().GetArray("Radiosity")).astype(float),
                rays=int(value("TransportRays") + value("SubdivisionRays")),
                seconds=value("SolveSeconds"),
                backface=sum(value("BackFacePower", c) for c in range(3)) / emitted,
                output=out)


def run_rpk(rpk, mesh, options, env_extra, units, seed, tmp, cpu):
    dump = os.path.join(tmp, "rpk.csv")
    env = dict(os.environ, RPK_DUMP=dump, RPK_SEED=str(seed), **env_extra)
    for var in ("RPK_SJ_PRNG",):
        if var not in env_extra:
            env.pop(var, None)
    cmd = [rpk, mesh["mgf"]] + RPK_BASE + ["-srr-ray-units", str(units)] + options
    r = run(pinned(cmd, cpu), env=env, cwd=tmp)
    rays = re.findall(r"Radiance rays: (\d+)", r.stdout)
    secs = re.findall(r"PEER_WALL_SECONDS ([0-9.eE+-]+)", r.stdout)
    if not rays or not secs or not os.path.isfile(dump):
        die("rpk printed no ray count / PEER_WALL_SECONDS or wrote no RPK_DUMP: is it the patched build?")
    d = np.loadtxt(dump, delimiter=",", skiprows=1)
    os.remove(dump)
    # index, patch_id, area, rad rgb, leaf-averaged rad rgb, rd rgb, ed rgb
    return dict(B=math.pi * d[:, 6:9], area=d[:, 2], rays=int(rays[-1]), seconds=float(secs[-1]))


def errors(B, ref, area, emitter, hidden, floor_mask):
    """rmse (every non-emitting patch the reference lights), rmse_exposed
    (without the floor under the blocks), bias (area-weighted mean signed
    relative error, same patches as rmse), bias_hidden (on the partly hidden
    floor), power_ratio (sum A B / sum A B_ref over the exposed patches),
    unlit_level (the triangles wholly under a block against the exposed
    floor: 0 in the reference)."""
    ne = ~emitter
    m_all = strategies.metrics(B[ne], ref[ne], area[ne])
    ex = ne & ~hidden
    m_ex = strategies.metrics(B[ex], ref[ex], area[ex])
    lum, rl = B.mean(1), ref.mean(1)
    h = hidden & (rl > 0)
    wh = area[h] / area[h].sum()
    # The floor triangles wholly under a block (unlit in the reference, not
    # judged): their mean radiosity relative to the exposed floor's.
    dark, floor = hidden & (rl <= 0), ~hidden & ~emitter & floor_mask
    return dict(rmse=m_all["rmse"], rmse_exposed=m_ex["rmse"], bias=m_all["bias"],
                bias_hidden=float(np.sum(wh * (lum[h] - rl[h]) / rl[h])),
                power_ratio=float(np.sum(area[ex] * lum[ex]) / np.sum(area[ex] * rl[ex])),
                unlit_level=float(np.sum(area[dark] * lum[dark]) / np.sum(area[dark]) /
                                  (np.sum(area[floor] * lum[floor]) / np.sum(area[floor]))))


def plan(budget, budgets, k, seed, seeds, per_unit, hemirad_configs, small, quick):
    """The runs of one budget and seed: (code, label, arguments, rpk's ray
    units), in alternating order (k: the seed's index)."""
    jobs = [("HemiRad", label, a, None) for label, a in hemirad_configs]
    for label, options, env, limit, _ in RPK_CONFIGS:
        if budget not in budgets:  # HEMIRAD_EXTRA
            continue
        if limit == "note":
            if seed != seeds[0] or budget not in CV_BUDGETS or quick or not small:
                continue
        elif limit is not None and budget > limit:
            continue
        jobs.append(("RenderPark", label, (options, env), max(1, round(budget / per_unit))))
    return jobs[::-1] if k % 2 else jobs


def measure_mesh(args, rpk, budgets, seeds, spec, hemirad_configs):
    """Every run on one mesh (spec: a row of MESHES): the CSV rows."""
    name, cell, triangles, _, ref_rays = spec
    mesh = make_mesh(name, cell, triangles, os.path.join(args.out, "renderpark_meshes"))
    ref, area, se, emitter, rays_pp = reference(name, mesh["vtp"], os.path.join(args.out, "cache"),
                                                QUICK_REF_RAYS if args.quick else ref_rays)
    hidden, floor = hidden_floor(mesh["obj"])
    ref_all = reference_rms(ref, se, area, ~emitter)
    ref_ex = reference_rms(ref, se, area, ~emitter & ~hidden)
    print("%s: %d triangles, %d partly hidden floor triangles (%d unlit in the reference), reference "
          "%d rays per patch, own relative RMS error %.3f%% (exposed %.3f%%)"
          % (name, triangles, hidden.sum(), np.sum(hidden & (ref.mean(1) <= 0)), rays_pp, 100 * ref_all,
             100 * ref_ex), flush=True)
    common = dict(mesh=name, patches=triangles, reference_rays_per_patch=rays_pp,
                  reference_rmse=ref_all, reference_rmse_exposed=ref_ex)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        # Calibration: rays per ray unit (they do not depend on the options
        # varied here; the CSV's ray_units column shows it).
        cal = run_rpk(rpk, mesh, RPK_CONFIGS[0][1], {}, 1, 1, tmp, args.cpu)
        if np.max(np.abs(cal["area"] / area - 1)) > 1e-4:
            die("%s: rpk's patch areas differ from the reference's: face order?" % name)
        per_unit = cal["rays"]
        print("  rpk: %d rays per -srr-ray-units (iterations 10)" % per_unit, flush=True)
        checked = False
        for budget in budgets + ([] if args.quick else HEMIRAD_EXTRA):
            for k, seed in enumerate(seeds):
                for code, label, a, units in plan(budget, budgets, k, seed, seeds, per_unit, hemirad_configs,
                                                  name == MESHES[0][0], args.quick):
                    if code == "HemiRad":
                        res = run_hemirad(mesh, a, budget, seed, tmp, args.cpu)
                        if not checked and np.max(np.abs(cell_areas(res["output"]) / area - 1)) > 1e-4:
                            die("%s: HemiRad's cell areas differ from the reference's" % name)
                        checked = True
                        text = a
                    else:
                        res = run_rpk(rpk, mesh, a[0], a[1], units, seed, tmp, args.cpu)
                        text = " ".join(["%s=%s" % kv for kv in a[1].items()] + a[0])
                    row = dict(code=code, config=label, mesh=name, budget=budget, seed=seed, rays=res["rays"],
                               seconds=res["seconds"])
                    row.update(errors(res["B"], ref, area, emitter, hidden, floor))
                    row.update(ray_units=units or "", backface_fraction=res.get("backface", ""), args=text,
                               **common)
                    rows.append(row)
                    print("  %-10s %-32s %9d rays (seed %d) %8.3f s  RMSE %6.2f%%  exposed %6.2f%%  "
                          "bias %+6.2f%%  hidden-floor bias %+7.1f%%" % (
                              code, label, row["rays"], seed, row["seconds"], 100 * row["rmse"],
                              100 * row["rmse_exposed"], 100 * row["bias"], 100 * row["bias_hidden"]),
                          flush=True)
    return rows


# ---------------------------------------------------------------- report


def curve(rows, key):
    """Per budget: (mean rays, mean seconds, RMSE of the seed mean squared
    error less the reference's own), sorted by budget."""
    out = []
    for b in sorted({r["budget"] for r in rows}):
        rs = [r for r in rows if r["budget"] == b]
        mse = np.mean([r[key] ** 2 for r in rs]) - rs[0]["reference_" + key] ** 2
        out.append((np.mean([r["rays"] for r in rs]), np.mean([r["seconds"] for r in rs]),
                    math.sqrt(max(mse, 1e-12)), len(rs)))
    return out


def reach(c, level, x):
    """Rays (x=0) or seconds (x=1) at which the curve c reaches `level`
    (targets.interp_time, log-log between the budgets around it): a number,
    '<' + first point when it starts below, None when it never gets there."""
    if c and c[0][2] <= level:
        return ("<", c[0][x])
    return interp_time([(p[x], p[2]) for p in c], level)


def fmt(v, x):
    if v is None:
        return "not reached"
    if isinstance(v, tuple):
        return "< " + fmt(v[1], x)
    return "%.3g" % v if x == 0 else ("%.2f" % v if v < 100 else "%.0f" % v)


def number(v):
    """The value of reach() for a ratio: None unless the level was crossed."""
    return None if v is None or isinstance(v, tuple) else v


# A level is judged only if it is at least this many times the reference's
# own RMSE (its mean squared error is subtracted, but its estimate is noisy).
JUDGED = 3.0


def table(rows, key, title, lines):
    meshes = list(dict.fromkeys(r["mesh"] for r in rows))
    for mesh in meshes:
        mr = [r for r in rows if r["mesh"] == mesh]
        configs = list(dict.fromkeys((r["code"], r["config"]) for r in mr))
        in_table = {c[0] for c in RPK_CONFIGS if c[4]}
        configs = [c for c in configs if c[0] == "HemiRad" or c[1] in in_table]
        r0 = mr[0]
        lines += ["### %s, %s (%d triangles; reference %d rays per patch, its own RMSE %.2f%%)" % (
            mesh, title, r0["patches"], r0["reference_rays_per_patch"], 100 * r0["reference_" + key]), "",
                  "| code | configuration | rays to 5% | 2% | 1% | seconds to 5% | 2% | 1% | "
                  "RMSE at the largest budget (rays, seeds) |", "|---|---|---|---|---|---|---|---|---|"]
        best = {}
        judged = [lv for lv in TARGETS if lv >= JUDGED * r0["reference_" + key]]
        for code, config in configs:
            c = curve([r for r in mr if r["code"] == code and r["config"] == config], key)
            cells = [fmt(reach(c, lv, x), x) if lv in judged else "not judged" for x in (0, 1) for lv in TARGETS]
            lines.append("| %s | %s | %s | %.2f%% (%.3g, %d) |" % (code, config, " | ".join(cells),
                                                                  100 * c[-1][2], c[-1][0], c[-1][3]))
            for lv in judged:
                for x in (0, 1):
                    v = number(reach(c, lv, x))
                    if v is not None and ((code, lv, x) not in best or v < best[(code, lv, x)][0]):
                        best[(code, lv, x)] = (v, config)
        lines.append("")
        for lv in TARGETS:
            if lv not in judged:
                lines.append("- %g%%: not judged (below %g x the reference's own %.2f%%)."
                             % (100 * lv, JUDGED, 100 * r0["reference_" + key]))
                continue
            parts = []
            for x, what in ((0, "rays"), (1, "time")):
                h, p = best.get(("HemiRad", lv, x)), best.get(("RenderPark", lv, x))
                if h and p:
                    parts.append("%.2fx HemiRad's %s (RenderPark %s, HemiRad %s)" % (p[0] / h[0], what, p[1], h[1]))
                else:
                    parts.append("%s: not reached by %s" % (what, " nor ".join(
                        n for n, b in (("HemiRad", h), ("RenderPark", p)) if not b)))
            lines.append("- to %g%%: RenderPark's best configuration needs %s." % (100 * lv, "; ".join(parts)))
        lines.append("")


def curves_table(rows, lines):
    for key, what in (("rmse", "all non-emitting patches"), ("rmse_exposed", "exposed patches")):
        lines += ["### The curves, %s: RMSE %% of the seed-mean MSE, [the seeds' smallest-largest], both "
                  "less the reference's own; mean seconds" % what, ""]
        for mesh in dict.fromkeys(r["mesh"] for r in rows):
            mr = [r for r in rows if r["mesh"] == mesh]
            budgets = sorted({r["budget"] for r in mr})
            lines += ["%s:" % mesh, "", "| code | configuration | " + " | ".join("%.3g" % b for b in budgets)
                      + " |", "|---|---|" + "---|" * len(budgets)]
            for code, config in dict.fromkeys((r["code"], r["config"]) for r in mr):
                cells = []
                for b in budgets:
                    br = [r for r in mr if r["code"] == code and r["config"] == config and r["budget"] == b]
                    if not br:
                        cells.append("")
                        continue
                    c = curve(br, key)[0]
                    seed = sorted(math.sqrt(max(r[key] ** 2 - r["reference_" + key] ** 2, 0)) for r in br)
                    cells.append("%.2f [%.2f-%.2f] %.3g s" % (100 * c[2], 100 * seed[0], 100 * seed[-1], c[1]))
                lines.append("| %s | %s | %s |" % (code, config, " | ".join(cells)))
            lines.append("")


def reference_notes(rows, out, lines):
    """Where the reference's own error and the hidden floor's lie, from the
    cached reference and the mesh (when OUT still holds them)."""
    for mesh in dict.fromkeys(r["mesh"] for r in rows):
        r0 = next(r for r in rows if r["mesh"] == mesh)
        cache = os.path.join(out, "cache")
        obj = os.path.join(out, "renderpark_meshes", mesh + ".obj")
        name = "%s_ref_%d_" % (mesh, r0["reference_rays_per_patch"])
        found = [f for f in os.listdir(cache) if f.startswith(name)] if os.path.isdir(cache) else []
        if not found or not os.path.isfile(obj):
            continue
        data = np.loadtxt(os.path.join(cache, sorted(found)[-1]), delimiter=",", skiprows=2)
        data = data[np.argsort(data[:, 0])]
        area, lum, se = data[:, 1], data[:, 2:5].mean(1), data[:, 5:8].mean(1)
        hidden, floor = hidden_floor(obj)
        lit = lum > 0  # (the light's patches have no error)
        e2 = np.where(lit, area * (se / np.where(lit, lum, 1)) ** 2, 0)
        level = lum[hidden & lit] / np.median(lum[floor & ~hidden])
        lines.append("- %s: the %d floor triangles partly under the blocks (%d more wholly under them are "
                     "unlit) carry %.0f%% of the reference's own squared error (its RMSE %.2f%% over all, "
                     "%.2f%% exposed); their radiosity goes down to %.1e of the exposed floor's median (a "
                     "sliver in the light), so a Monte Carlo estimate of the dimmest is 0 in most runs and "
                     "huge in the rest: the all-patch RMSE has a heavy tail there (see the seed ranges)." % (
                         mesh, np.sum(hidden & lit), np.sum(hidden & ~lit), 100 * e2[hidden].sum() / e2.sum(),
                         100 * r0["reference_rmse"], 100 * r0["reference_rmse_exposed"], level.min()))


def notes(rows, lines):
    lines += ["### Checks", ""]
    for mesh in dict.fromkeys(r["mesh"] for r in rows):
        mr = [r for r in rows if r["mesh"] == mesh]
        rp = [r for r in mr if r["code"] == "RenderPark" and r["ray_units"]]
        per = sorted(r["rays"] / r["ray_units"] for r in rp)
        lines.append("- %s: rpk traced %.0f-%.0f rays per -srr-ray-units (10 iterations; %d runs)."
                     % (mesh, per[0], per[-1], len(per)))
        top = max(r["budget"] for r in mr if r["code"] == "RenderPark")
        rates = ["%s %s %.2f" % (c, g, np.sum([r["rays"] for r in x]) / np.sum([r["seconds"] for r in x]) / 1e6)
                 for c, g in dict.fromkeys((r["code"], r["config"]) for r in mr)
                 for x in [[r for r in mr if r["code"] == c and r["config"] == g and r["budget"] == top]] if x]
        lines.append("- %s, million rays a second on one core at %.3g rays: %s." % (mesh, top, ", ".join(rates)))
        ratios = [r["power_ratio"] for r in mr if r["code"] == "RenderPark" and r["budget"] == top
                  and "control variate" not in r["config"]]
        hemi = [r["power_ratio"] for r in mr if r["code"] == "HemiRad" and r["budget"] == top]
        if ratios and hemi:
            lines.append("- %s, units: rpk's radiance x pi gives %.4f-%.4f of the reference's power on the exposed "
                         "patches at %.3g rays (HemiRad %.4f-%.4f): the conversion holds; the shortfall of a few "
                         "0.1%% is rpk's own, its 10 iterations stopping short of the last bounces (at equal "
                         "rays, -iterations 30 gave 1.0001 on the small mesh in a scratch run)."
                         % (mesh, min(ratios), max(ratios), top, min(hemi), max(hemi)))
        hb = [r["backface_fraction"] for r in mr if r["code"] == "HemiRad"]
        if hb:
            lines.append("- %s: HemiRad absorbs %.3f%% of the emitted power on back faces (mean over its runs); "
                         "rpk lets those rays through." % (mesh, 100 * np.mean(hb)))
        for code, config in dict.fromkeys((r["code"], r["config"]) for r in mr):
            cr = [r for r in mr if r["code"] == code and r["config"] == config]
            top = max(r["budget"] for r in cr)
            tr = [r for r in cr if r["budget"] == top]
            pr = np.array([r["power_ratio"] for r in tr])
            lines.append("- %s, %s %s at %.3g rays (%d seeds): exposed power / reference's %.4f "
                         "(seed spread %.4f); mean signed error %+.2f%% over all judged patches, %+.1f%% on "
                         "the partly hidden floor; the floor wholly under the blocks (unlit in the reference) at "
                         "%.1f%% of the exposed floor's radiosity; RMSE as measured %.2f%%, exposed %.2f%%." % (
                             mesh, code, config, np.mean([r["rays"] for r in tr]), len(tr), pr.mean(),
                             pr.std(), 100 * np.mean([r["bias"] for r in tr]),
                             100 * np.mean([r["bias_hidden"] for r in tr]),
                             100 * np.mean([r["unlit_level"] for r in tr]),
                             100 * math.sqrt(np.mean([r["rmse"] ** 2 for r in tr])),
                             100 * math.sqrt(np.mean([r["rmse_exposed"] ** 2 for r in tr]))))
        # What a variant changes at equal rays: the ratio of the seed-mean
        # squared errors (= the ratio of rays to equal error for unbiased
        # estimators), exposed patches, per budget both ran.
        for a, b in (("bidirectional, drand48 lines", "bidirectional"), ("unidirectional", "bidirectional")):
            ra = [r for r in mr if r["code"] == "RenderPark" and r["config"] == a]
            rb = [r for r in mr if r["code"] == "RenderPark" and r["config"] == b]
            cells = []
            for budget in sorted({r["budget"] for r in ra} & {r["budget"] for r in rb}):
                ms = [np.mean([r["rmse_exposed"] ** 2 for r in x if r["budget"] == budget]) - r0 ** 2
                      for x, r0 in ((ra, ra[0]["reference_rmse_exposed"]), (rb, rb[0]["reference_rmse_exposed"]))]
                cells.append("%.2f at %.3g" % (ms[0] / ms[1], budget))
            if cells:
                lines.append("- %s, exposed MSE of rpk %s / %s at equal budgets: %s." % (mesh, a, b, ", ".join(cells)))
    lines.append("")


def report(rows, out):
    hemirad_configs = list(dict.fromkeys((r["config"], r["args"]) for r in rows if r["code"] == "HemiRad"))
    lines = ["# RenderPark (rpkCpp) against HemiRad: the Cornell box, one core each", "",
             "Generated by `bench/renderpark.py` on %s (%d cores, shared). Both codes single-threaded "
             "(HemiRad `--threads 1`, both under `taskset -c 0`), run one after the other. Time: HemiRad's "
             "SolveSeconds, rpk's PEER_WALL_SECONDS (both without file reading). Rays: HemiRad's transport "
             "+ subdivision rays, rpk's traced local lines." % (datetime.date.today(), os.cpu_count()),
             "",
             "HemiRad configurations (after `--threads 1 --threshold 1e-5 --rays N --seed S`): " +
             ", ".join("%s = `%s`" % (n, a) for n, a in hemirad_configs) + ". RenderPark: `"
             + " ".join(RPK_BASE) + " -srr-ray-units U` with `-srr-bidirectional yes|no`; "
             "'drand48 lines' = RPK_SJ_PRNG=1 (pseudo-random local lines instead of Niederreiter); "
             "seeds by RPK_SEED.", "",
             "Error: area-weighted relative RMSE of the luminance over the non-emitting patches the "
             "reference lights (strategies.metrics), against `hemirad_reference`; the reference's own "
             "mean squared error is subtracted from each seed-mean MSE before reading rays and seconds "
             "to 5/2/1% off the log-log curve between the budgets around the level. 'exposed' leaves out "
             "the floor triangles partly or wholly under the blocks, where rpk's pass-through back faces "
             "give it a different answer (see Checks).", ""]
    full = {m[0]: m[4] for m in MESHES}
    if any(r["reference_rays_per_patch"] < full.get(r["mesh"], 0) for r in rows):
        lines += ["**A reference with fewer rays than the full run's** (--quick uses a small one unless a "
                  "larger one is cached): read the figures as a smoke test.", ""]
    lines += ["Reading: on these meshes the floor runs on under the two blocks, and the all-patch error is "
              "dominated by the floor triangles partly under them: dim slivers whose relative error is "
              "heavy-tailed for any Monte Carlo estimate (and for the reference), and where rpk's "
              "pass-through back faces give it a different answer (bidirectional: a bias of tens of "
              "percent). The exposed tables compare the two estimators like for like. Levels under %g x "
              "the reference's own RMSE are not judged. RPK_SEED barely moves rpk's results (its lines are "
              "Niederreiter points; the seed moves only offsets and roundings): its seeds are close to one "
              "sample, their spread is no error bar." % JUDGED, ""]
    table(rows, "rmse", "all non-emitting patches", lines)
    table(rows, "rmse_exposed", "exposed patches (floor under the blocks left out)", lines)
    curves_table(rows, lines)
    notes(rows, lines)
    lines.pop()
    reference_notes(rows, out, lines)
    lines.append("")
    cv = [r for r in rows if r["config"].endswith("control variate")]
    if cv:
        lines += ["RenderPark with `-srr-control-variate yes` (one seed, not in the tables): " + "; ".join(
            "%s %.3g rays: RMSE %.0f%%, exposed %.1f%%, exposed power %.3f x the reference's, the floor "
            "wholly under the blocks at %.0f%% of the exposed floor's radiosity" % (
                r["mesh"], r["rays"], 100 * r["rmse"], 100 * r["rmse_exposed"], r["power_ratio"],
                100 * r["unlit_level"]) for r in cv) +
                  ". Biased: the error does not fall with the rays. A constant control variate is exact "
                  "only where every patch's form factors sum to 1; this box is open at the front and its "
                  "floor runs on under the blocks.", ""]
    with open(os.path.join(out, "renderpark.md"), "w") as f:
        f.write("\n".join(lines))


def read_rows(path):
    rows = []
    with open(path) as f:
        for r in csv.DictReader(f):
            for k, v in r.items():
                if k not in ("code", "config", "mesh", "args") and v != "":
                    r[k] = float(v)
            for k in ("budget", "seed", "rays", "patches", "reference_rays_per_patch"):
                r[k] = int(r[k])
            rows.append(r)
    return rows


def main():
    global MESH_TOOL
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rpk", default=os.environ.get("HEMIRAD_RPK"),
                    help="the patched rpk binary (default: $HEMIRAD_RPK)")
    ap.add_argument("--hemirad", action="append", metavar="NAME='ARGS'",
                    help="a HemiRad configuration: a name and command-line arguments, passed verbatim "
                         "(repeatable; default baseline='--strategy Uniform')")
    ap.add_argument("--out", help="output folder (default bench/results; --quick: build/bench-quick)")
    ap.add_argument("--quick", action="store_true", help="small mesh, two budgets, one seed")
    ap.add_argument("--meshes", help="comma-separated subset of " + ",".join(m[0] for m in MESHES))
    ap.add_argument("--cpu", type=int, default=0, help="taskset core for every run (-1: no pinning)")
    ap.add_argument("--mesh-tool", help="make_cornell_mgf.py (default $HEMIRAD_MGF_TOOL or " + MESH_TOOL + ")")
    ap.add_argument("--report-only", action="store_true", help="renderpark.md again from OUT/renderpark.csv")
    args = ap.parse_args()
    MESH_TOOL = args.mesh_tool or MESH_TOOL
    hemirad_configs = []
    for spec in args.hemirad or ["baseline=--strategy Uniform"]:
        name, sep, a = spec.partition("=")
        if not sep or not name:
            die("--hemirad wants NAME='ARGS', got %r" % spec)
        hemirad_configs.append((name, a))
    if args.out is None:
        args.out = os.path.normpath(os.path.join(HERE, "..", "build", "bench-quick") if args.quick
                                    else os.path.join(HERE, "results"))
    os.makedirs(args.out, exist_ok=True)
    if args.report_only:
        report(read_rows(os.path.join(args.out, "renderpark.csv")), args.out)
        return 0
    if not args.rpk or not (os.path.isfile(args.rpk) and os.access(args.rpk, os.X_OK)):
        die("RenderPark binary %s: build it as this script's docstring says, then pass --rpk PATH or set "
            "HEMIRAD_RPK" % ("not given" if not args.rpk else "not found at " + args.rpk))
    meshes = MESHES[:1] if args.quick else MESHES
    if args.meshes:
        meshes = [m for m in MESHES if m[0] in args.meshes.split(",")]
    start = time.time()
    rows = []
    for m in meshes:
        budgets = QUICK_BUDGETS if args.quick else m[3]
        rows += measure_mesh(args, os.path.abspath(args.rpk), budgets, QUICK_SEEDS if args.quick else SEEDS, m,
                             hemirad_configs)
        write_rows(os.path.join(args.out, "renderpark.csv"), rows)
    report(rows, args.out)
    print("wrote %s and %s (%.0f s)" % (os.path.join(args.out, "renderpark.csv"),
                                         os.path.join(args.out, "renderpark.md"), time.time() - start))
    return 0


if __name__ == "__main__":
    sys.exit(main())
