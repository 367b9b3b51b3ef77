# Tests of yade-pkg under the real `yade` binary (Debian's yade, tools/apt-packages.txt):
# each script runs headless (`yade -n -x`, one thread) and exits 0 only when its checks pass.
find_program(YADE_EXECUTABLE yade)
set(_yade_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python:${CMAKE_SOURCE_DIR}/yade-pkg;DENSUS_BUILD=${CMAKE_BINARY_DIR};OMP_NUM_THREADS=1")
# YADE-independent parts of the package (forces on arrays), with the plain interpreter.
add_test(NAME yade_pkg_forces
  COMMAND /usr/bin/python3 -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/test_forces.py
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(yade_pkg_forces PROPERTIES ENVIRONMENT "${_yade_env}" LABELS yade TIMEOUT 300)
if(NOT YADE_EXECUTABLE)
  message(WARNING "yade not found: the yade-pkg tests under yade are left out (apt-get install yade)")
  return()
endif()
foreach(t lubrication_pair drag_relaxation sheared_boundary round_trip implicit_squeeze
    implicit_clump walls wall_stresses)
  add_test(NAME yade_${t}
    COMMAND ${YADE_EXECUTABLE} -n -j1 -x ${CMAKE_CURRENT_SOURCE_DIR}/test_${t}.py
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(yade_${t} PROPERTIES ENVIRONMENT "${_yade_env}" LABELS yade TIMEOUT 300
    FAIL_REGULAR_EXPRESSION "Traceback")
endforeach()
# The example script end to end: a tiny YADE run writes the densus layout, densus-analyze
# reads it; bad options exit 2 with a one-line error.
add_test(NAME yade_example_script
  COMMAND /usr/bin/python3 -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/test_example_script.py
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(yade_example_script PROPERTIES ENVIRONMENT "${_yade_env}" LABELS yade
  TIMEOUT 600)
# yade-pkg/examples/couette_walls.py end to end at a tiny size: Couette flow between two
# moving YADE walls, read by densus-analyze profiles, monotonic velocity profile.
add_test(NAME yade_couette_walls
  COMMAND /usr/bin/python3 -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/test_couette_walls.py
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(yade_couette_walls PROPERTIES ENVIRONMENT "${_yade_env}" LABELS yade
  TIMEOUT 300)
