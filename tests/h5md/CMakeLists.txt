# H5MD tests: the H5MD 1.1 layout of a run file (h5py), and MDAnalysis' H5MD reader on it
# (skipped, exit 77, when MDAnalysis is not installed).
foreach(mode layout mdanalysis)
  add_test(NAME h5md_${mode}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_h5md.py ${mode}
            ${CMAKE_CURRENT_BINARY_DIR}/${mode}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(h5md_${mode} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;OMP_NUM_THREADS=1"
    SKIP_RETURN_CODE 77 LABELS h5md TIMEOUT 300)
endforeach()
