"""Every file the command line writes is written whole or not at all
(hemirad.atomic): a failed write is one line naming the path and the cause,
exit status 2, the previous file intact and no temporary file left.

Runs as root, which ignores permission bits: the unwritable targets are a
path under a regular file and a path in /proc; the full device is a node
like /dev/full's (which must stay a device); a write into a directory that
fails part way is cut by a file-size limit (RLIMIT_FSIZE) on the process
and, where root may mount one, by a full 64 KiB tmpfs. Then a SIGKILL while
the result is being written, and two processes writing the same -o at once:
the target is always the old file or a complete new one, read back by
vtkXMLUnstructuredGridReader with its cell count. Formats: -o writes what its
extension names (.vtu, .vtp, .pvtu), --plot .png, .pdf or .svg, --render .png;
another extension is exit 2 before the solve, naming those accepted.
"""
import glob
import os
import shutil
import signal
import stat
import subprocess
import tempfile
import time

from testing import check, finish, xvfb_run
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkIOXML import (vtkXMLPolyDataReader, vtkXMLPUnstructuredGridReader,
                                 vtkXMLUnstructuredGridReader)

PVPYTHON = shutil.which("pvpython")
XVFB = shutil.which("xvfb-run")
work = tempfile.mkdtemp(prefix="hemirad-writes-")
QUICK = ["--rays", "20000", "--threshold", "0", "--no-render"]


def cells(resolution):
    """Cells of the Cornell box at `resolution` (19 faces of resolution^2 patches)."""
    return 19 * resolution * resolution


def cli(*args, limit=None, xvfb=False, cwd=work):
    """(status, stdout, stderr) of pvpython -m hemirad; limit: RLIMIT_FSIZE
    in bytes, set inside the process after start-up (MPI's start-up needs
    large files)."""
    code = "from hemirad.__main__ import main; import sys; sys.exit(main(sys.argv[1:]))"
    if limit:
        code = ("import resource, signal; signal.signal(signal.SIGXFSZ, signal.SIG_IGN); "
                "resource.setrlimit(resource.RLIMIT_FSIZE, (%d, %d)); " % (limit, limit) + code)
    cmd = (xvfb_run(XVFB) if xvfb else []) + [PVPYTHON, "-c", code]
    p = subprocess.run(cmd + [str(a) for a in args], cwd=cwd, capture_output=True, text=True,
                       timeout=300)
    return p.returncode, p.stdout, p.stderr


def read_cells(path):
    """Cells of a .vtu read back, or None when the reader fails."""
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    failed = []
    r.AddObserver(vtkCommand.ErrorEvent, lambda *a: failed.append(1))
    r.GetExecutive().AddObserver(vtkCommand.ErrorEvent, lambda *a: failed.append(1))
    r.Update()
    return None if failed else r.GetOutput().GetNumberOfCells()


def temporaries(directory=work):
    return glob.glob(os.path.join(directory, ".*.tmp"))


def one_error(err, *needles):
    """stderr holds exactly one line, 'error: ...' with every needle."""
    lines = [line for line in err.splitlines() if line.strip()]
    return (len(lines) == 1 and lines[0].startswith("error: ") and
            all(n in lines[0] for n in needles))


def old_result(name, resolution=2):
    path = os.path.join(work, name)
    code, _, err = cli("--resolution", resolution, "-o", path, *QUICK)
    check(code == 0 and read_cells(path) == cells(resolution),
          "the previous %s: %d cells (%s)" % (name, cells(resolution), err.strip()[-200:]))
    return path


# --- Targets that cannot be written: one line, exit 2, nothing left behind. ---
with open(os.path.join(work, "afile"), "w") as f:
    f.write("a regular file\n")
# A full device of our own (the node of /dev/full, char 1, 7): vtkPNGWriter
# deletes its file when it runs out of space, and as root that file was
# /dev/full itself (--render /dev/full did so before hemirad.atomic).
# /dev/full where mknod is not allowed.
FULL = os.path.join(work, "full")
try:
    os.mknod(FULL, 0o666 | stat.S_IFCHR, os.makedev(1, 7))
except OSError:
    FULL = "/dev/full"
FLAGS = (("-o", ".vtu"), ("--prepare", ".vtp"), ("--glyphs", ".vtu"), ("--plot", ".png"))
TARGETS = (("adir{}", "is a directory"), ("afile/x{}", "'afile' is not a directory"),
           ("/proc/hemirad-test{}", "no such file or directory"),
           ("/proc/hemirad-test/x{}", "no such file or directory"))
for ext in (".vtu", ".vtp", ".png"):
    os.mkdir(os.path.join(work, "adir" + ext))
for flag, ext in FLAGS:
    targets = [(t.format(ext), cause) for t, cause in TARGETS]
    if flag in ("-o", "--plot"):  # the others must end with .vtp / .vtu
        targets.append((FULL, "no space left on device"))
    for name, cause in targets:
        args = ["--resolution", 2, *QUICK, "--strategy", "VisibleSurface"]
        args += ["-o", name] if flag == "-o" else ["-o", "ok.vtu", flag, name]
        code, out, err = cli(*args)
        check(code == 2 and one_error(err, "cannot write '%s'" % name, cause) and
              "Traceback" not in err and "wrote %s\n" % name not in out,
              "%s %s: exit 2 and one line naming it and '%s' (%d, %s)"
              % (flag, name, cause, code, err.strip()[-300:]))
check(all(not os.listdir(os.path.join(work, "adir" + ext)) for ext in (".vtu", ".vtp", ".png")),
      "the directory targets are left as they were")
check(stat.S_ISCHR(os.stat(FULL).st_mode), "%s is still a device, not replaced" % FULL)
check(not temporaries() and not glob.glob(os.path.join(tempfile.gettempdir(), ".full.*.tmp")),
      "no temporary file left (%s)" % temporaries())
if XVFB:
    for target, cause in (("adir.png", "is a directory"), (FULL, "no space left on device")):
        code, out, err = cli("--resolution", 2, "--rays", 20000, "--threshold", 0, "-o", "ok.vtu",
                             "--render", target, xvfb=True)
        check(code == 2 and one_error(err, "cannot write '%s'" % target, cause),
              "--render %s: exit 2, one line (%s)" % (target, err.strip()[-300:]))
code, out, err = cli("--resolution", 2, *QUICK, "-o", "afile/x.pvtu")
check(code == 2 and one_error(err, "cannot write 'afile/x_0.vtu'", "'afile' is not a directory"),
      ".pvtu under a file: exit 2, one line naming its piece (%s)" % err.strip()[-300:])

# --- A write that fails part way (a full disk): the old file stays. ---
for name, limit in (("full.vtu", 65536), ("full.vtp", 65536)):
    path = os.path.join(work, name)
    if name.endswith(".vtu"):
        old_result(name)
        before = read_cells(path)
        code, out, err = cli("--resolution", 16, *QUICK, "-o", path, limit=limit)
    else:
        with open(path, "w") as f:
            f.write("the previous file\n")
        code, out, err = cli("--resolution", 16, *QUICK, "--prepare", path, limit=limit)
    check(code == 2 and one_error(err, "cannot write '%s'" % path, "file too large"),
          "%s over the file-size limit: exit 2, one line (%s)" % (name, err.strip()[-300:]))
    if name.endswith(".vtu"):
        check(read_cells(path) == before, "%s: the previous file is intact" % name)
    else:
        check(open(path).read() == "the previous file\n", "%s: the previous file is intact" % name)
    check(not temporaries(), "%s: no temporary file left" % name)
# A full file system: a 64 KiB tmpfs, where this machine lets root mount one.
small = os.path.join(work, "small")
os.mkdir(small)
if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", small],
                  capture_output=True).returncode == 0:
    try:
        path = os.path.join(small, "x.vtu")
        old_result(os.path.join("small", "x.vtu"))
        code, out, err = cli("--resolution", 16, *QUICK, "-o", path)
        check(code == 2 and one_error(err, "cannot write '%s'" % path, "no space left on device")
              and read_cells(path) == cells(2) and not temporaries(small),
              "a full file system: exit 2, one line, the previous file intact, no temporary file "
              "(%s)" % err.strip()[-300:])
    finally:
        subprocess.run(["umount", small])
else:
    print("skipped: a full tmpfs (mounting is not allowed here)")
pieces = os.path.join(work, "pieces.pvtu")
code, out, err = cli("--resolution", 16, *QUICK, "-o", pieces, limit=65536)
check(code == 2 and one_error(err, "cannot write '%s'" % os.path.join(work, "pieces_0.vtu"),
                              "file too large") and not os.path.exists(pieces),
      ".pvtu over the file-size limit: exit 2, one line, no .pvtu (%s)" % err.strip()[-300:])
check(not temporaries(), ".pvtu: no temporary file left")
code, out, err = cli("--resolution", 4, *QUICK, "-o", pieces)
reader = vtkXMLPUnstructuredGridReader()
reader.SetFileName(pieces)
reader.Update()
check(code == 0 and read_cells(os.path.join(work, "pieces_0.vtu")) == cells(4) and
      reader.GetOutput().GetNumberOfCells() == cells(4) and
      reader.GetOutput().GetCellData().GetArray("Radiosity") is not None,
      "a serial .pvtu and its piece read back complete, with Radiosity (%s)" % err.strip()[-200:])


# --- Formats: the one the extension names, or exit 2 before the solve. ---
# -o wrote VTU XML whatever its name (x.vtp, x.vtk and x could not be read
# back as what they said), --plot and --render a PNG (p.jpg).
def starts(path, *heads):
    if not os.path.isfile(path):
        return False
    with open(path, "rb") as f:
        head = f.read(4096)
    return all(h in head for h in heads)


vtp_out = os.path.join(work, "fmt.vtp")
code, out, err = cli("--resolution", 2, *QUICK, "-o", vtp_out)
poly = vtkXMLPolyDataReader()
poly.SetFileName(vtp_out)
poly.Update()
check(code == 0 and starts(vtp_out, b'<VTKFile type="PolyData"') and
      poly.GetOutput().GetNumberOfCells() == cells(2) and
      poly.GetOutput().GetCellData().GetArray("Radiosity") is not None,
      "-o x.vtp writes polydata XML that reads back, with Radiosity (%s)" % err.strip()[-200:])
code, out, err = cli("--resolution", 2, *QUICK, "-o", os.path.join(work, "fmt.vtu"))
check(code == 0 and starts(os.path.join(work, "fmt.vtu"), b'<VTKFile type="UnstructuredGrid"'),
      "-o x.vtu writes an unstructured grid")
for name in ("fmt.vtk", "fmt", "fmt.vtu.bak"):
    code, out, err = cli("--resolution", 2, *QUICK, "-o", os.path.join(work, name))
    check(code == 2 and err.strip().splitlines()[-1] == "hemirad: error: -o is '%s'; it must be "
          "a .vtu, .vtp or .pvtu file" % os.path.join(work, name) and
          not os.path.exists(os.path.join(work, name)) and "patches" not in out,
          "-o %s: exit 2 before the solve, naming the accepted extensions (%s)"
          % (name, err.strip()[-200:]))
code, out, err = cli("--resolution", 2, *QUICK, "-o", "/dev/null")
check(code == 0 and "wrote /dev/null" in out, "-o /dev/null (a device): written into, as a .vtu")
for ext, heads in ((".png", [b"\x89PNG"]), (".pdf", [b"%PDF"]), (".svg", [b"<svg"]),
                   (".PDF", [b"%PDF"])):
    plot = os.path.join(work, "plot" + ext)
    code, out, err = cli("--resolution", 2, *QUICK, "-o", os.path.join(work, "p.vtu"),
                         "--plot", plot)
    check(code == 0 and starts(plot, *heads),
          "--plot plot%s writes that format (%s)" % (ext, err.strip()[-200:]))
for flag, name, accepted in (("--plot", "plot.jpg", ".png, .pdf or .svg"),
                             ("--plot", "plot", ".png, .pdf or .svg"),
                             ("--render", "render.jpg", ".png")):
    target, result = os.path.join(work, name), os.path.join(work, "not_solved.vtu")
    code, out, err = cli("--resolution", 2, *QUICK, "-o", result, flag, target)
    check(code == 2 and err.strip().splitlines()[-1] == "hemirad: error: %s is '%s'; it must be "
          "a %s file" % (flag, target, accepted) and not os.path.exists(target) and
          not os.path.exists(result),
          "%s %s: exit 2 before the solve, naming %s (%s)" % (flag, name, accepted,
                                                            err.strip()[-200:]))
check(not temporaries(), "formats: no temporary file left")

# --- SIGKILL while the result is being written. ---
def kill_while_writing(path, resolution):
    """Starts a solve of the box at `resolution` writing `path`, kills it
    (SIGKILL) as soon as its temporary file appears; returns whether it was
    seen before the process ended."""
    p = subprocess.Popen([PVPYTHON, "-m", "hemirad", "--resolution", str(resolution), "--rays",
                          "100000", "--threshold", "0", "--no-render", "-o", path], cwd=work,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    pattern = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".*.tmp")
    seen = False
    while p.poll() is None and not seen:
        seen = bool(glob.glob(pattern))
        if not seen:
            time.sleep(0.001)
    p.send_signal(signal.SIGKILL)
    p.wait(timeout=60)
    return seen


killed = os.path.join(work, "killed.vtu")
old_result("killed.vtu")
seen = kill_while_writing(killed, 96)
after = read_cells(killed)
check(seen, "the temporary file of the write appeared before the process ended")
check(after in (cells(2), cells(96)),
      "killed while writing: the target is the old file or the complete new one (%s cells)" % after)
check(after == cells(2), "killed as the temporary file appeared: the old file is there, intact")
for t in temporaries():
    os.remove(t)  # what a SIGKILL leaves: the temporary file, never a broken target

# --- Two processes writing the same -o at once, three times. ---
shared = os.path.join(work, "shared.vtu")
old_result("shared.vtu")
for attempt in range(3):
    procs = [subprocess.Popen([PVPYTHON, "-m", "hemirad", "--resolution", str(r), "--rays",
                               "50000", "--threshold", "0", "--no-render", "-o", shared],
                              cwd=work, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for r in (24, 32)]
    codes = [p.wait(timeout=300) for p in procs]
    got = read_cells(shared)
    check(codes == [0, 0] and got in (cells(24), cells(32)),
          "two writers at once (%d): both exit 0, the file is one complete result (%s cells)"
          % (attempt + 1, got))
check(not temporaries(), "two writers: no temporary file left")

# --- Permissions: a new file gets the umask's, a replaced one keeps its own. ---
os.chmod(shared, 0o640)
code, _, _ = cli("--resolution", 2, *QUICK, "-o", shared)
check(code == 0 and stat.S_IMODE(os.stat(shared).st_mode) == 0o640,
      "a replaced file keeps its permissions (%o)" % stat.S_IMODE(os.stat(shared).st_mode))
umask = os.umask(0)
os.umask(umask)
fresh = os.path.join(work, "fresh.vtu")
cli("--resolution", 2, *QUICK, "-o", fresh)
check(stat.S_IMODE(os.stat(fresh).st_mode) == 0o666 & ~umask,
      "a new file has 0666 less the umask (%o), not mkstemp's 0600"
      % stat.S_IMODE(os.stat(fresh).st_mode))
shutil.rmtree(work)
finish()
