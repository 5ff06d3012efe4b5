"""Files written whole or not at all: every file HemiRad writes goes through
write_atomically.

The file is written to a temporary file in the target's own directory
(``.<name>.<random>.tmp``), checked (the writer's report, then that the
file exists and is not empty) and renamed over the target (os.replace, atomic
within one file system). A reader of the target therefore sees the previous
file or the complete new one, never a part: whatever fails, the process is
interrupted (SIGINT) or two processes write the same path at once (the last
rename wins). On any failure the temporary file is removed and PipelineError
says "cannot write '<path>': <cause>"; the previous file is untouched. Only a
SIGKILL (or a power cut) between the write and the rename leaves the
temporary file behind, never a broken target.

A target that exists and is not a regular file (``/dev/null``, ``/dev/full``,
a FIFO) cannot be replaced: the file is written to a temporary file
elsewhere and then copied into it, so that its errors are seen too.

VTK writers report failures by their error code and ErrorEvent, not by an
exception (Write() returns 1 either way): check_vtk_writer turns them into
PipelineError; run_vtk_writer runs a writer into memory and writes its
bytes with Python (see there why). The bottom of the package with
:mod:`hemirad.errors`: it imports no other hemirad module.
"""
import os
import shutil
import stat
import tempfile

from .errors import PipelineError, collect, strip_vtk_prefix

#: vtkErrorCode values below this one are errno values (what VTK's writers
#: store when the system refused to open or write the file).
_FIRST_VTK_ERROR_CODE = 20000


def write_atomically(path, write):
    """Writes the file `path` by calling write(temporary_path), which writes
    the whole file there (raising PipelineError or OSError on failure), then
    checks it and renames it into place. Raises PipelineError naming `path`
    and the cause; the previous file (if any) is left intact and no
    temporary file remains."""
    target = prepare_target(path)
    if os.path.exists(target) and not stat.S_ISREG(os.stat(target).st_mode):
        return _write_into_special_file(path, target, write)
    temporary = temporary_beside(path, target)
    try:
        _run(path, write, temporary)
        install(path, temporary, target)
    except BaseException:  # also KeyboardInterrupt: no temporary file is left
        remove_quietly(temporary)
        raise


def temporary_beside(path, target):
    """A new, empty temporary file in the directory of `target`
    (prepare_target's answer for `path`)."""
    return _temporary_file(path, os.path.dirname(target), os.path.basename(target))


def prepare_target(path):
    """The file to replace for `path` (through a symbolic link, the file it
    names), its directory made; PipelineError for a directory or a
    directory that cannot be made."""
    target = os.path.realpath(path)
    if os.path.isdir(target):
        raise PipelineError("cannot write '%s': is a directory" % path)
    directory = os.path.dirname(target)
    try:
        os.makedirs(directory, exist_ok=True)
    except FileExistsError:  # a file where the directory should be
        raise PipelineError("cannot write '%s': '%s' is not a directory"
                            % (path, os.path.dirname(path) or directory)) from None
    except OSError as e:
        raise PipelineError(error_message(path, e)) from None
    return target


def install(path, temporary, target):
    """Checks the written `temporary` (it exists and is not empty), gives it
    the target's permissions and renames it over `target`."""
    try:
        size = os.path.getsize(temporary)
        with open(temporary, "rb") as f:
            os.fsync(f.fileno())  # on disk before the rename makes it the file
    except OSError as e:
        raise PipelineError(error_message(path, e)) from None
    if size == 0:
        raise PipelineError("cannot write '%s': nothing was written" % path)
    try:
        os.chmod(temporary, _mode_for(target))
        os.replace(temporary, target)
    except OSError as e:
        raise PipelineError(error_message(path, e)) from None


def run_vtk_writer(writer, path, shown=None):
    """Runs the VTK writer `writer` (an XML or image writer, its input set)
    into memory, then writes what it made to `path` with Python; raises
    PipelineError naming `shown` (default `path`) and the cause.

    In memory because ParaView 5.11's XML writers crash (a double free in
    vtkXMLUnstructuredDataWriter::DeletePositionArrays) when a write fails
    part way, as on a full disk, and vtkPNGWriter deletes the file it was
    writing when it runs out of space (as root, a target /dev/full itself);
    Python's write reports the error instead. The cost: the file's bytes in
    memory (inline binary is base64 text)."""
    shown = shown or path
    if hasattr(writer, "SetWriteToOutputString"):
        writer.SetWriteToOutputString(1)
        check_vtk_writer(writer, shown)
        contents = writer.GetOutputString()
    else:
        writer.SetWriteToMemory(1)
        check_vtk_writer(writer, shown)
        from vtkmodules.util.numpy_support import vtk_to_numpy
        contents = vtk_to_numpy(writer.GetResult()).tobytes()
    chunk = 1 << 24
    try:
        with open(path, "wb") as f:
            for start in range(0, len(contents), chunk):
                part = contents[start:start + chunk]
                f.write(part.encode("utf-8") if isinstance(part, str) else part)
    except OSError as e:
        raise PipelineError(error_message(shown, e)) from None


def check_vtk_writer(writer, shown):
    """writer.Write() with its errors as PipelineError naming `shown`, the
    cause taken from the writer's error code or messages. Its own and its
    executive's error events are observed, so VTK prints nothing."""
    errors = collect(writer, _error_event())
    failed = collect(writer.GetExecutive(), _error_event())  # "returned failure", with a dump
    writer.Write()  # returns 1 even when it failed: the error code says
    code = writer.GetErrorCode()
    if code or errors or failed:
        raise PipelineError("cannot write '%s': %s" % (shown, _cause(code, errors)))


def error_message(path, error):
    """The one-line message of an OSError met writing `path`."""
    return "cannot write '%s': %s" % (path, _lower_first(error.strerror or str(error)))


# --- The steps ------------------------------------------------------------

def _temporary_file(path, directory, name, where=None):
    """A new empty temporary file beside the target (or in `where`)."""
    try:
        fd, temporary = tempfile.mkstemp(prefix="." + name + ".", suffix=".tmp",
                                         dir=where or directory)
    except OSError as e:
        raise PipelineError(error_message(path, e)) from None
    os.close(fd)
    return temporary


def _run(path, write, temporary):
    try:
        write(temporary)
    except OSError as e:
        raise PipelineError(error_message(path, e)) from None


def _mode_for(target):
    """The permissions of the file being replaced, or those a new file gets
    (0666 less the umask; mkstemp's own are 0600)."""
    try:
        return stat.S_IMODE(os.stat(target).st_mode)
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def _write_into_special_file(path, target, write):
    """A device or FIFO: written to a temporary file in the system's
    temporary directory, then copied into it (no rename)."""
    temporary = _temporary_file(path, None, os.path.basename(target), tempfile.gettempdir())
    try:
        _run(path, write, temporary)
        with open(temporary, "rb") as src, open(target, "wb") as dst:
            shutil.copyfileobj(src, dst)
    except OSError as e:
        raise PipelineError(error_message(path, e)) from None
    finally:
        remove_quietly(temporary)


def remove_quietly(temporary):
    """Removes a temporary file if it is there."""
    try:
        os.remove(temporary)
    except OSError:
        pass


def _cause(code, errors):
    """What went wrong, from a VTK writer's error code and error messages."""
    if 0 < code < _FIRST_VTK_ERROR_CODE:
        return _lower_first(os.strerror(code))
    if errors:
        return strip_vtk_prefix(errors[-1])
    if not code:
        return "the writer failed"
    from vtkmodules.vtkCommonCore import vtkErrorCode
    return "VTK error %s" % vtkErrorCode.GetStringFromErrorCode(code)


def _lower_first(text):
    return text[:1].lower() + text[1:]


def _error_event():
    from vtkmodules.vtkCommonCore import vtkCommand
    return vtkCommand.ErrorEvent
