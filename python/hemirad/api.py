"""hemirad.solve: one call from a vtkPolyData to the radiosity and its statistics.

For pvpython (or pvbatch) scripts without ParaView proxies::

    import hemirad
    from hemirad import pipeline
    mesh = pipeline.read_surface("room.obj")          # any vtkPolyData will do
    out, stats = hemirad.solve(mesh, target_error=0.02, rays=50_000_000, seed=1,
                               materials="room.json")
    print(stats["EstimatedError"], stats["UnshotPower"])  # every field-data value
    pipeline.write_vtu(out, "room.vtu")

The returned object unpacks as (output, stats) and also carries
``.hemispheres`` (the filter's second port) and ``.warnings``. The options
are those of :data:`hemirad.options.OPTIONS` (the engine's settings table).
"""
import warnings as _warnings

from . import options as _options
from . import pipeline
from .errors import HemiRadWarning
from .options import OPTIONS

__all__ = ["OPTIONS", "HemiRadWarning", "Solution", "solve"]


class Solution(tuple):
    """(output, stats) with the extra attributes hemispheres and warnings.

    output: vtkPolyData, the input's cells with Radiosity, Irradiance,
    RadiosityStdError (RGB, W/m^2), RadiosityColor (sRGB bytes), Emission,
    Reflectance, SurfaceId,
    TransportRays, SubdivisionRays, VisualComplexity cell arrays.
    stats: {field-data name: value}, e.g. TotalEmittedPower, AbsorbedPower,
    EscapedPower, BackFacePower, UnshotPower (RGB tuples, W),
    EnergyBalanceError, Iterations, TransportRays, SubdivisionRays,
    SolveSeconds, Strategy, Seed, Converged, Partial, MaxLevel.
    hemispheres: vtkPolyData of hemisphere glyphs (empty for Uniform).
    warnings: the filter's warnings (list of str); hemirad.solve also issues
    each one through Python's warnings module as a HemiRadWarning.
    """

    def __new__(cls, output, stats, hemispheres, warnings):
        self = tuple.__new__(cls, (output, stats))
        self.hemispheres = hemispheres
        self.warnings = warnings
        return self

    @property
    def output(self):
        return self[0]

    @property
    def stats(self):
        return self[1]


def solve(polydata, **options):
    """Solves the radiosity of a surface; returns Solution (output, stats).

    polydata: a vtkPolyData (other data sets: their outer surface; multiblock
      or partitioned collections: merged, one surface per block; vtkOBJReader
      output: its MaterialIds are the surfaces). The input is not modified.
    options: keyword=value, each checked against its type and range (the
      engine's settings table; the command line has the same options with
      the same defaults, as --flags):

{options}

    Raises TypeError for an unknown option, options.OptionError (a
    pipeline.PipelineError) for a value of the wrong type or outside its
    range, pipeline.PipelineError when the filter rejects the input,
    materials.MaterialError for a mistake in the material file.
    """
    settings = _options.resolve(options, "hemirad.solve()")
    surface = pipeline.prepare(polydata, settings)
    out, glyphs, _, messages = pipeline.run_filter(surface, settings)
    for message in messages:
        _warnings.warn(message, HemiRadWarning, stacklevel=2)
    return Solution(out, pipeline.field_values(out), glyphs, messages)


solve.__doc__ = solve.__doc__.format(options=_options.describe(" " * 6))
