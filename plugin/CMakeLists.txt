# The ParaView plugin: exposes the already built HemiRad::Filters module and
# the Radiosity Surface representation (HemiRad::Representation); in the GUI
# it also looks at a Cornell box from its open front (pqHemiRadCamera).
find_package(Qt5 REQUIRED COMPONENTS Widgets)
set(CMAKE_AUTOMOC ON)
paraview_plugin_add_auto_start(
  CLASS_NAME pqHemiRadCamera
  INTERFACES camera_interfaces
  SOURCES camera_sources)
paraview_add_plugin(HemiRad
  VERSION "${PROJECT_VERSION}"
  MODULES HemiRad::Filters HemiRad::Representation
  UI_INTERFACES ${camera_interfaces}
  SOURCES ${camera_sources} pqHemiRadCamera.h pqHemiRadCamera.cxx
  SERVER_MANAGER_XML HemiRad.xml)
target_link_libraries(HemiRad PRIVATE ParaView::pqApplicationComponents Qt5::Widgets)
