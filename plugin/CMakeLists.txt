# The ParaView plugin: exposes the already built HemiRad::Filters module and
# the Radiosity Surface representation (HemiRad::Representation); in the GUI
# it also looks at a Cornell box from its open front (pqHemiRadCamera) and
# draws the properties panel's widgets for the vtkIdType properties
# (pqHemiRadIdsWidget, panel_widget="hemirad_ids": ParaView 5.11 has none).
find_package(Qt5 REQUIRED COMPONENTS Widgets)
set(CMAKE_AUTOMOC ON)
paraview_plugin_add_auto_start(
  CLASS_NAME pqHemiRadCamera
  INTERFACES camera_interfaces
  SOURCES camera_sources)
paraview_plugin_add_property_widget(
  KIND WIDGET
  TYPE "hemirad_ids"
  CLASS_NAME pqHemiRadIdsWidget
  INTERFACES ids_interfaces
  SOURCES ids_sources)
paraview_add_plugin(HemiRad
  VERSION "${PROJECT_VERSION}"
  MODULES HemiRad::Filters HemiRad::Representation
  UI_INTERFACES ${camera_interfaces} ${ids_interfaces}
  SOURCES ${camera_sources} pqHemiRadCamera.h pqHemiRadCamera.cxx
          ${ids_sources} pqHemiRadIdsWidget.h pqHemiRadIdsWidget.cxx
  SERVER_MANAGER_XML HemiRad.xml)
target_link_libraries(HemiRad PRIVATE ParaView::pqApplicationComponents Qt5::Widgets)
