"""HemiRad: Monte Carlo radiosity with hemisphere subdivision, for pvpython.

``from hemirad import vtkHemisphereRadiosity, vtkCornellBoxSource`` gives the
VTK filters; :mod:`hemirad.pipeline` runs a whole solve and writes VTU/PNG
(``pvpython -m hemirad --help``).
"""
from .HemiRadFilters import vtkCornellBoxSource, vtkHemisphereRadiosity  # noqa: F401

__all__ = ["vtkCornellBoxSource", "vtkHemisphereRadiosity"]
