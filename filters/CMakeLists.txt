# HemiRad::Filters: thin VTK adapters around the engine (core/).
vtk_module_add_module(HemiRad::Filters
  CLASSES
    vtkCornellBoxSource
    vtkHemisphereRadiosity
    vtkRadiositySmoothShading
  SOURCES
    HemiRadDistributed.cxx
    HemiRadFailureReport.cxx
    HemiRadGlyphs.cxx
    HemiRadOutput.cxx
    HemiRadPolygon.cxx
    HemiRadSceneBuilder.cxx
    HemiRadViewFactors.cxx
  PRIVATE_HEADERS
    HemiRadDistributed.h
    HemiRadFailureReport.h
    HemiRadGlyphs.h
    HemiRadOutput.h
    HemiRadPolygon.h
    HemiRadSceneBuilder.h
    HemiRadViewFactors.h)
vtk_module_link(HemiRad::Filters PRIVATE hemirad_core)
