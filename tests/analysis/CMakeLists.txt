# Analysis tests: unit tests on synthetic data, plus CLI tests on synthetic and bad files. The
# unit tests mirror the stages of analysis/ (core/test_blocking.cpp tests analysis/core/).
set(DENSUS_ANALYSIS_TESTS profiles/test_profiles profiles/test_line_stress core/test_blocking
    laws/test_fit collapse/test_collapse predict/test_predict predict/test_predict_runs
    predict/test_predict_small_v1 predict/test_predict_small predict/test_predict_small_seeds
    collapse/test_closure_weights predict/test_calibration_weighting profiles/test_errors
    output/test_figures output/test_prediction_results predict/test_nonlocal
    predict/test_predict_walls predict/test_predict_walls_pipeline predict/test_wall_balance
    profiles/test_profile_sums profiles/test_profiles_walls)
foreach(path ${DENSUS_ANALYSIS_TESTS})
  get_filename_component(t ${path} NAME)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${path}.cpp)
    add_executable(${t} ${path}.cpp)
    target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${t} PRIVATE densus_analysis GTest::gtest_main densus_warnings)
    target_compile_definitions(${t} PRIVATE
      DENSUS_ISSUE11_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data/issue11"
      DENSUS_SMALL_V1_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data/small_v1"
      DENSUS_SMALL_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data/small"
      DENSUS_SMALL_SEEDS_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data/small_seeds")
    gtest_discover_tests(${t})
  endif()
endforeach()

# The stages of analysis/ include only those below them; the second test shows that the check
# fails on a stage that includes upwards, a sibling, or a header without its stage folder.
add_test(NAME analysis_layering COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR}/analysis
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
set_tests_properties(analysis_layering PROPERTIES PASS_REGULAR_EXPRESSION "analysis layering ok"
  FAIL_REGULAR_EXPRESSION "layering broken")
add_test(NAME analysis_layering_detects COMMAND ${CMAKE_COMMAND}
  -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/data/layers_broken
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
set_tests_properties(analysis_layering_detects PROPERTIES PASS_REGULAR_EXPRESSION
  "core/upward.hpp includes profiles/profiles.hpp: core/ may include only core.*laws/bare.hpp includes .points.hpp. without its stage folder.*predict/sibling.hpp includes collapse/relations.hpp")

# CLI: a synthetic run, a foreign file, a truncated file, bad options.
add_executable(make_synthetic_run make_synthetic_run.cpp)
target_include_directories(make_synthetic_run PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(make_synthetic_run PRIVATE densus_analysis densus_warnings)
set(CLI_DIR ${CMAKE_CURRENT_BINARY_DIR}/cli)
# Made here, not only by analysis_cli_setup: the tests on committed data (small_v1, small) write
# there without that fixture, and in a fresh build one of them may run first.
file(MAKE_DIRECTORY ${CLI_DIR})
add_test(NAME analysis_cli_setup COMMAND make_synthetic_run ${CLI_DIR})
set_tests_properties(analysis_cli_setup PROPERTIES FIXTURES_SETUP analysis_cli)
macro(cli_test name regex)
  add_test(NAME analysis_cli_${name} COMMAND densus-analyze ${ARGN})
  set_tests_properties(analysis_cli_${name} PROPERTIES FIXTURES_REQUIRED analysis_cli
    PASS_REGULAR_EXPRESSION "${regex}")
endmacro()
cli_test(profiles "wrote .*sinus.profiles.h5" profiles ${CLI_DIR}/sinus.h5
  -o ${CLI_DIR}/sinus.profiles.h5 --csv ${CLI_DIR}/sinus.csv)
cli_test(homogeneous "J = " profiles ${CLI_DIR}/shear.h5 -o ${CLI_DIR}/shear.profiles.h5)
# A sinusoidal run's summary: the migration and max |mu| from the profiles, no box mu or J
# (sigma_xy changes sign across the box).
cli_test(summary_sinusoidal "no box mu or J: sinusoidal flow.*\nprofiles: migration: phi [0-9.]+ in the quarter of the bins sheared least, [0-9.]+ in the quarter sheared most: contrast [-+][0-9.]+ .*max \\|mu\\| = "
  profiles ${CLI_DIR}/sinus.h5 -o ${CLI_DIR}/sinus_summary.profiles.h5)
set_tests_properties(analysis_cli_summary_sinusoidal PROPERTIES FAIL_REGULAR_EXPRESSION
  "mu = |J = ")
cli_test(plot_rheology "wrote .*shear_rheology.svg" plot rheology ${CLI_DIR}/shear.h5
  -o ${CLI_DIR}/shear_rheology)
cli_test(foreign "not an HDF5 file" profiles ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
cli_test(foreign_h5 "not an H5MD run file" profiles ${CLI_DIR}/foreign.h5)
cli_test(truncated "not an HDF5 file \\(or is truncated\\)|damaged|truncated" profiles
  ${CLI_DIR}/truncated.h5)
cli_test(missing_group "/particles/all/stress missing" profiles ${CLI_DIR}/nostress.h5)
cli_test(empty "holds no complete snapshot|no particles" profiles ${CLI_DIR}/empty.h5)
cli_test(bad_bin_width "bin_width = -1 is out of range; allowed: 0 < bin_width <= Ly" profiles
  ${CLI_DIR}/sinus.h5 --bin-width -1)
cli_test(bad_bin_width_big "bin_width = 1000 is out of range" profiles ${CLI_DIR}/sinus.h5
  --bin-width 1000)
# A value that is not a number says so (not "out of range", not CLI11's "Could not convert").
cli_test(bad_bin_width_text "--bin-width = abc is not a number" profiles ${CLI_DIR}/sinus.h5
  --bin-width abc)
cli_test(bad_stride_text "--stride: 2.5 is not an integer; allowed: an integer in" profiles
  ${CLI_DIR}/sinus.h5 --stride 2.5)
cli_test(bad_delta_text "--delta = x1 is not a number" profiles ${CLI_DIR}/sinus.h5 --delta x1)
cli_test(bad_pressure "--pressure: bogus not in|pressure" profiles ${CLI_DIR}/sinus.h5
  --pressure bogus)
cli_test(missing_file "file not found|does not exist" profiles ${CLI_DIR}/nope.h5)
# several runs of one state point: their average (a profile file and a run file may be mixed)
cli_test(profiles_average "mean of 2 runs" profiles ${CLI_DIR}/sinus.profiles.h5
  ${CLI_DIR}/sinus.h5 -o ${CLI_DIR}/sinus_avg.h5 --csv ${CLI_DIR}/sinus_avg.csv)
set_tests_properties(analysis_cli_profiles_average PROPERTIES DEPENDS analysis_cli_profiles)
cli_test(profiles_average_twice "sinus.h5 is given twice" profiles ${CLI_DIR}/sinus.h5
  ${CLI_DIR}/sinus.h5)
cli_test(profiles_average_mismatch "cannot be averaged with .*flow simple_shear against sinusoidal"
  profiles ${CLI_DIR}/sinus.h5 ${CLI_DIR}/shear.h5)

# fit -> collapse -> predict -> plot/report on synthetic state points
cli_test(fit "wrote .*fit.\\{h5,json,txt\\}" fit ${CLI_DIR}/points.csv -o ${CLI_DIR}/fit)
cli_test(collapse "optimised weights" collapse ${CLI_DIR}/points.csv -o ${CLI_DIR}/collapse
  --bootstrap 10)
set_tests_properties(analysis_cli_fit analysis_cli_collapse PROPERTIES
  FIXTURES_SETUP analysis_results)
macro(cli_result_test name regex)
  cli_test(${name} "${regex}" ${ARGN})
  set_tests_properties(analysis_cli_${name} PROPERTIES FIXTURES_REQUIRED "analysis_cli;analysis_results")
endmacro()
# The synthetic homogeneous points follow another F1 law than the inhomogeneous ones, so the
# calibration that adds them (with-homogeneous, the default) leaves this closure unphysical;
# the fixture uses the IH bins alone. A refused prediction must fail the test (a pass
# expression alone would ignore the exit status and leave the report test without input).
cli_result_test(predict "prediction: sinusoidal flow.*max \\|residual\\| = " predict --relations ${CLI_DIR}/collapse.h5
  --kappa 0.05 --Ly 100 --phi-bar 0.58 --closure f1a --calibration-weights bins
  -o ${CLI_DIR}/prediction)
set_tests_properties(analysis_cli_predict PROPERTIES FIXTURES_SETUP analysis_prediction
  FAIL_REGULAR_EXPRESSION "densus-analyze: error")
cli_result_test(predict_bad_phi "phi_bar = 0.7 is out of range" predict --relations
  ${CLI_DIR}/collapse.h5 --kappa 0.05 --Ly 100 --phi-bar 0.7)
cli_result_test(predict_wrong_file "is not a collapse result" predict --relations
  ${CLI_DIR}/fit.h5 --kappa 0.05 --Ly 100 --phi-bar 0.58)
# wall-bounded gaps: plane Couette solves to the uniform state (max |residual| at rounding);
# a gap outside the box is refused naming the option
cli_result_test(predict_couette_walls "prediction: couette flow.*wall shear stresses" predict
  --relations ${CLI_DIR}/collapse.h5 --walls 4.2 35.8 --wall-flow couette --wall-velocity -0.05
  0.05 --Ly 40 --phi-bar 0.58 --nbins 32 --closure f1a --calibration-weights bins --bands 0
  -o ${CLI_DIR}/prediction_couette)
cli_result_test(predict_walls_outside_box "--walls Y1 .top of the gap. = 50 is out of range"
  predict --relations ${CLI_DIR}/collapse.h5 --walls 4 50 --wall-flow couette --wall-velocity
  -0.05 0.05 --Ly 40 --phi-bar 0.58)
# a Navier slip length: said in the text; a negative one refused by the option's range
cli_result_test(predict_couette_slip "Navier slip length 0.5 at 0 into the gap" predict
  --relations ${CLI_DIR}/collapse.h5 --walls 4.2 35.8 --wall-flow couette --wall-velocity -0.05
  0.05 --Ly 40 --phi-bar 0.58 --nbins 32 --closure f1a --calibration-weights bins --bands 0
  --slip-length 0.5 -o ${CLI_DIR}/prediction_couette_slip)
cli_result_test(predict_negative_slip "--slip-length.*0 <= b <= 1e6" predict --relations
  ${CLI_DIR}/collapse.h5 --walls 4.2 35.8 --wall-flow couette --wall-velocity -0.05 0.05 --Ly 40
  --phi-bar 0.58 --slip-length -1)
cli_result_test(plot_collapse "wrote .*collapse_fig.svg" plot collapse ${CLI_DIR}/collapse.h5
  -o ${CLI_DIR}/collapse_fig)
cli_result_test(report "wrote .*report.md" report --fit ${CLI_DIR}/fit.h5 --collapse
  ${CLI_DIR}/collapse.h5 --prediction ${CLI_DIR}/prediction.h5 --profiles
  ${CLI_DIR}/sinus.profiles.h5 -o ${CLI_DIR}/report)
set_tests_properties(analysis_cli_report PROPERTIES
  FIXTURES_REQUIRED "analysis_cli;analysis_results;analysis_prediction" DEPENDS analysis_cli_profiles)
cli_test(bad_csv "needs columns phi, J, mu, Theta_s" fit ${CLI_DIR}/bad.csv)
cli_test(fit_not_profile "not an HDF5 file|not a profile file" fit ${CLI_DIR}/foreign.h5)

# Collapse and predict end to end on committed data: the reduced-scale study's spheres (mu_p 0.2) predict
# the held-out runs with both weights (calibrated closure), and a 300-particle set (data/issue11)
# predicts its Kolmogorov run with the F1b closure (it did not converge)
set(I11 ${CMAKE_CURRENT_SOURCE_DIR}/data/issue11)
set(SV1 ${CMAKE_CURRENT_SOURCE_DIR}/data/small_v1)
add_test(NAME analysis_cli_collapse_small_v1 COMMAND densus-analyze collapse
  ${SV1}/spheres_mup0.2_points.csv -o ${CLI_DIR}/sv1 --system spheres --bootstrap 4)
add_test(NAME analysis_cli_collapse_small_v1_mup05 COMMAND densus-analyze collapse
  ${SV1}/spheres_mup0.5_points.csv -o ${CLI_DIR}/sv1_05 --system spheres --bootstrap 4)
add_test(NAME analysis_cli_collapse_issue11 COMMAND densus-analyze collapse ${I11}/h0.45_prof.h5
  ${I11}/h0.52_prof.h5 ${I11}/h0.56_prof.h5 ${I11}/h0.58_prof.h5 ${I11}/k055_prof.h5
  -o ${CLI_DIR}/i11 --system spheres --bootstrap 4)
set_tests_properties(analysis_cli_collapse_small_v1 analysis_cli_collapse_small_v1_mup05
  analysis_cli_collapse_issue11 PROPERTIES
  FIXTURES_SETUP analysis_issue11)
macro(study_data_test name regex)
  add_test(NAME analysis_cli_${name} COMMAND densus-analyze ${ARGN})
  set_tests_properties(analysis_cli_${name} PROPERTIES FIXTURES_REQUIRED analysis_issue11
    PASS_REGULAR_EXPRESSION "${regex}")
endmacro()
study_data_test(predict_small_v1_kolmogorov
  "closure calibrated on 72 IH points.*measured bins inside the band" predict
  --relations ${CLI_DIR}/sv1.h5 --measured ${SV1}/KOL_phi0.580_k0.030.h5 --bands 8
  -o ${CLI_DIR}/sv1_kol)
study_data_test(predict_small_v1_two_harmonic "prediction: tabulated flow" predict
  --relations ${CLI_DIR}/sv1.h5 --measured ${SV1}/TH_phi0.560_k0.026_0.006.h5
  --table ${SV1}/TH_flow.csv --Ly 24 --bands 0 -o ${CLI_DIR}/sv1_th)
study_data_test(predict_small_v1_optimum "prediction: sinusoidal flow.*measured P" predict
  --relations ${CLI_DIR}/sv1.h5 --measured ${SV1}/KOL_phi0.580_k0.030.h5 --weights optimum
  --bands 0 -o ${CLI_DIR}/sv1_kol_opt)
study_data_test(predict_issue11_f1b "prediction: sinusoidal flow.*measured P" predict
  --relations ${CLI_DIR}/i11.h5 --measured ${I11}/k055_prof.h5 --closure f1b --bands 0
  -o ${CLI_DIR}/i11_f1b)
# The refusals and fall-backs below pin the calibration with one unit weight per bin
# (--calibration-weights bins), the calibration they were found with.
# mu_p 0.5, phi_bar 0.60 > phi_J^H: the auto blend's J(phi) has a maximum at the hand-over
study_data_test(predict_small_v1_auto_to_f1b "solved with the F1b closure alone.*measured P" predict
  --relations ${CLI_DIR}/sv1_05.h5 --measured ${SV1}/mup0.5_IH_phi0.600.h5 --bands 0
  --calibration-weights bins -o ${CLI_DIR}/sv1_05_060)

# the larger reduced-scale study (results/small): the held-out two-harmonic run converges (it
# did not: F3's jamming point on the densest bin ended the closure's range there), and with the
# optimised weights the denser spheres run is refused with the reason (the F1b closure folds)
set(SM ${CMAKE_CURRENT_SOURCE_DIR}/data/small)
add_test(NAME analysis_cli_collapse_small COMMAND densus-analyze collapse
  ${SM}/spheres_mup0.2_points.csv -o ${CLI_DIR}/sm --system spheres --bootstrap 4)
set_tests_properties(analysis_cli_collapse_small PROPERTIES FIXTURES_SETUP analysis_small)
macro(small_test name regex)
  add_test(NAME analysis_cli_${name} COMMAND densus-analyze ${ARGN})
  set_tests_properties(analysis_cli_${name} PROPERTIES FIXTURES_REQUIRED analysis_small
    PASS_REGULAR_EXPRESSION "${regex}")
endmacro()
small_test(predict_small_two_harmonic "prediction: tabulated flow.*measured P" predict
  --relations ${CLI_DIR}/sm.h5 --measured ${SM}/TH_phi0.575_k0.044_0.008.h5
  --table ${SM}/TH_flow.csv --Ly 40 --bands 0 --calibration-weights bins -o ${CLI_DIR}/sm_th)
# (refused as folded until the calibration kept J(phi) falling above the data: converges now)
small_test(predict_small_ih060_optimum "prediction: sinusoidal flow.*measured P" predict
  --relations ${CLI_DIR}/sm.h5 --measured ${SM}/IH_phi0.600.h5 --weights optimum --bands 0
  -o ${CLI_DIR}/sm_ih060)

# the study with two seeds per state point (results/small, seed-averaged profiles): the held-out
# two-harmonic run (paper weights) has no solution on bins of a and one on bins of 2a, which the
# refusal says; with --nbins 20 it converges against the measured profile averaged in pairs
set(SS ${CMAKE_CURRENT_SOURCE_DIR}/data/small_seeds)
add_test(NAME analysis_cli_collapse_small_seeds COMMAND densus-analyze collapse
  ${SS}/spheres_mup0.2_points.csv -o ${CLI_DIR}/ss --system spheres --bootstrap 4)
# collapse reports the free optimum, why it was moved and what the constraint costs
set_tests_properties(analysis_cli_collapse_small_seeds PROPERTIES FIXTURES_SETUP
  analysis_small_seeds PASS_REGULAR_EXPRESSION
  "free optimum \\(r = 0.2536, s = 1.0731\\) folds the F1b closure; constrained: r = 0.389[0-9] \\(S = 1.10x S_min\\), s = 0.99[0-9]+ \\(S = 1.14x S_min\\)")
macro(small_seeds_test name regex)
  add_test(NAME analysis_cli_${name} COMMAND densus-analyze ${ARGN})
  set_tests_properties(analysis_cli_${name} PROPERTIES FIXTURES_REQUIRED analysis_small_seeds
    PASS_REGULAR_EXPRESSION "${regex}")
endmacro()
small_seeds_test(predict_small_seeds_two_harmonic
  "did not converge.*on bins twice as wide the balance has a solution.*--nbins 20" predict
  --relations ${CLI_DIR}/ss.h5 --measured ${SS}/TH_phi0.575_k0.044_0.008.h5
  --table ${SS}/TH_flow.csv --Ly 40 --bands 0 --calibration-weights bins -o ${CLI_DIR}/ss_th)
small_seeds_test(predict_small_seeds_two_harmonic_2a
  "max \\|residual\\| = [0-9.e-]+ after.*averaged over groups of 2 bins.*measured P" predict
  --relations ${CLI_DIR}/ss.h5 --measured ${SS}/TH_phi0.575_k0.044_0.008.h5
  --table ${SS}/TH_flow.csv --Ly 40 --nbins 20 --bands 0 -o ${CLI_DIR}/ss_th_2a)
# the nonlocal Theta_s: xi fitted on a training profile and reported; a negative xi and a phi_J^IH
# outside its range are refused naming the option and the range
small_seeds_test(predict_nonlocal_xi_fit
  "Theta_s closure: [a-z]+.*fitted on 1 training runs, 40 bins: xi = [0-9.e-]+ .- [0-9.e-]+, per run"
  predict --relations ${CLI_DIR}/ss.h5 --measured ${SS}/IH_phi0.600.h5 --xi-fit
  ${SS}/IH_phi0.600.h5 --bands 0 -o ${CLI_DIR}/ss_nonlocal)
small_seeds_test(predict_negative_xi "--xi: -1 is out of range; allowed: 0 <= xi" predict
  --relations ${CLI_DIR}/ss.h5 --measured ${SS}/IH_phi0.600.h5 --xi -1 -o ${CLI_DIR}/ss_bad_xi)
small_seeds_test(predict_bad_phi_JIH "--phi-JIH: 0.8 is out of range; allowed: 0.5 <= phi_J\\^IH < 0.74"
  predict --relations ${CLI_DIR}/ss.h5 --measured ${SS}/IH_phi0.600.h5 --phi-JIH 0.8
  -o ${CLI_DIR}/ss_bad_jam)
small_seeds_test(predict_fixed_phi_JIH
  "phi_J.IH of F1b and F3 fixed at 0.64 .--phi-JIH.; [0-9]+ IH points at or above it.*measured P"
  predict --relations ${CLI_DIR}/ss.h5 --measured ${SS}/IH_phi0.600.h5 --phi-JIH 0.64 --bands 0
  -o ${CLI_DIR}/ss_jam)
small_seeds_test(predict_nbins_not_dividing "--nbins 30 does not divide the 40 bins" predict
  --relations ${CLI_DIR}/ss.h5 --measured ${SS}/IH_phi0.600.h5 --nbins 30 --bands 0
  -o ${CLI_DIR}/ss_30)
# the relations' own optimised weights (optimum-free): the F1b closure folds at J_hi, its J has
# a minimum above phi_bar; refused, with the coarser bins that solve
small_seeds_test(predict_small_seeds_two_harmonic_optimum
  "closure's J has a minimum.*rises beyond it.*folds at the F2 break J_hi.*on bins twice as wide the balance has a solution"
  predict --relations ${CLI_DIR}/ss.h5 --measured ${SS}/TH_phi0.575_k0.044_0.008.h5
  --table ${SS}/TH_flow.csv --Ly 40 --weights optimum-free --bands 0 --calibration-weights bins
  -o ${CLI_DIR}/ss_th_opt)
# optimised weights kept where the F1b closure is invertible (closure_weights.hpp): the nearly
# jammed run (refused as folded with the free optimum, max residual 0.22) and the held-out
# two-harmonic run on bins of 2a converge
small_seeds_test(predict_small_seeds_ih060_optimum "prediction: sinusoidal flow.*measured P"
  predict --relations ${CLI_DIR}/ss.h5 --measured ${SS}/IH_phi0.600.h5 --weights optimum
  --bands 0 -o ${CLI_DIR}/ss_ih060_opt)
small_seeds_test(predict_small_seeds_ih060_optimum_free "did not converge"
  predict --relations ${CLI_DIR}/ss.h5 --measured ${SS}/IH_phi0.600.h5 --weights optimum-free
  --bands 0 -o ${CLI_DIR}/ss_ih060_free)
small_seeds_test(predict_small_seeds_two_harmonic_optimum_2a
  "max \\|residual\\| = [0-9.e-]+ after.*averaged over groups of 2 bins.*measured P" predict
  --relations ${CLI_DIR}/ss.h5 --measured ${SS}/TH_phi0.575_k0.044_0.008.h5
  --table ${SS}/TH_flow.csv --Ly 40 --nbins 20 --weights optimum --bands 0
  -o ${CLI_DIR}/ss_th_opt_2a)
# rods: the held-out Kolmogorov run, refused with the free optimum ("the closure cannot carry
# the flow", max residual 0.061), converges with the constrained weights
add_test(NAME analysis_cli_collapse_small_seeds_rods COMMAND densus-analyze collapse
  ${SS}/rods_ar1.5_points.csv -o ${CLI_DIR}/ss_rods --system rods --bootstrap 4)
set_tests_properties(analysis_cli_collapse_small_seeds_rods PROPERTIES FIXTURES_SETUP
  analysis_small_seeds_rods)
macro(small_seeds_rods_test name regex)
  add_test(NAME analysis_cli_${name} COMMAND densus-analyze ${ARGN})
  set_tests_properties(analysis_cli_${name} PROPERTIES FIXTURES_REQUIRED
    analysis_small_seeds_rods PASS_REGULAR_EXPRESSION "${regex}")
endmacro()
small_seeds_rods_test(predict_small_seeds_rods_kol_optimum "prediction: sinusoidal flow.*measured P"
  predict --relations ${CLI_DIR}/ss_rods.h5 --measured ${SS}/rods_KOL_phi0.580_k0.048.h5
  --weights optimum --bands 0 -o ${CLI_DIR}/ss_rods_kol_opt)
small_seeds_rods_test(predict_small_seeds_rods_kol_optimum_free "the closure cannot carry the flow"
  predict --relations ${CLI_DIR}/ss_rods.h5 --measured ${SS}/rods_KOL_phi0.580_k0.048.h5
  --weights optimum-free --bands 0 --calibration-weights bins -o ${CLI_DIR}/ss_rods_kol_free)

# LAMMPS runs (docs/ANALYSIS.md): the dump reader on hand-written dumps, and end to end with
# Debian's LAMMPS from a densus state (skipped when lmp is missing)
find_package(ZLIB REQUIRED)  # the test writes a gzip dump
add_executable(test_lammps_dump profiles/test_lammps_dump.cpp)
target_link_libraries(test_lammps_dump PRIVATE densus_analysis GTest::gtest_main densus_warnings
  ZLIB::ZLIB)
gtest_discover_tests(test_lammps_dump PROPERTIES LABELS lammps)
add_test(NAME analysis_lammps_profiles
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/lammps_profiles.py
    --analyze $<TARGET_FILE:densus-analyze> --work ${CMAKE_CURRENT_BINARY_DIR}/lammps_profiles)
set_tests_properties(analysis_lammps_profiles PROPERTIES LABELS lammps SKIP_RETURN_CODE 77
  TIMEOUT 300
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;OMP_NUM_THREADS=1")

# The momentum balance's l_d from the radii and the measured-balance check (balance).
add_executable(test_drag_length predict/test_drag_length.cpp)
target_link_libraries(test_drag_length PRIVATE densus_analysis GTest::gtest_main densus_warnings)
gtest_discover_tests(test_drag_length)
# balance on the committed profiles of the reduced-scale study: the measured stress gradient
# and drag balance with the fitted l_d near the radii's (spheres 1.56; rods AR 1.5: 27/32 =
# 0.84); these profile files predate /@drag_length, which the line says
function(balance_test name regex)
  add_test(NAME analysis_cli_balance_${name} COMMAND densus-analyze balance ${ARGN})
  set_tests_properties(analysis_cli_balance_${name} PROPERTIES
    PASS_REGULAR_EXPRESSION "${regex}")
endfunction()
set(BAL_SPHERES "l_d fitted 1[.](4[5-9]|5[0-9]|6[0-4])[0-9]* [+]- 0[.][01][0-9]*")
set(BAL_RODS "l_d fitted 0[.](8|9)[0-9]* [+]- 0[.]0[0-9]*")
balance_test(small_seeds_ih060 "${BAL_SPHERES}.*derived unknown [(]not recorded[)]"
  ${SS}/IH_phi0.600.h5 -o ${CLI_DIR}/bal_ss_ih060)
balance_test(small_seeds_th "${BAL_SPHERES}" ${SS}/TH_phi0.575_k0.044_0.008.h5
  --table ${SS}/TH_flow.csv -o ${CLI_DIR}/bal_ss_th)
balance_test(small_seeds_rods_ih061 "${BAL_RODS}" ${SS}/rods_IH_phi0.610.h5
  -o ${CLI_DIR}/bal_ss_rods_ih061)
balance_test(small_seeds_rods_kol "${BAL_RODS}" ${SS}/rods_KOL_phi0.580_k0.048.h5
  -o ${CLI_DIR}/bal_ss_rods_kol)
balance_test(small_ih060 "${BAL_SPHERES}" ${SM}/IH_phi0.600.h5 -o ${CLI_DIR}/bal_sm_ih060)
balance_test(small_th "${BAL_SPHERES}" ${SM}/TH_phi0.575_k0.044_0.008.h5
  --table ${SM}/TH_flow.csv -o ${CLI_DIR}/bal_sm_th)
balance_test(small_rods "${BAL_RODS}" ${SM}/rods_IH_phi0.610.h5 -o ${CLI_DIR}/bal_sm_rods)
balance_test(small_v1_kol "${BAL_SPHERES}" ${SV1}/KOL_phi0.580_k0.030.h5
  -o ${CLI_DIR}/bal_sv1_kol)
balance_test(small_v1_th "${BAL_SPHERES}" ${SV1}/TH_phi0.560_k0.026_0.006.h5
  --table ${SV1}/TH_flow.csv -o ${CLI_DIR}/bal_sv1_th)
balance_test(small_v1_mup05_ih056 "${BAL_SPHERES}" ${SV1}/mup0.5_IH_phi0.560.h5
  -o ${CLI_DIR}/bal_sv1_05_056)
balance_test(small_v1_rods "${BAL_RODS}" ${SV1}/rods_IH_phi0.580.h5 -o ${CLI_DIR}/bal_sv1_rods)
# refusals: a homogeneous run, a tabulated flow without its table
balance_test(homogeneous "homogeneous run [(]simple shear[)]: no stress gradient"
  ${I11}/h0.45_prof.h5 -o ${CLI_DIR}/bal_h045)
balance_test(no_table "tabulated flow, which profile files do not store: give --table"
  ${SS}/TH_phi0.575_k0.044_0.008.h5 -o ${CLI_DIR}/bal_no_table)
# a freshly profiled run records l_d from its radii (0.5: l_d = 0.25), and profiles prints the
# balance line
cli_test(balance_derived "derived 0[.]25 [(]radii[)]" balance ${CLI_DIR}/sinus.profiles.h5
  -o ${CLI_DIR}/bal_sinus)
set_tests_properties(analysis_cli_balance_derived PROPERTIES DEPENDS analysis_cli_profiles)
cli_test(profiles_balance_line "balance: l_d fitted .* derived 0[.]25 [(]radii[)]" profiles
  ${CLI_DIR}/sinus.h5 -o ${CLI_DIR}/sinus_bal.profiles.h5)
# the figure of the balance is the walls' (a periodic run is refused; wall-bounded runs:
# tests/python/test_wall_balance.py)
cli_test(balance_plot_periodic "balance --plot: .*sinus.profiles.h5 is not a wall-bounded run"
  balance ${CLI_DIR}/sinus.profiles.h5 --plot -o ${CLI_DIR}/bal_sinus_plot)
set_tests_properties(analysis_cli_balance_plot_periodic PROPERTIES DEPENDS analysis_cli_profiles)
# predict: l_d from --drag-length, else the relations', else --measured's, else 1 with a warning
study_data_test(predict_drag_length_default
  "momentum balance: l_d = 1 [(]default of the paper's Eq[.] 22"
  predict --relations ${CLI_DIR}/i11.h5 --measured ${I11}/k055_prof.h5 --closure f1b --bands 0
  -o ${CLI_DIR}/i11_f1b_ld1)
study_data_test(predict_drag_length_option "momentum balance: l_d = 1[.]56 [(]--drag-length[)]"
  predict --relations ${CLI_DIR}/i11.h5 --measured ${I11}/k055_prof.h5 --closure f1b --bands 0
  --drag-length 1.56 -o ${CLI_DIR}/i11_f1b_ld156)

# docs/reproduction/relations: the README's prediction of a tabulated three-harmonic U(y) in a box
# of Ly = 60 (never simulated) from the committed relations, and the closure-vs-data table.
set(REL ${CMAKE_SOURCE_DIR}/docs/reproduction/relations)
cli_test(predict_relations_three_harmonic
  "prediction: tabulated flow, phi_bar = 0.55, 30 bins.*P = 0[.]0[5-9].*with-homogeneous weights.*closure against the measured points.*largest miss a factor"
  predict --relations ${REL}/spheres_mup0.2.h5 --table ${REL}/U_three_harmonic_Ly60.csv --Ly 60
  --phi-bar 0.55 --nbins 30 --drag-length 1.56 -o ${CLI_DIR}/rel_u3)
cli_test(predict_calibration_weights_bad "calibration-weights.*uniform" predict
  --relations ${REL}/spheres_mup0.2.h5 --phi-bar 0.55 --kappa 0.05 --Ly 40
  --calibration-weights uniform)
# docs/reproduction/relations/<system>.h5 is the collapse of its points table: regenerated here,
# its values equal the study's committed collapse (results/collapse/<system>.json)
foreach(sys spheres_mup0.2 spheres_mup0.5 rods_ar1.5)
  if(sys MATCHES "^rods")
    set(kind rods)
  else()
    set(kind spheres)
  endif()
  add_test(NAME analysis_relations_regenerate_${sys}
    COMMAND bash -c "$<TARGET_FILE:densus-analyze> collapse ${REL}/${sys}_points.csv -o ${CLI_DIR}/rel_${sys} --system ${kind} --bootstrap 50 --phi overlap > /dev/null && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/compare_collapse_json.py ${CLI_DIR}/rel_${sys}.json ${CMAKE_SOURCE_DIR}/docs/reproduction/results/collapse/${sys}.json && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/compare_collapse_json.py ${CLI_DIR}/rel_${sys}.json ${REL}/${sys}.json")
  set_tests_properties(analysis_relations_regenerate_${sys} PROPERTIES
    PASS_REGULAR_EXPRESSION "collapse JSON equal.*collapse JSON equal")
endforeach()
