# ParaView test: pvbatch (offscreen through xvfb-run) opens the .xdmf of a short sphere run and
# of a rod run and is checked against the .h5; skipped (exit 77) when pvbatch is not installed.
add_test(NAME paraview_xdmf
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_paraview.py
          ${CMAKE_CURRENT_BINARY_DIR}/out
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(paraview_xdmf PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;OMP_NUM_THREADS=1"
  SKIP_RETURN_CODE 77 LABELS paraview TIMEOUT 600)
