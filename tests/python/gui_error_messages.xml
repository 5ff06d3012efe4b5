<?xml version="1.0" ?>
<pqevents>
<!-- Test gui.error_messages (tests/python/CMakeLists.txt): played by the
ParaView GUI, the plugin on PV_PLUGIN_PATH, with the options dr (default
settings: none of the user's, such as the window's "Always open for new
messages"), test-script=this file and exit. A bad input through the GUI's own
menus and Apply, then what the Output Messages window (pqOutputWidget) holds,
read from its Qt widgets (the dock's visibility, the message tree's rows and
the summary text of its entry). Before: the window closed and empty. The
Apply of Hemisphere Radiosity on a Cornell box whose Calculator set the cell
array Reflectance to 1 opens it by itself with one entry, the filter's message
(no executive dump: "Algorithm ... returned failure for request:
vtkInformation ..." was a second entry), and an empty output. After: the GUI
stays usable, Reflectance 0.5 on the Calculator and Apply solve (76 cells)
with no new message; and a warning (no light: LightEmission 0 on the
Cornell Box) is the second entry. Playback stops at the first check or event that fails,
so the Python Shell's last command prints the HEMIRAD-GUI-ERRORS line that
the test matches only when every check before it passed (solved and cells
are Python's checks of the solve). -->
  <!-- The Python Shell, for that line; then a closed, empty Output Messages window. -->
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menu_View" />
  <pqevent object="pqClientMainWindow/menubar/menu_View" command="activate" arguments="Python Shell" />
  <pqevent object="pqClientMainWindow/outputWidgetDock/outputWidget/clearButton" command="activate" arguments="" />
  <pqcheck object="pqClientMainWindow/outputWidgetDock" property="visible" arguments="false" />
  <pqcheck object="pqClientMainWindow/outputWidgetDock/outputWidget/stackedWidget/page/treeView" property="modelRowCount" arguments="0" />
  <!-- Sources > Cornell Box (Resolution 2: 76 cells), Apply. -->
  <pqevent object="pqClientMainWindow/menubar/menuSources/Alphabetical" command="activate" arguments="CornellBox" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Resolution/IntRangeWidget/LineEdit" command="set_string" arguments="2" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <!-- Filters > Calculator: cell array Reflectance = 1 (not in [0, 1)), Apply. -->
  <pqevent object="pqClientMainWindow/menubar/menuFilters/Alphabetical" command="activate" arguments="Calculator" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/AttributeType/ComboBox" command="set_string" arguments="Cell Data" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/ResultArrayName/ResultArrayName" command="set_string" arguments="Reflectance" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Function/Function/OneLiner" command="set_string" arguments="1" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqcheck object="pqClientMainWindow/outputWidgetDock" property="visible" arguments="false" />
  <!-- Filters > Hemisphere Radiosity, Apply: rejected. -->
  <pqevent object="pqClientMainWindow/menubar/menuFilters/Alphabetical" command="activate" arguments="HemisphereRadiosity" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <!-- The window opened by itself (floating, as ParaView shows new errors), one entry, the filter's message. -->
  <pqcheck object="pqClientMainWindow/outputWidgetDock" property="visible" arguments="true" />
  <pqcheck object="pqClientMainWindow/outputWidgetDock/outputWidget/stackedWidget/page/treeView" property="modelRowCount" arguments="1" />
  <pqcheck object="pqClientMainWindow/outputWidgetDock/outputWidget/stackedWidget/page/treeView" property="modelItemData" arguments="0.0, Invalid input: cell 0: Reflectance array 'Reflectance' channel 0 is 1; it must be in [0, 1) (1 or more would create energy) (and 75 other cells with a bad material)" />
  <pqcheck object="pqClientMainWindow/informationDock/informationWidgetFrame/informationScrollArea/qt_scrollarea_viewport/informationWidget/cellCount" property="text" arguments="0" />
  <!-- Still usable: Reflectance = 0.5 on the Calculator, Apply; Hemisphere Radiosity solves. -->
  <pqevent object="pqClientMainWindow/pipelineBrowserDock/pipelineBrowser" command="currentChanged" arguments="/0/0/0|0" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/ResultArrayName/ResultArrayName" property="text" arguments="Reflectance" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Function/Function/OneLiner" command="set_string" arguments="0.5" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pipelineBrowserDock/pipelineBrowser" command="currentChanged" arguments="/0/0/0/0|0" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Strategy/ComboBox" property="currentText" arguments="Uniform" />
  <pqcheck object="pqClientMainWindow/informationDock/informationWidgetFrame/informationScrollArea/qt_scrollarea_viewport/informationWidget/cellCount" property="text" arguments="76" />
  <pqcheck object="pqClientMainWindow/outputWidgetDock/outputWidget/stackedWidget/page/treeView" property="modelRowCount" arguments="1" />
  <!-- Python's checks of the solve, printed at the end. -->
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="import sys&#xA;rad = FindSource('HemisphereRadiosity1')&#xA;radiosity = rad.CellData['Radiosity']&#xA;solved = radiosity is not None and radiosity.GetRange(-1)[1] &gt; 0&#xA;cells = rad.GetDataInformation().GetNumberOfCells() == 76&#xA;" />
  <!-- A warning is an entry too: Cornell Box with LightEmission 0, Apply. -->
  <pqevent object="pqClientMainWindow/pipelineBrowserDock/pipelineBrowser" command="currentChanged" arguments="/0/0|0" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/LightEmission/DoubleLineEdit0" command="set_string" arguments="0" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/LightEmission/DoubleLineEdit1" command="set_string" arguments="0" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/LightEmission/DoubleLineEdit2" command="set_string" arguments="0" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqcheck object="pqClientMainWindow/outputWidgetDock/outputWidget/stackedWidget/page/treeView" property="modelRowCount" arguments="2" />
  <pqcheck object="pqClientMainWindow/outputWidgetDock/outputWidget/stackedWidget/page/treeView" property="modelItemData" arguments="1.0, no patch emits light: every radiosity is zero." />
  <!-- Reached only when every check above passed. -->
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="sys.__stdout__.write('HEMIRAD-GUI-ERRORS closed=ok opens=ok one-entry=ok message=ok empty-output=ok usable=ok no-new-message=ok solved=%s cells=%s warning=ok\n' % ('ok' if solved else 'FAILED', 'ok' if cells else 'FAILED'))&#xA;sys.__stdout__.flush()&#xA;" />
</pqevents>
