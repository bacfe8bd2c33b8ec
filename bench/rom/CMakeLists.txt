# POD of a study's worth of composite sampled fields (issue: 300 frames in at most 2 s)
add_executable(bench_pod pod_bench.cpp)
target_link_libraries(bench_pod PRIVATE panto::rom benchmark::benchmark)
