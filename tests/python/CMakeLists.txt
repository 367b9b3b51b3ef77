# pytest over the module, run through ctest so that one command runs every test.
add_test(NAME pytest_densus
  COMMAND /usr/bin/python3 -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(pytest_densus PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;DENSUS_BUILD=${CMAKE_BINARY_DIR};OMP_NUM_THREADS=1"
  LABELS python TIMEOUT 900)
