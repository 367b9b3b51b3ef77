# Google Benchmark of the engine's hot path (not a test: run by hand, see bench/README.md).
add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE densus_engine benchmark::benchmark densus_warnings)
