"""hemirad.solve: one call from a vtkPolyData to the radiosity and its statistics.

For pvpython (or pvbatch) scripts without ParaView proxies::

    import hemirad
    from hemirad import pipeline
    mesh = pipeline.read_surface("room.obj")          # any vtkPolyData will do
    out, stats = hemirad.solve(mesh, strategy="Auto", rays=2_000_000, seed=1,
                               materials="room.json")
    print(stats["Iterations"], stats["UnshotPower"])  # every field-data value
    pipeline.write_vtu(out, "room.vtu")

The returned object unpacks as (output, stats) and also carries
``.hemispheres`` (the filter's second port) and ``.warnings``.
"""
from vtkmodules.vtkCommonDataModel import vtkPolyData

from . import materials as _materials
from . import pipeline

# hemirad.solve keyword -> pipeline.solve_with_glyphs keyword, and its meaning.
OPTIONS = {
    "threshold": "stop a batch when unshot / emitted power < threshold (default 1e-3)",
    "max_iterations": "upper bound on shooting iterations per batch (default 1000)",
    "batches": "independent solves for RadiosityStdError, 2..64 (default 8)",
    "threads": "threads, 0 = every core; never changes the result (default 0)",
    "two_sided": "every polygon a thin two-sided sheet (default False)",
    "reflectance_array": "input cell array of reflectances (default 'Reflectance')",
    "emission_array": "input cell array of emitted exitance, W/m^2 (default 'Emission')",
    "surface_array": "input integer cell array of surface ids (default 'SurfaceId')",
    "default_reflectance": "reflectance where there is no reflectance array (default 0.5)",
    "subdivision": "'Regular' or 'Adaptive' hemisphere subdivision (default 'Adaptive')",
    "max_level": "deepest subdivision level, 0..8 (default 3)",
    "uniform_fraction": "share of rays spread as cosine sampling would, 0..1 (default 0.2)",
    "density_threshold": "LocalDensity/GlobalDensity adaptive split level (default 1)",
    "allocation": "'Projected' or 'PerLeaf' ray shares of the leaves (default 'Projected')",
    "glyph_count": "hemispheres drawn on .hemispheres when glyph_patch_ids is empty (default 4)",
    "glyph_patch_ids": "cell ids whose hemispheres are drawn (default: the most subdivided)",
    "glyph_scale": "glyph radius / sqrt(patch area) (default 0.5)",
    "exposure": "RadiosityColor brightness in stops, -30..30 (default 0)",
    "white_point": "radiosity shown as white in RadiosityColor, W/m^2; 0: automatic (default 0)",
    "white_balance": "RadiosityColor divided by the emitters' mean colour (default True)",
    "progress": "callable(fraction, text) called as the solve advances (default None)",
}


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
    warnings: the filter's warnings (list of str).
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


def solve(polydata, strategy="Auto", rays=1000000, seed=0, materials=None, **options):
    """Solves the radiosity of a surface; returns Solution (output, stats).

    polydata: a vtkPolyData (other data sets: their outer surface; multiblock
      or partitioned collections: merged, one surface per block; vtkOBJReader
      output: its MaterialIds are the surfaces). The input is not modified.
    strategy: 'Uniform', 'LocalDensity', 'GlobalDensity',
      'GlobalDensityDynamic', 'VisibleSurface', 'VisibleSurfaceNeighbours',
      'VisibleSurfaceDynamic' or 'Auto' (default: Auto, which picks Uniform or
      VisibleSurface per patch from a five-ray pilot).
    rays: total transport rays (error falls like 1/sqrt(rays)).
    seed: random seed; a seed gives bitwise the same result on any number of
      threads.
    materials: None, a material file path, or a dict in the file's form
      ({"floor": {"reflectance": 0.7}, "*": {...}}; see hemirad.materials),
      applied to a copy of the input before the solve.
    options: any of hemirad.api.OPTIONS (threshold, max_iterations, batches,
      threads, two_sided, reflectance_array, emission_array, surface_array,
      default_reflectance, subdivision,
      max_level, uniform_fraction, density_threshold, allocation,
      glyph_count, glyph_patch_ids, glyph_scale, exposure, white_point,
      white_balance, progress).

    Raises TypeError for an unknown option, pipeline.PipelineError when the
    filter rejects the input or an option, materials.MaterialError for a
    mistake in the material file.
    """
    unknown = sorted(set(options) - set(OPTIONS))
    if unknown:
        raise TypeError("hemirad.solve() got unknown option(s) %s; the options are: %s"
                        % (", ".join(unknown), ", ".join(sorted(OPTIONS))))
    surface_array = options.get("surface_array", "SurfaceId")
    surface = as_surface(polydata, surface_array)
    # vtkOBJReader output (read without hemirad.pipeline.read_surface): its
    # MaterialIds are the surfaces.
    obj_materials = (surface.GetCellData().GetArray(surface_array) is None and
                     surface.GetCellData().GetArray("MaterialIds") is not None and
                     surface.GetFieldData().GetAbstractArray("MaterialNames") is not None)
    if (materials is not None or obj_materials) and surface is polydata:
        copy = vtkPolyData()
        copy.ShallowCopy(polydata)
        # New arrays must not appear on the caller's mesh.
        copy.GetCellData().ShallowCopy(polydata.GetCellData())
        copy.GetFieldData().ShallowCopy(polydata.GetFieldData())
        surface = copy
    if obj_materials:
        _materials.obj_reader_surfaces(surface, surface_array)
    if materials is not None:
        _materials.apply(surface, materials,
                         surface_array=options.get("surface_array", "SurfaceId"),
                         reflectance_array=options.get("reflectance_array", "Reflectance"),
                         emission_array=options.get("emission_array", "Emission"),
                         default_reflectance=options.get("default_reflectance", 0.5))
    out, glyphs, warnings = pipeline.solve_with_glyphs(
        surface, strategy=strategy, rays=rays, seed=seed, **options)
    return Solution(out, pipeline.field_values(out), glyphs, warnings)


def as_surface(data, surface_array="SurfaceId"):
    """A vtkPolyData for the filter: polydata as is, composite data merged
    (one surface per block), other data sets' outer surface."""
    if data is None:
        raise pipeline.PipelineError("no input data (None)")
    if isinstance(data, vtkPolyData):
        return data
    if data.IsA("vtkCompositeDataSet"):
        return _materials.merge_blocks(data, surface_array)
    if data.IsA("vtkDataSet"):
        from vtkmodules.vtkFiltersGeometry import vtkDataSetSurfaceFilter
        s = vtkDataSetSurfaceFilter()
        s.SetInputData(data)
        s.Update()
        return s.GetOutput()
    raise pipeline.PipelineError("cannot solve a %s: give a vtkPolyData, another data set or a "
                                 "multiblock of them" % data.GetClassName())
