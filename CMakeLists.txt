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

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_subdirectory(core)

if(HEMIRAD_BUILD_TESTING)
  enable_testing()
endif()

if(HEMIRAD_BUILD_PARAVIEW)
  add_subdirectory(filters)
  add_subdirectory(plugin)
endif()

if(HEMIRAD_BUILD_TESTING)
  add_subdirectory(tests)
endif()
