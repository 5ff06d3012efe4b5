"""HemiRad: Monte Carlo radiosity with hemisphere subdivision, for pvpython.

- ``hemirad.solve(polydata, strategy=..., rays=..., seed=..., materials=...,
  **options)``: the radiosity and its statistics as a dict (see
  :mod:`hemirad.api`; the options and their defaults: :mod:`hemirad.options`,
  made from the engine's settings table);
- ``hemirad.view_factors(polydata, view_factor_rays=..., **options)``: the
  view factors as a scipy.sparse matrix with row sums and sky factors
  (:mod:`hemirad.view_factors`); ``hemirad.write_matrix_market``;
- ``from hemirad import vtkHemisphereRadiosity, vtkCornellBoxSource,
  vtkRadiositySmoothShading``: the VTK filters;
- :mod:`hemirad.pipeline`: the command line's steps (read_surface, solve,
  write_vtu, render_png, ...); :mod:`hemirad.readers`: mesh files and their
  surfaces; :mod:`hemirad.materials`: JSON material files;
  :mod:`hemirad.render`: pictures; :mod:`hemirad.parallel`: MPI runs;
- ``pvpython -m hemirad --help``: the command line (:mod:`hemirad.__main__`).

Modules import each other in one direction only (tests/python/test_imports.py
checks there is no cycle): errors <- atomic (every file written whole or not
at all), mesh_checks (mesh files checked before VTK reads them); those <-
options, readers, render; readers <- materials; all of those <- pipeline <-
parallel; options, pipeline <- api, view_factors; everything <- __main__ (the command
line) <- pvbatch_main.
"""
from .HemiRadFilters import (vtkCornellBoxSource, vtkHemisphereRadiosity,  # noqa: F401
                             vtkRadiositySmoothShading)
from .api import Solution, solve  # noqa: F401
from .errors import HemiRadWarning  # noqa: F401
from .view_factors import ViewFactors, view_factors, write_matrix_market  # noqa: F401

__all__ = ["HemiRadWarning", "Solution", "ViewFactors", "solve", "view_factors",
           "vtkCornellBoxSource", "vtkHemisphereRadiosity", "vtkRadiositySmoothShading",
           "write_matrix_market"]
