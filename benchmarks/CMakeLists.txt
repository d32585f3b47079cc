# Google Benchmark programs (label benchmark; not part of the quick tier).
add_executable(bench_neighbor_search bench_neighbor_search.cpp)
target_link_libraries(bench_neighbor_search PRIVATE seep seep_warnings benchmark::benchmark)
add_executable(bench_isph_step bench_isph_step.cpp)
target_link_libraries(bench_isph_step PRIVATE seep seep_warnings benchmark::benchmark)
target_compile_definitions(bench_isph_step PRIVATE SEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(bench_calibration bench_calibration.cpp)
target_link_libraries(bench_calibration PRIVATE seep_warnings benchmark::benchmark OpenMP::OpenMP_CXX)
