# Google Benchmark of the engine's hot path (not a test: run by hand, see bench/README.md).
add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE densus_engine benchmark::benchmark densus_warnings)
# Rods against spheres: cost per body-step and per member-step (issue 3).
add_executable(bench_rods bench_rods.cpp)
target_link_libraries(bench_rods PRIVATE densus_engine benchmark::benchmark densus_warnings)
