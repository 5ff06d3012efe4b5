cmake_minimum_required(VERSION 3.16)
# C as well as CXX: ParaView's find modules (HDF5, MPI) need it.
project(HemiRad VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HEMIRAD_BUILD_PARAVIEW "Build the VTK filters, the Python module and the ParaView plugin" ON)
option(HEMIRAD_BUILD_TESTING "Build the tests" ON)
option(HEMIRAD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HEMIRAD_FUZZ "Build the libFuzzer harness (clang; implies HEMIRAD_SANITIZE)" OFF)
if(HEMIRAD_SANITIZE OR HEMIRAD_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HEMIRAD_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# The engine: no VTK. Found here so every directory sees the targets.
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(glm REQUIRED)
add_subdirectory(core)

if(HEMIRAD_BUILD_PARAVIEW)
  find_package(ParaView 5.11 REQUIRED)
  if(NOT PARAVIEW_USE_PYTHON)
    message(FATAL_ERROR "HemiRad needs a ParaView built with Python (python3-paraview)")
  endif()
  # ParaView's config does not set it; without it the plugin would be a .a.
  set(BUILD_SHARED_LIBS ON)

  # The VTK module HemiRad::Filters, built once, wrapped for Python and
  # exposed by the plugin.
  vtk_module_scan(
    MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/filters/vtk.module"
    REQUEST_MODULES HemiRad::Filters
    PROVIDES_MODULES hemirad_modules
    ENABLE_TESTS OFF)
  vtk_module_build(
    MODULES ${hemirad_modules}
    INSTALL_EXPORT HemiRad
    INSTALL_HEADERS OFF
    LIBRARY_DESTINATION "lib"
    CMAKE_DESTINATION "lib/cmake/hemirad")
  vtk_module_wrap_python(
    MODULES ${hemirad_modules}
    TARGET HemiRad::PythonModules
    PYTHON_PACKAGE "hemirad"
    MODULE_DESTINATION "python"
    LIBRARY_DESTINATION "lib"
    INSTALL_HEADERS OFF
    BUILD_STATIC OFF)
  # The pure-Python part of the package sits beside the wrapped module.
  file(GLOB hemirad_py CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/python/hemirad/*.py")
  foreach(py IN LISTS hemirad_py)
    get_filename_component(name "${py}" NAME)
    configure_file("${py}" "${CMAKE_BINARY_DIR}/python/hemirad/${name}" COPYONLY)
  endforeach()

  # HemiRad::Representation: the plugin's unlit "Radiosity Surface"
  # representation (ParaView's rendering classes: in the plugin only, not
  # wrapped for Python).
  vtk_module_scan(
    MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/plugin/representation/vtk.module"
    REQUEST_MODULES HemiRad::Representation
    PROVIDES_MODULES hemirad_representation_modules
    ENABLE_TESTS OFF)
  vtk_module_build(
    MODULES ${hemirad_representation_modules}
    PACKAGE HemiRadRepresentation
    INSTALL_EXPORT HemiRadRepresentation
    INSTALL_HEADERS OFF
    LIBRARY_DESTINATION "lib"
    CMAKE_DESTINATION "lib/cmake/hemirad")

  paraview_plugin_scan(
    PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/plugin/paraview.plugin"
    PROVIDES_PLUGINS hemirad_plugins
    ENABLE_BY_DEFAULT ON
    HIDE_PLUGINS_FROM_CACHE ON)
  paraview_plugin_build(
    RUNTIME_DESTINATION "bin"
    LIBRARY_DESTINATION "lib"
    LIBRARY_SUBDIRECTORY "paraview-5.11/plugins"
    PLUGINS ${hemirad_plugins})
  # Scripts and tests find the artefacts here instead of guessing paths.
  file(GENERATE OUTPUT "${CMAKE_BINARY_DIR}/hemirad_paths.txt"
    CONTENT "plugin=$<TARGET_FILE:HemiRad>\npython=${CMAKE_BINARY_DIR}/python\n")
endif()

if(HEMIRAD_BUILD_TESTING)
  enable_testing()
endif()
add_subdirectory(bench)
if(HEMIRAD_BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(HEMIRAD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
