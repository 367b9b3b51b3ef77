# The study workflow (workflow/): dry runs of every config, the helper scripts, and the tiny
# config end to end (every rule on minute-sized runs, then a partial rerun).
find_program(SNAKEMAKE snakemake)
if(NOT SNAKEMAKE)
  message(STATUS "snakemake not found: workflow tests skipped (apt-get install snakemake)")
  return()
endif()
set(WF ${CMAKE_SOURCE_DIR}/workflow)
set(WF_BIN ${CMAKE_CURRENT_BINARY_DIR})
set(WF_PATHS analyze=${CMAKE_BINARY_DIR}/analysis/densus-analyze pythonpath=${CMAKE_BINARY_DIR}/python)
foreach(cfg tiny small paper paper_xs)
  add_test(NAME workflow_dry_run_${cfg}
    COMMAND ${SNAKEMAKE} --dry-run --cores 2 --snakefile ${WF}/Snakefile
      --configfile ${WF}/config/${cfg}.yaml --config ${WF_PATHS}
      --directory ${WF_BIN}/dry_${cfg})
  set_tests_properties(workflow_dry_run_${cfg} PROPERTIES LABELS workflow
    PASS_REGULAR_EXPRESSION "simulate +[0-9]+.*report +1")
endforeach()
# The paper config's header states the cost estimate that `snakemake -n` prints.
add_test(NAME workflow_paper_estimate
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_estimate.py ${SNAKEMAKE} ${WF}
    ${WF}/config/paper.yaml ${WF_BIN}/dry_estimate --config ${WF_PATHS})
set_tests_properties(workflow_paper_estimate PROPERTIES LABELS workflow)
# The SLURM profile: per-rule resources resolve (threads, memory, run time from N and strain).
add_test(NAME workflow_dry_run_paper_slurm
  COMMAND ${SNAKEMAKE} --dry-run --printshellcmds --profile ${WF}/profiles/slurm
    --snakefile ${WF}/Snakefile --configfile ${WF}/config/paper.yaml --config ${WF_PATHS}
    --directory ${WF_BIN}/dry_slurm)
set_tests_properties(workflow_dry_run_paper_slurm PROPERTIES LABELS workflow
  PASS_REGULAR_EXPRESSION "rule simulate:.*mem_mb=[0-9]+.*runtime=[0-9]+")
add_test(NAME workflow_bad_config
  COMMAND ${SNAKEMAKE} --dry-run --cores 1 --snakefile ${WF}/Snakefile
    --configfile ${WF}/config/tiny.yaml --config name=bad/name ${WF_PATHS}
    --directory ${WF_BIN}/dry_bad)
set_tests_properties(workflow_bad_config PROPERTIES LABELS workflow
  PASS_REGULAR_EXPRESSION "Error validating config file.*'bad/name' does not match")
# engine.seed (one seed) still works; engine.seed together with engine.seeds is refused
add_test(NAME workflow_one_seed
  COMMAND ${SNAKEMAKE} --dry-run --cores 1 --snakefile ${WF}/Snakefile
    --configfile ${CMAKE_CURRENT_SOURCE_DIR}/one_seed.yaml --config ${WF_PATHS}
    --directory ${WF_BIN}/dry_one_seed)
set_tests_properties(workflow_one_seed PROPERTIES LABELS workflow
  PASS_REGULAR_EXPRESSION "simulate +3 .*IH_phi0.550_s3.h5")
add_test(NAME workflow_seed_and_seeds
  COMMAND ${SNAKEMAKE} --dry-run --cores 1 --snakefile ${WF}/Snakefile
    --configfile ${WF}/config/tiny.yaml ${CMAKE_CURRENT_SOURCE_DIR}/seed_and_seeds.yaml
    --config ${WF_PATHS} --directory ${WF_BIN}/dry_seed_and_seeds)
set_tests_properties(workflow_seed_and_seeds PROPERTIES LABELS workflow
  PASS_REGULAR_EXPRESSION "give seeds \\(a list\\) or seed \\(one\\), not both")
# held-out runs in their own box, one driven by a tabulated U(y) file (unseen: profile)
add_test(NAME workflow_profile_flow
  COMMAND ${SNAKEMAKE} --dry-run --printshellcmds --cores 1 --snakefile ${WF}/Snakefile
    --configfile ${CMAKE_CURRENT_SOURCE_DIR}/profile_flow.yaml --config ${WF_PATHS}
    --directory ${WF_BIN}/dry_profile_flow)
set_tests_properties(workflow_profile_flow PROPERTIES LABELS workflow
  PASS_REGULAR_EXPRESSION "tabulated_flow.py --profile [^ ]*U_three_harmonic_Ly60.csv --Ly 60.*--profile [^ ]*TAB_phi0.550_U_three_harmonic_Ly60.txt --box 8 60 8.*predict --relations.*--table [^ ]*TAB_phi0.550_U_three_harmonic_Ly60.csv .*--Ly 60")
# a homogeneous series at imposed viscous numbers (pressure-imposed)
add_test(NAME workflow_viscous_number
  COMMAND ${SNAKEMAKE} --dry-run --printshellcmds --cores 1 --snakefile ${WF}/Snakefile
    --configfile ${CMAKE_CURRENT_SOURCE_DIR}/viscous_number.yaml --config ${WF_PATHS}
    --directory ${WF_BIN}/dry_viscous_number)
set_tests_properties(workflow_viscous_number PROPERTIES LABELS workflow
  PASS_REGULAR_EXPRESSION "(shear.py --phi 0.6 [^\n]*--pressure 10 --pressure-measure pressure[^\n]*HJ_J1.00e-03_s1.*shear.py --phi 0.605 [^\n]*--shear-rate 0.001 [^\n]*--pressure 10 --pressure-measure pressure[^\n]*HJ_J1.00e-04_s1|shear.py --phi 0.605 [^\n]*--shear-rate 0.001 [^\n]*--pressure 10 --pressure-measure pressure[^\n]*HJ_J1.00e-04_s1.*shear.py --phi 0.6 [^\n]*--pressure 10 --pressure-measure pressure[^\n]*HJ_J1.00e-03_s1)")
# predict's closure options from the config (analysis.xi: fit, analysis.phi_JIH)
add_test(NAME workflow_nonlocal_closure
  COMMAND ${SNAKEMAKE} --dry-run --printshellcmds --cores 1 --snakefile ${WF}/Snakefile
    --configfile ${CMAKE_CURRENT_SOURCE_DIR}/nonlocal_closure.yaml --config ${WF_PATHS}
    --directory ${WF_BIN}/dry_nonlocal_closure)
set_tests_properties(workflow_nonlocal_closure PROPERTIES LABELS workflow
  PASS_REGULAR_EXPRESSION "predict --relations [^\n]*KOL_phi0.520[^\n]*--xi-fit [^ ]*/average/spheres_mup0.2/IH_phi0.500.h5 [^ ]*/average/spheres_mup0.2/IH_phi0.550.h5 --phi-JIH 0.64 -o")
add_test(NAME workflow_scripts
  COMMAND /usr/bin/python3 -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/test_scripts.py
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(workflow_scripts PROPERTIES LABELS workflow
  ENVIRONMENT "DENSUS_WORKFLOW=${WF}")
add_test(NAME workflow_tiny
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_tiny.sh ${SNAKEMAKE} ${WF} ${WF_BIN}/tiny
    ${CMAKE_BINARY_DIR}
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(workflow_tiny PROPERTIES LABELS workflow TIMEOUT 900
  ENVIRONMENT "OMP_NUM_THREADS=1" RUN_SERIAL TRUE)
