# Speed of the surrogate: the surrogate-coupled pcs run and its step (issue: ≥ 1000× real time
# with statistics, ≥ 1e4× faster than the hifi-coupled run) and the POD of a study's frames.
add_executable(bench_rom rom_bench.cpp)
target_link_libraries(bench_rom PRIVATE panto::rom panto::pcs benchmark::benchmark)

