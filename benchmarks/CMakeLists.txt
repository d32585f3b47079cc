# Google Benchmark programs (label benchmark; not part of the quick tier).
add_executable(bench_neighbor_search bench_neighbor_search.cpp)
target_link_libraries(bench_neighbor_search PRIVATE seep seep_warnings benchmark::benchmark)
