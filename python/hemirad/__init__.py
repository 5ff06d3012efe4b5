"""HemiRad: Monte Carlo radiosity with hemisphere subdivision, for pvpython.

- ``hemirad.solve(polydata, strategy=..., rays=..., seed=..., materials=...,
  **options)``: the radiosity and its statistics as a dict (see
  :mod:`hemirad.api`);
- ``from hemirad import vtkHemisphereRadiosity, vtkCornellBoxSource``: the
  VTK filters;
- :mod:`hemirad.pipeline`: the command line's steps (read_surface,
  write_vtu, render_png, ...); :mod:`hemirad.materials`: JSON material files;
- ``pvpython -m hemirad --help``: the command line.
"""
from .HemiRadFilters import vtkCornellBoxSource, vtkHemisphereRadiosity  # noqa: F401
from .api import Solution, solve  # noqa: F401

__all__ = ["Solution", "solve", "vtkCornellBoxSource", "vtkHemisphereRadiosity"]
