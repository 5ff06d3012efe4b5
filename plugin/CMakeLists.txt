# The ParaView plugin: exposes the already built HemiRad::Filters module.
paraview_add_plugin(HemiRad
  VERSION "${PROJECT_VERSION}"
  MODULES HemiRad::Filters
  SERVER_MANAGER_XML HemiRad.xml)
