# Benchmarks of the engine's hot path (not tests: run by hand, see bench/README.md).
add_library(densus_bench_state STATIC sheared_state.cpp)
target_link_libraries(densus_bench_state PUBLIC densus_engine PRIVATE densus_warnings)
target_include_directories(densus_bench_state PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Google Benchmark of steps, pair loop, list builds and packing.
add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE densus_bench_state benchmark::benchmark densus_warnings)
# Instruction counts of the step under callgrind (valgrind's header only; no library).
add_executable(count_instructions count_instructions.cpp)
target_link_libraries(count_instructions PRIVATE densus_bench_state densus_warnings)
# Rods against spheres: cost per body-step and per member-step.
add_executable(bench_rods bench_rods.cpp)
target_link_libraries(bench_rods PRIVATE densus_engine benchmark::benchmark densus_warnings)
# Cost of an OpenMP region, barrier and short loop on this machine (bench/README.md).
add_executable(omp_overhead omp_overhead.cpp)
target_link_libraries(omp_overhead PRIVATE OpenMP::OpenMP_CXX densus_warnings)
