find_package(benchmark REQUIRED)
add_executable(bench_render render_bench.cpp)
target_link_libraries(bench_render PRIVATE panto::render benchmark::benchmark)
