"""Your own mesh with a material file: writes a small room as an .obj (one
usemtl material per surface) and a JSON material file, solves, writes a VTU.

    PYTHONPATH=build/python pvpython python/examples/user_mesh_with_materials.py --out out/

The same from the command line:
    ./run.sh out/room.obj --materials out/room.json -o out/room.vtu --render out/room.png
"""
import argparse
import json
import os

import hemirad
from hemirad import pipeline
from hemirad.options import OPTIONS

p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
p.add_argument("--rays", type=OPTIONS["rays"].word_type(), default=1000000,
               help="rays, also as 1e6, 1M or 500k (default 1M)")
p.add_argument("--n", type=int, default=6, help="patches per wall edge (default 6)")
p.add_argument("--out", default="out", help="output directory (default out)")
args = p.parse_args()
os.makedirs(args.out, exist_ok=True)


def quads(origin, u, v, n):
    """n x n quads of the parallelogram origin + s u + t v; normal u x v."""
    pts, faces = [], []
    for j in range(n + 1):
        for i in range(n + 1):
            pts.append([origin[k] + u[k] * i / n + v[k] * j / n for k in range(3)])
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            faces.append((a, a + 1, a + n + 2, a + n + 1))
    return pts, faces


# A unit room seen from inside (normals inward) and a lamp under the ceiling.
surfaces = [
    ("floor", quads((0, 0, 0), (1, 0, 0), (0, 1, 0), args.n)),
    ("ceiling", quads((0, 0, 1), (0, 1, 0), (1, 0, 0), args.n)),
    ("red_wall", quads((0, 0, 0), (0, 1, 0), (0, 0, 1), args.n)),
    ("green_wall", quads((1, 0, 0), (0, 0, 1), (0, 1, 0), args.n)),
    ("white_wall", quads((0, 0, 0), (0, 0, 1), (1, 0, 0), args.n)),
    ("white_wall", quads((0, 1, 0), (1, 0, 0), (0, 0, 1), args.n)),
    ("lamp", quads((0.4, 0.4, 0.99), (0, 0.2, 0), (0.2, 0, 0), 1)),
]
obj = os.path.join(args.out, "room.obj")
with open(obj, "w") as f:
    base = 1
    for name, (pts, faces) in surfaces:
        f.write("usemtl %s\n" % name)
        for q in pts:
            f.write("v %.6f %.6f %.6f\n" % tuple(q))
        for face in faces:
            f.write("f %s\n" % " ".join(str(base + k) for k in face))
        base += len(pts)

materials = {
    "*": {"reflectance": 0.7},                      # white walls, floor and ceiling
    "red_wall": {"reflectance": [0.63, 0.06, 0.04]},
    "green_wall": {"reflectance": [0.15, 0.48, 0.09]},
    "lamp": {"emission": [40.0, 32.0, 20.0], "reflectance": 0.0},   # W/m^2
}
mat = os.path.join(args.out, "room.json")
with open(mat, "w") as f:
    json.dump(materials, f, indent=2)
print("wrote %s and %s" % (obj, mat))

mesh = pipeline.read_surface(obj)  # SurfaceId + SurfaceNames from the usemtl statements
sol = hemirad.solve(mesh, strategy="Auto", rays=args.rays, seed=1, materials=mat)
vtu = os.path.join(args.out, "room.vtu")
pipeline.write_vtu(sol.output, vtu)
print("wrote " + vtu)
for w in sol.warnings:
    print("warning: " + w)
print(pipeline.summary(sol.output))
