# densus_analysis: coarse-graining, constitutive fits, scaling collapses, prediction, figures.
# densus-analyze: the command-line front end (one file per subcommand in cli/, and helpers).
find_package(GSL REQUIRED)
find_package(ZLIB REQUIRED)  # LAMMPS dumps, plain or gzip (profiles/lammps_dump.cpp)

add_library(densus_analysis STATIC
  core/block_average.cpp core/levmar.cpp core/steady_state.cpp core/text_io.cpp
  profiles/accumulator.cpp profiles/compute_profiles.cpp profiles/drag_length.cpp
  profiles/lammps_dump.cpp profiles/lammps_run.cpp profiles/line_stress.cpp
  profiles/profile_average.cpp profiles/profile_io.cpp profiles/run_reader.cpp
  profiles/profile_sums.cpp profiles/velocity_fluctuation.cpp
  laws/f1b_invertibility.cpp laws/fit_laws.cpp laws/master_curves.cpp laws/points.cpp
  laws/resampling.cpp
  collapse/closure_weights.cpp collapse/optimiser.cpp collapse/relations.cpp
  predict/balance_system.cpp predict/calibration_parameters.cpp
  predict/calibration_weighting.cpp predict/closure.cpp
  predict/closure_calibration.cpp predict/closure_check.cpp predict/closure_options.cpp
  predict/diagnosis.cpp predict/momentum_balance.cpp predict/nonlocal.cpp predict/pipeline.cpp
  predict/pipeline_inputs.cpp predict/predict.cpp predict/predict_bands.cpp
  predict/pipeline_walls.cpp predict/wall_gap.cpp
  output/collapse_results.cpp output/figure_collapse.cpp output/figure_laws.cpp
  output/figure_parts.cpp output/figure_prediction.cpp output/figure_profiles.cpp
  output/fit_results.cpp output/plot_gnuplot.cpp output/prediction_results.cpp
  output/prediction_walls.cpp output/report.cpp)
target_include_directories(densus_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(densus_analysis PUBLIC densus_h5 densus_params densus_profile Eigen3::Eigen GSL::gsl
  PRIVATE densus_warnings ZLIB::ZLIB)

add_executable(densus-analyze
  cli/main.cpp
  cli/cmd_profiles.cpp
  cli/cmd_fit.cpp
  cli/cmd_collapse.cpp
  cli/cmd_predict.cpp
  cli/cmd_balance.cpp
  cli/cmd_plot.cpp
  cli/cmd_report.cpp)
target_link_libraries(densus-analyze PRIVATE densus_analysis densus_warnings)
