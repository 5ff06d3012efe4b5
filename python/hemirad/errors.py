"""PipelineError, and VTK's error and warning events as Python messages.

The bottom of the package: it imports no other hemirad module.
"""
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING


class PipelineError(RuntimeError):
    """A problem with the user's input or options, reported without a traceback."""


class HemiRadWarning(UserWarning):
    """A warning of the solve (suspicious geometry, a budget that stopped it,
    a target not reached), issued by hemirad.solve through Python's
    warnings module; filter it with warnings.simplefilter(..., HemiRadWarning)."""


def collect(obj, event):
    """Observes error or warning events of a VTK object; returns the list
    their messages are appended to."""
    messages = []

    def on_event(caller, ev, calldata=None):
        messages.append(str(calldata).strip() if calldata is not None else ev)

    obj.AddObserver(event, calldata_type(VTK_STRING)(on_event))
    return messages


def strip_vtk_prefix(message):
    """The message itself, without the "ERROR: In file, line N\\nvtkClass
    (0x...): " that VTK puts before it."""
    lines = message.strip().splitlines()
    last = lines[-1] if lines else message
    return last.split("): ", 1)[1] if "): " in last else last
