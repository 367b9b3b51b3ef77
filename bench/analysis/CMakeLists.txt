# Coarse-graining throughput (particle-records per second) and peak memory.
add_executable(bench_profiles bench_profiles.cpp)
target_include_directories(bench_profiles PRIVATE ${CMAKE_SOURCE_DIR}/tests/analysis)
target_link_libraries(bench_profiles PRIVATE densus_analysis benchmark::benchmark densus_warnings)
