# pvpython tests of the VTK layer, the plugin and the batch pipeline.
find_program(HEMIRAD_PVPYTHON pvpython REQUIRED)
find_program(HEMIRAD_PVBATCH pvbatch REQUIRED)
find_program(HEMIRAD_XVFB_RUN xvfb-run)

set(plugin "$<TARGET_FILE:HemiRad>")
set(pyenv "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "HEMIRAD_PLUGIN=${plugin}"
  "HEMIRAD_SOURCE=${CMAKE_SOURCE_DIR}" "HEMIRAD_BUILD=${CMAKE_BINARY_DIR}")

function(hemirad_python_test name script)
  cmake_parse_arguments(arg "" "RUNNER" "ARGS" ${ARGN})
  if(NOT arg_RUNNER)
    set(arg_RUNNER ${HEMIRAD_PVPYTHON})
  endif()
  add_test(NAME ${name}
    COMMAND ${arg_RUNNER} ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${arg_ARGS}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${pyenv}" LABELS python TIMEOUT 600)
endfunction()

hemirad_python_test(python.filter test_filter.py)
hemirad_python_test(python.bad_input test_bad_input.py)
hemirad_python_test(python.plugin.pvpython test_plugin.py)
hemirad_python_test(python.plugin.pvbatch test_plugin.py RUNNER ${HEMIRAD_PVBATCH})
hemirad_python_test(python.pipeline test_pipeline.py)
hemirad_python_test(python.data test_data.py)
hemirad_python_test(python.glyphs test_glyphs.py)
# Point data for smooth shading: within surfaces, never across them or creases.
hemirad_python_test(python.smooth_shading test_smooth_shading.py)
hemirad_python_test(python.progress test_progress.py)
hemirad_python_test(python.limits test_limits.py)
hemirad_python_test(python.out_of_memory test_out_of_memory.py)
hemirad_python_test(python.materials test_materials.py)
hemirad_python_test(python.api test_api.py)
# Writes whole or not at all: failed, killed and concurrent writes (hemirad.atomic).
hemirad_python_test(python.writes test_writes.py)
# Ctrl-C during a solve: one line, exit 130, no output (the filter's abort path).
hemirad_python_test(python.interrupt test_interrupt.py)
# Mesh and material files that cannot be read: named, one line, no traceback.
hemirad_python_test(python.reader_errors test_reader_errors.py)
# One options table (hemirad.options) behind hemirad.solve and the command line.
hemirad_python_test(python.options test_options.py)
# View factors and grey-body exchange: analytic factors, reciprocity, closure, ports, .mtx.
hemirad_python_test(python.thermal test_thermal.py)
# The package's modules import each other without a cycle.
hemirad_python_test(python.imports test_imports.py)
# The PNG is RadiosityColor byte for byte (runs itself under xvfb-run).
hemirad_python_test(python.render test_render.py)
# python/examples/, each a smoke test with few rays (cornell_box renders under xvfb-run).
foreach(example cornell_box user_mesh_with_materials strategy_sweep)
  hemirad_python_test(python.example.${example} test_examples.py ARGS ${example})
endforeach()

# README's instructions as written: its VTK snippet and what it says of cancelling.
hemirad_python_test(python.readme.text test_readme.py ARGS text)
hemirad_python_test(python.readme.vtk_classes test_readme.py ARGS vtk-classes)

# Parallel runs under MPI against the serial run, and client/server on
# loopback. Each starts several processes (every child has a timeout): run
# them alone.
find_program(HEMIRAD_MPIEXEC mpiexec)
find_program(HEMIRAD_PVSERVER pvserver)
if(HEMIRAD_MPIEXEC)
  hemirad_python_test(python.mpi test_mpi.py)
  set_tests_properties(python.mpi PROPERTIES RUN_SERIAL TRUE)
  # Ctrl-C during a parallel solve: one line, no stack traces, no file, no hang.
  hemirad_python_test(python.interrupt.mpi test_interrupt_mpi.py)
  set_tests_properties(python.interrupt.mpi PROPERTIES RUN_SERIAL TRUE)
  # README's MPI lines as written (they failed as root without --allow-run-as-root).
  hemirad_python_test(python.readme.mpi test_readme.py ARGS mpi-commands)
  set_tests_properties(python.readme.mpi PROPERTIES RUN_SERIAL TRUE)
  if(HEMIRAD_PVSERVER)
    hemirad_python_test(python.pvserver test_pvserver.py)
    set_tests_properties(python.pvserver PROPERTIES RUN_SERIAL TRUE)
  endif()
endif()

# The GUI loads the plugin from PV_PLUGIN_PATH and runs the filter.
find_program(HEMIRAD_PARAVIEW paraview)
if(HEMIRAD_PARAVIEW AND HEMIRAD_XVFB_RUN)
  get_filename_component(plugin_dir "${CMAKE_BINARY_DIR}/lib/paraview-5.11/plugins/HemiRad" ABSOLUTE)
  # hemirad_gui_test(NAME DISPLAY TIMEOUT PASS ENV ARGS...): `paraview ARGS
  # --exit` under xvfb-run with the plugin on PV_PLUGIN_PATH and ENV (a list
  # of VAR=value, or ""); passes when its output matches PASS. Each GUI test
  # searches for a free X display from DISPLAY on (testing.xvfb_run).
  function(hemirad_gui_test name display timeout pass env)
    add_test(NAME ${name}
      COMMAND ${HEMIRAD_XVFB_RUN} -a -n ${display} -s "-screen 0 1280x1024x24"
        ${HEMIRAD_PARAVIEW} ${ARGN} --exit)
    set(environment "PV_PLUGIN_PATH=${plugin_dir}")
    if(env)
      list(APPEND environment ${env})
    endif()
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "${environment}"
      PASS_REGULAR_EXPRESSION "${pass}" LABELS python TIMEOUT ${timeout})
  endfunction()
  hemirad_gui_test(gui.plugin_path 910 300
    "HEMIRAD-GUI menu=ok image=ok left-red=ok right-green=ok ceiling-bright=ok cells=ok glyphs=ok screenshot=ok"
    "HEMIRAD_BUILD=${CMAKE_BINARY_DIR}" --script=${CMAKE_CURRENT_SOURCE_DIR}/gui_smoke.py)
  # README's GUI steps only (source, filter, Apply's display and camera reset),
  # the screenshot against --render's picture of the same solve.
  hemirad_gui_test(gui.readme_steps 950 600
    "HEMIRAD-GUI-README cli=ok left-red=ok right-green=ok ceiling-brighter=ok light-white=ok as-render=ok unlit-display=ok"
    "HEMIRAD_BUILD=${CMAKE_BINARY_DIR}" --script=${CMAKE_CURRENT_SOURCE_DIR}/gui_readme.py)
  # A bad input in the GUI: the Output Messages window opens by itself with the
  # filter's message as its one entry (no executive dump), a later good Apply
  # solves and a warning is the next entry, read from the Qt widgets by a
  # QtTesting playback (gui_error_messages.xml). --dr: ParaView's default
  # settings, not the user's.
  hemirad_gui_test(gui.error_messages 930 300
    "HEMIRAD-GUI-ERRORS closed=ok opens=ok one-entry=ok message=ok empty-output=ok usable=ok no-new-message=ok solved=ok cells=ok warning=ok"
    "" --dr --test-script=${CMAKE_CURRENT_SOURCE_DIR}/gui_error_messages.xml)
  # The vtkIdType properties (Rays, Seed, MemoryLimit, ViewFactorRaysPerPatch,
  # GlyphPatchIds, ViewFactorPatchIds) typed into the properties panel and
  # applied reach the filter (QtTesting playback gui_id_properties.xml, its
  # Python half gui_id_properties.py in the Python Shell).
  hemirad_gui_test(gui.id_properties 970 300
    "HEMIRAD-GUI-IDS rays=ok seed=ok memory-limit=ok glyph-ids=ok view-factor-rays=ok view-factor-ids=ok glyph-ids-cleared=ok rays-as-typed=ok"
    "HEMIRAD_TESTS=${CMAKE_CURRENT_SOURCE_DIR}"
    --dr --test-script=${CMAKE_CURRENT_SOURCE_DIR}/gui_id_properties.xml)
endif()

# The stress corpus (tests/stress/), label stress.
add_subdirectory(${CMAKE_SOURCE_DIR}/tests/stress ${CMAKE_BINARY_DIR}/tests/stress)
# The plugin XML and the filter's properties against the engine's settings table.
hemirad_python_test(python.settings_xml test_settings_xml.py)
