"""Pictures of a result: PNG renderings of RadiosityColor (with hemisphere
glyphs) and the convergence plot.

The one tone map is the filter's: RadiosityColor (its Exposure, WhitePoint
and WhiteBalance) is drawn byte for byte, unlit, as the GUI shows it with
Map Scalars off.
"""
import numpy as np

from .atomic import run_vtk_writer, write_atomically
from .errors import PipelineError

COLORS = "RadiosityColor"


def render_png(polydata, path, size=(800, 800), camera=None, glyphs=None, cull_back=True,
               smooth=None):
    """Renders the filter's RadiosityColor to a PNG (needs a display: use xvfb-run).

    Flat (smooth False, or None without point data RadiosityColor): each
    cell's pixels are its RadiosityColor bytes exactly. Smooth (smooth True,
    or None with the point data of SmoothShading): the point RadiosityColor
    interpolated over each cell (Gouraud), so a pixel at a point is that
    point's bytes. Either way unlit (ambient 1, diffuse 0, no specular),
    direct scalars (Map Scalars off), no anti-aliasing, no tone mapping, sRGB
    bytes written as they are. Raises
    PipelineError when `polydata` has no RadiosityColor (it is the filter's
    output array; its Exposure, WhitePoint and WhiteBalance set the colours).

    camera: dict(position=, focal_point=, view_up=, view_angle=) or None for
    a camera that frames the whole surface from 30 degrees to the side and
    20 degrees above its +z view. glyphs: the Hemispheres port, drawn on top
    coloured by Density (blue = sparse, red = dense), or None. cull_back:
    draw each polygon only from its front (the side it emits and reflects
    on), so a closed room seen from outside shows its inside, cut away; off
    for two-sided scenes.
    """
    from vtkmodules.vtkRenderingCore import vtkRenderer
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (registers the OpenGL backend)

    check_display(path)
    if smooth is None:
        smooth = polydata.GetPointData().GetArray(COLORS) is not None
    ren = vtkRenderer()
    ren.AddActor(_color_actor(polydata, cull_back, smooth))
    if glyphs is not None and glyphs.GetNumberOfCells() > 0:
        ren.AddActor(_glyph_actor(glyphs))
    ren.SetBackground(0.0, 0.0, 0.0)
    ren.UseFXAAOff()  # and no render passes: no tone mapping pass either
    _place_camera(ren, camera)
    _write_png(ren, size, path)


def check_display(path):
    """Raises PipelineError when VTK's render window needs an X display and
    none can be opened: VTK's X window would print "bad X server connection"
    and abort the process (SIGABRT)."""
    from vtkmodules.vtkRenderingCore import vtkRenderWindow
    window = vtkRenderWindow()
    if not window.IsA("vtkXOpenGLRenderWindow"):
        return  # EGL, OSMesa, Windows, macOS: no X display needed
    reason = _x_display_problem()
    if reason:
        raise PipelineError("cannot render '%s': %s; run it under xvfb-run -a (./run.sh does "
                            "when there is no display)" % (path, reason))


_PROBES = []  # X connections of _x_display_problem, never closed


def _x_display_problem():
    """Why no X display can be opened ('DISPLAY is not set', ...), or None."""
    import ctypes
    import ctypes.util
    import os
    name = os.environ.get("DISPLAY", "")
    if not name:
        return "there is no display (DISPLAY is not set)"
    library = ctypes.util.find_library("X11")
    if library is None:
        return None  # cannot tell: let VTK try
    x11 = ctypes.CDLL(library)
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    display = x11.XOpenDisplay(name.encode())
    if not display:
        return "the display '%s' (DISPLAY) cannot be opened" % name
    # Kept open for the life of the process: closing the only client of a
    # new X server (xvfb-run's) makes it reset, and a render window opened
    # during the reset fails ("bad X server connection", SIGABRT): 2 runs
    # in 4 of python.render on a loaded machine.
    _PROBES.append(display)
    return None


def _color_actor(polydata, cull_back, smooth):
    """An actor drawing RadiosityColor bytes, unlit: each cell's, or with
    `smooth` the points' interpolated."""
    from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper
    if polydata.GetCellData().GetArray(COLORS) is None:
        raise PipelineError("no %s cell array to render: it is vtkHemisphereRadiosity's "
                            "output (render the filter's result)" % COLORS)
    if smooth and polydata.GetPointData().GetArray(COLORS) is None:
        raise PipelineError("no %s point array for smooth shading: solve with SmoothShading "
                            "on, or render flat" % COLORS)
    mapper = vtkPolyDataMapper()
    mapper.SetInputData(polydata)
    if smooth:
        mapper.SetScalarModeToUsePointFieldData()
    else:
        mapper.SetScalarModeToUseCellFieldData()
    mapper.SelectColorArray(COLORS)
    mapper.SetColorModeToDirectScalars()
    mapper.ScalarVisibilityOn()
    actor = vtkActor()
    actor.SetMapper(mapper)
    # Radiosity is the exitance itself: the colour is the pixel, unlit.
    prop = actor.GetProperty()
    prop.LightingOff()
    prop.SetAmbient(1.0)
    prop.SetDiffuse(0.0)
    prop.SetSpecular(0.0)
    if smooth:
        prop.SetInterpolationToGouraud()
    else:
        prop.SetInterpolationToFlat()
    if cull_back:
        prop.BackfaceCullingOn()
    return actor


def _place_camera(ren, camera):
    """The camera of `camera` (a dict), or 30 degrees to the side and 20
    above the +z view of everything."""
    cam = ren.GetActiveCamera()
    if camera:
        cam.SetPosition(*camera["position"])
        cam.SetFocalPoint(*camera["focal_point"])
        cam.SetViewUp(*camera.get("view_up", (0, 1, 0)))
        cam.SetViewAngle(camera.get("view_angle", 30.0))
        ren.ResetCameraClippingRange()
    else:
        ren.ResetCamera()
        cam.Azimuth(30.0)
        cam.Elevation(20.0)
        cam.OrthogonalizeViewUp()
        ren.ResetCamera()


def _write_png(ren, size, path):
    """Renders `ren` off screen at `size` pixels, without multisampling, to a PNG."""
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.vtkRenderingCore import vtkRenderWindow, vtkWindowToImageFilter
    win = vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetMultiSamples(0)
    win.SetSize(*size)
    win.AddRenderer(ren)
    win.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.ReadFrontBufferOff()
    grab.Update()
    writer = vtkPNGWriter()
    writer.SetInputConnection(grab.GetOutputPort())
    try:
        write_atomically(path, lambda temporary: run_vtk_writer(writer, temporary, path))
    finally:
        win.Finalize()


def _glyph_actor(glyphs):
    """The hemisphere glyphs coloured by Density, lit, with their edges."""
    from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper
    mapper = vtkPolyDataMapper()
    mapper.SetInputData(glyphs)
    dens = glyphs.GetCellData().GetArray("Density")
    if dens is not None:
        mapper.SetScalarModeToUseCellFieldData()
        mapper.SelectColorArray("Density")
        lo, hi = dens.GetRange()
        mapper.SetScalarRange(lo, hi if hi > lo else lo + 1.0)
        lut = mapper.GetLookupTable()
        lut.SetHueRange(0.667, 0.0)
        lut.Build()
        mapper.ScalarVisibilityOn()
    actor = vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().EdgeVisibilityOn()
    actor.GetProperty().SetEdgeColor(0.1, 0.1, 0.1)
    return actor


HISTORY = "ConvergenceHistory"
BATCH_HISTORY = "BatchHistory"


#: Up to this many batches the legend names each; above, one entry covers them all.
LEGEND_BATCHES = 16


def plot_convergence(result, path):
    """Plots unshot power and the estimated error against iterations and time.

    From the filter's per-iteration history in the field data (see README,
    "Convergence plot"): `ConvergenceHistory`, one tuple per iteration of
    every batch in order, components (batch, iteration, transport rays so
    far, seconds since the solve started, unshot / emitted power), and
    `BatchHistory`, one tuple per batch, components (batch, transport rays
    so far, seconds, estimated relative error of Radiosity over the batches
    done so far, 0 or NaN while unknown). Raises PipelineError when they are
    absent.

    The format is the extension's: .png, .pdf or .svg (matplotlib writes
    them without Pillow); a path that exists and is not a regular file
    (/dev/null) gets a PNG; any other name is a PipelineError naming the
    three.
    """
    import matplotlib.pyplot as plt
    form = plot_format(path)
    fig = convergence_figure(result)
    try:
        write_atomically(path, lambda temporary: fig.savefig(temporary, dpi=80, format=form))
    finally:
        plt.close(fig)


def plot_format(path):
    """matplotlib's format for the plot file `path` ("png", "pdf", "svg");
    PipelineError for another extension."""
    import os
    import stat
    ext = os.path.splitext(path)[1].lower()
    if ext in (".png", ".pdf", ".svg"):
        return ext[1:]
    try:
        special = not stat.S_ISREG(os.stat(path).st_mode) and not os.path.isdir(path)
    except OSError:
        special = False
    if special:
        return "png"
    raise PipelineError("cannot write '%s': a plot is a .png, .pdf or .svg file" % path)


def convergence_figure(result):
    """The matplotlib figure plot_convergence writes (two axes: against
    iterations, one line per batch, every batch named in the legend (one
    entry for them all above LEGEND_BATCHES); against time)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    h = _history(result)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    _plot_batches(ax1, h)
    for i, b in enumerate(np.unique(h[:, 0])):
        m = h[:, 0] == b
        ax2.semilogy(h[m, 3], np.maximum(h[m, 4], 1e-16), color="C0", lw=1,
                     label="unshot / emitted, per batch" if i == 0 else None)
    errors = _batch_errors(result)
    if errors is not None:
        ax2.semilogy(errors[:, 2], errors[:, 3], "o-", color="C1",
                     label="estimated relative error")
    ax2.set_xlabel("time (s)")
    ax2.set_title("Against time")
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend(fontsize=8)
    fig.tight_layout()
    return fig


def _plot_batches(ax, h):
    """Unshot power against iterations, a line per batch, each in the legend
    ("batch 1", ...; beyond LEGEND_BATCHES batches one grey entry
    "batches 1-N, one line each")."""
    batches = np.unique(h[:, 0])
    named = len(batches) <= LEGEND_BATCHES
    for i, b in enumerate(batches):
        m = h[:, 0] == b
        if named:
            style = dict(color="C%d" % (i % 10), ls=("-", "--")[(i // 10) % 2],
                         label="batch %d" % (i + 1))
        else:
            style = dict(color="0.4", label="batches 1-%d, one line each" % len(batches)
                         if i == 0 else None)
        ax.semilogy(h[m, 1], np.maximum(h[m, 4], 1e-16), lw=1, **style)
    ax.set_xlabel("iteration")
    ax.set_ylabel("unshot / emitted power")
    ax.set_title("Unshot power per batch")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2 if named and len(batches) > 8 else 1)


def _history(result):
    """ConvergenceHistory as rows; PipelineError when absent or not finite."""
    hist = result.GetFieldData().GetArray(HISTORY)
    if hist is None or hist.GetNumberOfComponents() < 5 or hist.GetNumberOfTuples() == 0:
        raise PipelineError(
            "no convergence plot: the result has no %s field array (per-iteration unshot "
            "power and time); it comes from vtkHemisphereRadiosity's output (a file from an "
            "older HemiRad, or data passed through a filter that drops field data, has none)"
            % HISTORY)
    from vtkmodules.util.numpy_support import vtk_to_numpy
    h = vtk_to_numpy(hist).reshape(hist.GetNumberOfTuples(), -1)
    if not np.isfinite(h[:, :4]).all():
        raise PipelineError("%s has non-finite values" % HISTORY)
    return h


def _batch_errors(result):
    """BatchHistory's rows with a known error (> 0), or None."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    bh = result.GetFieldData().GetArray(BATCH_HISTORY)
    if bh is None or bh.GetNumberOfComponents() < 4 or bh.GetNumberOfTuples() == 0:
        return None
    b = vtk_to_numpy(bh).reshape(bh.GetNumberOfTuples(), -1)
    return b[np.isfinite(b[:, 3]) & (b[:, 3] > 0)]


# The Cornell data set's camera (metres), field of view about 39.3 degrees.
CORNELL_CAMERA = dict(position=(0.278, 0.273, -0.800), focal_point=(0.278, 0.273, 0.0),
                      view_up=(0, 1, 0), view_angle=39.3)
