# The workflow on a real SLURM cluster (ctest -L slurm): a one-node cluster on localhost
# (munged, slurmctld, slurmd started and stopped by one_node_cluster.sh), the tiny study
# through workflow/profiles/slurm, a simulation cancelled with scancel and resumed on the
# rerun. Skipped (exit 77, with the reason) where SLURM or munge is not installed or the
# tests do not run as root (packages: tools/apt-packages.txt).
find_program(SNAKEMAKE snakemake)
if(NOT SNAKEMAKE)
  message(STATUS "snakemake not found: SLURM test skipped (apt-get install snakemake)")
  return()
endif()
add_test(NAME slurm_tiny_workflow
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/one_node_cluster.sh --limit 540
    bash ${CMAKE_CURRENT_SOURCE_DIR}/run_slurm.sh ${SNAKEMAKE} ${CMAKE_SOURCE_DIR}/workflow
      ${CMAKE_CURRENT_BINARY_DIR}/tiny ${CMAKE_BINARY_DIR}
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
# RUN_SERIAL: the node offers all CPUs of the machine to its jobs. TIMEOUT above --limit, so
# that the script stops its daemons itself.
set_tests_properties(slurm_tiny_workflow PROPERTIES LABELS slurm TIMEOUT 600
  SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
add_test(NAME slurm_jobs_script
  COMMAND /usr/bin/python3 -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm_jobs.py)
set_tests_properties(slurm_jobs_script PROPERTIES LABELS slurm)
