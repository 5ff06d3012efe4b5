<?xml version="1.0" ?>
<pqevents>
<!-- Test gui.id_properties (tests/python/CMakeLists.txt): played by the ParaView GUI
(options dr, test-script=this file, exit) with the plugin on PV_PLUGIN_PATH
and HEMIRAD_TESTS naming this directory. The filter's vtkIdType properties
(Rays, Seed, MemoryLimit, ViewFactorRaysPerPatch and the id lists
GlyphPatchIds, ViewFactorPatchIds) are typed into their widgets in the
properties panel (plugin/pqHemiRadIdsWidget: ParaView 5.11 draws none for an
IdTypeVectorProperty, so before it this playback stopped at the first of them)
and applied; gui_id_properties.py, run in the Python Shell, reads what the VTK
filter took (its PrintSelf, the field data TracedRays and Seed, the PatchIds of
the Hemispheres port, the rows i of the ViewFactors table). Then: keystrokes
that would make no whole number, or one beyond 2^63-1, are refused; the widget's
range is the settings table's (2^62 unmarked, 2^62 + 1 marked with the
table's message), text that is no number is refused at Apply with a warning
and the property kept, Reset takes an edit back, a value set from Python
shows in its widget, an emptied list empties the property, and Rays 0 (out
of range) reaches the filter as typed, which clamps it to 1 and says so.
Playback stops at the first check that fails, so the HEMIRAD-GUI-IDS line is
printed only when every pqcheck before it passed; its names are Python's
checks. -->
  <!-- The Python Shell and the checks' helper. -->
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menu_View" />
  <pqevent object="pqClientMainWindow/menubar/menu_View" command="activate" arguments="Python Shell" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="import os&#xA;exec(open(os.path.join(os.environ['HEMIRAD_TESTS'], 'gui_id_properties.py')).read())&#xA;" />
  <!-- Sources > Cornell Box (Resolution 2: 76 cells), Apply. -->
  <pqevent object="pqClientMainWindow/menubar/menuSources/Alphabetical" command="activate" arguments="CornellBox" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Resolution/IntRangeWidget/LineEdit" command="set_string" arguments="2" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <!-- Filters > Hemisphere Radiosity: every id property typed into its widget (the advanced ones after the gear), Apply. -->
  <pqevent object="pqClientMainWindow/menubar/menuFilters/Alphabetical" command="activate" arguments="HemisphereRadiosity" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Strategy/ComboBox" command="set_string" arguments="VisibleSurface" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Rays/LineEdit" command="set_string" arguments="20000" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Seed/LineEdit" command="set_string" arguments="9223372036854775807" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/GlyphPatchIds/LineEdit" command="set_string" arguments="3, 7 11" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/ViewFactors/ComboBox" command="set_string" arguments="WithRadiosity" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/ViewFactorRaysPerPatch/LineEdit" command="set_string" arguments="1000" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/SearchBox/AdvancedButton" command="set_boolean" arguments="true" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/MemoryLimit/LineEdit" command="set_string" arguments="100000" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/ViewFactorPatchIds/LineEdit" command="set_string" arguments="0 5" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/GlyphPatchIds/LineEdit" property="text" arguments="3 7 11" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="check_applied()&#xA;" />
  <!-- Keystrokes: a list takes spaces and digits; a key that would make no whole number or one beyond 2^63-1 is refused. -->
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/GlyphPatchIds/LineEdit" command="keyEvent" arguments="6,16777233,0,,0,1" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/GlyphPatchIds/LineEdit" command="keyEvent" arguments="6,32,0, ,0,1" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/GlyphPatchIds/LineEdit" command="keyEvent" arguments="6,52,0,4,0,1" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/GlyphPatchIds/LineEdit" property="text" arguments="3 7 11 4" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/GlyphPatchIds/LineEdit" command="set_string" arguments="3 7 11" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Seed/LineEdit" command="keyEvent" arguments="6,16777233,0,,0,1" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Seed/LineEdit" command="keyEvent" arguments="6,57,0,9,0,1" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Seed/LineEdit" command="keyEvent" arguments="6,88,0,x,0,1" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Seed/LineEdit" property="text" arguments="9223372036854775807" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Rays/LineEdit" command="keyEvent" arguments="6,16777233,0,,0,1" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Rays/LineEdit" command="keyEvent" arguments="6,32,0, ,0,1" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Rays/LineEdit" property="text" arguments="20000" />
  <!-- The GUI's range is the table's: Rays 2^62 is not marked, 2^62 + 1 is (the table's message as the tooltip). -->
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Rays/LineEdit" command="set_string" arguments="4611686018427387904" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Rays/LineEdit" property="toolTip" arguments="" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Rays/LineEdit" command="set_string" arguments="4611686018427387905" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Rays/LineEdit" property="toolTip" arguments="Rays is 4611686018427387905; it must be a whole number in [1, 2^62]: the filter will clamp it, with a warning" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Rays/LineEdit" command="set_string" arguments="20000" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Rays/LineEdit" property="toolTip" arguments="" />
  <!-- Text that is no number: marked, refused at Apply with a warning, the property's value shown again. -->
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Seed/LineEdit" command="set_string" arguments="-" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Seed/LineEdit" property="toolTip" arguments="not a whole number" />
  <pqevent object="pqClientMainWindow/outputWidgetDock/outputWidget/clearButton" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqcheck object="pqClientMainWindow/outputWidgetDock/outputWidget/stackedWidget/page/treeView" property="modelItemData" arguments="0.0,Seed: &quot;-&quot; is not a whole number; it stays as it was." />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Seed/LineEdit" property="text" arguments="9223372036854775807" />
  <!-- Reset takes an edit back; a value set from Python shows in the widget. -->
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Rays/LineEdit" command="set_string" arguments="555" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Reset" command="activate" arguments="" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Rays/LineEdit" property="text" arguments="20000" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="FindSource('HemisphereRadiosity1').Seed = 12345&#xA;" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Seed/LineEdit" property="text" arguments="12345" />
  <!-- An emptied list: no GlyphPatchIds (the GlyphCount most subdivided patches are drawn). -->
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/GlyphPatchIds/LineEdit" command="set_string" arguments="" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="check_cleared_glyphs()&#xA;" />
  <!-- Rays 0, out of range: marked, applied as typed; the filter clamps it to 1 and says so in the first entry. -->
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Rays/LineEdit" command="set_string" arguments="0" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/Rays/LineEdit" property="toolTip" arguments="Rays is 0; it must be a whole number in [1, 2^62]: the filter will clamp it, with a warning" />
  <pqevent object="pqClientMainWindow/outputWidgetDock/outputWidget/clearButton" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqcheck object="pqClientMainWindow/outputWidgetDock/outputWidget/stackedWidget/page/treeView" property="modelItemData" arguments="0.0, Settings outside their ranges were clamped (requested -&gt; used, accepted range): Rays 0 -&gt; 1 [1, 2^62]." />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="check_rays_as_typed()&#xA;" />
  <!-- Reached only when every check above passed. -->
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="report()&#xA;" />
</pqevents>
