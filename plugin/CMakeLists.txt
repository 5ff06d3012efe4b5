# The ParaView plugin: exposes the already built HemiRad::Filters module and
# the Radiosity Surface representation (HemiRad::Representation).
paraview_add_plugin(HemiRad
  VERSION "${PROJECT_VERSION}"
  MODULES HemiRad::Filters HemiRad::Representation
  SERVER_MANAGER_XML HemiRad.xml)
