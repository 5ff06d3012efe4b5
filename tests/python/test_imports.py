"""The hemirad package's modules import each other without a cycle, and each
imports alone in a fresh interpreter.

The import graph is read from the source with ast: every import of a
hemirad module, at the top of a file or inside a function (a lazy import
hides a cycle from Python but not from this test).
"""
import ast
import os
import shutil
import subprocess

from testing import build_dir, check, finish, source_dir

PACKAGE = os.path.join(source_dir(), "python", "hemirad")
PVPYTHON = shutil.which("pvpython")
SCRIPTS = {"pvbatch_main"}  # runs the command line when imported: not imported here


def modules():
    return sorted(f[:-3] for f in os.listdir(PACKAGE) if f.endswith(".py"))


def imported(node, names):
    """The hemirad modules (of `names`) an Import / ImportFrom node imports."""
    if isinstance(node, ast.Import):
        parts = [a.name.split(".") for a in node.names]
        return {p[1] for p in parts if len(p) > 1 and p[0] == "hemirad"} & names
    if not isinstance(node, ast.ImportFrom):
        return set()
    if node.level == 0 and not (node.module or "").startswith("hemirad"):
        return set()
    if node.level > 1:
        return set()
    path = (node.module or "").split(".")
    if node.level == 0:
        path = path[1:]  # hemirad.x -> x
    if path and path[0]:
        return {path[0]} & names
    return {a.name for a in node.names} & names  # from . import x, y


def graph():
    """{module: set of the hemirad modules it imports}."""
    names = set(modules())
    edges = {}
    for name in names:
        with open(os.path.join(PACKAGE, name + ".py")) as f:
            tree = ast.parse(f.read(), name + ".py")
        edges[name] = set().union(*[imported(n, names) for n in ast.walk(tree)]) - {name}
    return edges


def cycle(edges):
    """One import cycle as a list of modules, or None."""
    state = {}

    def visit(node, path):
        state[node] = "open"
        for nxt in sorted(edges[node]):
            if state.get(nxt) == "open":
                return path[path.index(nxt):] + [nxt]
            if nxt not in state:
                found = visit(nxt, path + [nxt])
                if found:
                    return found
        state[node] = "done"
        return None

    for start in sorted(edges):
        if start not in state:
            found = visit(start, [start])
            if found:
                return found
    return None


edges = graph()
check(len(edges) >= 10 and {"options", "readers", "materials", "pipeline", "parallel", "render",
                            "api", "__main__"} <= set(edges),
      "the package's modules: %s" % sorted(edges))
for name in sorted(edges):
    print("  %s -> %s" % (name, ", ".join(sorted(edges[name])) or "-"))
found = cycle(edges)
check(found is None, "no import cycle%s" % ("" if found is None else ": " + " -> ".join(found)))
# The layers the issue asked for: readers apart from material files, the
# command line on top, pictures and options below the pipeline.
for low, high in (("readers", "materials"), ("render", "pipeline"), ("options", "pipeline"),
                  ("pipeline", "parallel"), ("pipeline", "__main__"), ("parallel", "__main__")):
    check(low in edges[high] and high not in edges[low], "%s uses %s, not the other way" % (high, low))
# The bottom: errors, and beside it the atomic writes and the mesh-file checks.
for low in ("errors", "atomic", "mesh_checks"):
    check(not edges[low] - {"errors"}, "%s imports no hemirad module but errors (%s)"
          % (low, sorted(edges[low])))
for low in ("options", "readers", "render"):
    check(not edges[low] - {"errors", "atomic", "mesh_checks"},
          "%s imports no hemirad module but errors, atomic, mesh_checks (%s)"
          % (low, sorted(edges[low])))

# Each module alone, in a fresh interpreter.
env = dict(os.environ, PYTHONPATH=os.path.join(build_dir(), "python"))
for name in sorted(set(edges) - SCRIPTS):
    p = subprocess.run([PVPYTHON, "-c", "import hemirad.%s" % name], env=env,
                       capture_output=True, text=True, timeout=120)
    check(p.returncode == 0, "import hemirad.%s alone (%s)" % (name, p.stderr.strip()[-300:]))
finish()
