# HemiRad::Filters: thin VTK adapters around the engine (core/).
vtk_module_add_module(HemiRad::Filters
  CLASSES
    vtkCornellBoxSource
    vtkHemisphereRadiosity
  SOURCES
    HemiRadSceneBuilder.cxx
  PRIVATE_HEADERS
    HemiRadSceneBuilder.h)
vtk_module_link(HemiRad::Filters PRIVATE hemirad_core)
