# densus_analysis: coarse-graining, constitutive fits, scaling collapses, prediction, figures.
# densus-analyze: the command-line front end (one file per subcommand in cli/).
find_package(GSL REQUIRED)
find_package(ZLIB REQUIRED)  # LAMMPS dumps, plain or gzip (lib/lammps_dump.cpp)

add_library(densus_analysis STATIC
  profiles/run_reader.cpp
  profiles/lammps_dump.cpp
  profiles/lammps_run.cpp
  core/steady_state.cpp
  core/block_average.cpp
  profiles/slab_overlap.cpp
  profiles/line_stress.cpp
  profiles/velocity_fluctuation.cpp
  profiles/drag_length.cpp
  profiles/profiles.cpp
  profiles/profile_io.cpp
  profiles/profile_average.cpp
  lib/momentum_balance.cpp
  lib/points.cpp
  core/levmar.cpp
  lib/fit_laws.cpp
  core/text_io.cpp
  lib/results_io.cpp
  lib/collapse.cpp
  lib/predict.cpp
  lib/predict_bands.cpp
  lib/calibration_weighting.cpp
  lib/closure_calibration.cpp
  lib/closure_check.cpp
  lib/closure_weights.cpp
  lib/plot_gnuplot.cpp
  lib/figures.cpp
  lib/report.cpp)
target_include_directories(densus_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(densus_analysis PUBLIC densus_h5 Eigen3::Eigen GSL::gsl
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
