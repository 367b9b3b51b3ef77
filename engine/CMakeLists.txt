# densus_engine: the DEM library (no Python, no globals).
add_library(densus_engine STATIC
  core/flow.cpp
  core/particles.cpp
  core/neighbour_list.cpp
  core/scene.cpp
  core/spatial_order.cpp
  core/walls.cpp
  core/tabulated_wall_flow.cpp
  forces/pair_forces.cpp
  forces/pair_batch.cpp
  forces/range_split.cpp
  forces/drag_engine.cpp
  integrate/velocity_verlet.cpp
  integrate/split_integrator.cpp
  integrate/lubrication_splitting.cpp
  integrate/pair_blocks.cpp
  integrate/pressure_control.cpp
  setup/packing.cpp
  setup/rod_packing.cpp
  setup/compression.cpp
  core/rod_geometry.cpp
  core/rigid_bodies.cpp
  bodies/rigid_body_integrator.cpp
  io/h5md_writer.cpp
  io/full_step_state.cpp
  io/profile_sampler.cpp
  io/profile_sums_series.cpp
  io/checkpoint.cpp
  io/checkpoint_writer.cpp
  core/sanity_check.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp
)
set(_version_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp)
add_custom_target(densus_version ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DPROJECT_VERSION=${PROJECT_VERSION}
          -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/core/version.cpp.in -DOUTPUT=${_version_cpp}
          -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${_version_cpp}
  COMMENT "densus version"
  VERBATIM)
add_dependencies(densus_engine densus_version)
target_include_directories(densus_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The pair loop's translation unit instantiates the generic loop (forces/pair_loop.hpp) for
# every set of built-in laws: with GCC's default unit-growth budget (40 %) the inliner stops
# short of small Eigen helpers there (an out-of-line Vec3 += in the contact kernel: +1.6 %
# instructions per explicit step).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(forces/pair_forces.cpp PROPERTIES
    COMPILE_OPTIONS "--param=inline-unit-growth=100")
endif()
find_package(GSL REQUIRED)
target_link_libraries(densus_engine PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX densus_h5 densus_params densus_profile GSL::gsl
  PRIVATE densus_warnings)
# The pair loop is the hot path: let the compiler use the host's vector units only when asked
# (portable binaries by default).
option(DENSUS_NATIVE "Compile for the host CPU (-march=native)" OFF)
if(DENSUS_NATIVE)
  # GCC 12 reports a false maybe-uninitialized inside its own avx512fintrin.h (Eigen code).
  target_compile_options(densus_engine PUBLIC -march=native -Wno-maybe-uninitialized)
endif()
# The vectorised pair loop (forces/pair_batch.cpp): sqrt without errno and selects of values
# that may be inf or NaN (no FP traps are used) so that it vectorises,
# and glibc's vector maths library for its logarithm.
set_source_files_properties(forces/pair_batch.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
target_link_libraries(densus_engine PUBLIC mvec)
