# The stress corpus of issue #5 (label stress): generated awkward meshes
# through vtkHemisphereRadiosity with every strategy, and the invariants they
# must keep. Added from tests/python/CMakeLists.txt (needs pvpython).
set(stress_env
  "PYTHONPATH=${CMAKE_BINARY_DIR}/python:${CMAKE_SOURCE_DIR}/tests/python"
  "HEMIRAD_SOURCE=${CMAKE_SOURCE_DIR}" "HEMIRAD_BUILD=${CMAKE_BINARY_DIR}")

# name, script, timeout (s): each takes a few seconds to half a minute alone.
foreach(spec "corpus;test_corpus.py;300" "invariance;test_invariance.py;300"
             "unstructured;test_unstructured.py;300" "million;test_million.py;600")
  list(GET spec 0 name)
  list(GET spec 1 script)
  list(GET spec 2 timeout)
  add_test(NAME stress.${name}
    COMMAND ${HEMIRAD_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${script}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(stress.${name} PROPERTIES ENVIRONMENT "${stress_env}" LABELS stress
    TIMEOUT ${timeout})
endforeach()
