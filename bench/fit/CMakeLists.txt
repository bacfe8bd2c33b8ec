# Speed of the identification: `panto rom train` on the shipped training set (target ≤ 60 s).
add_executable(bench_fit fit_bench.cpp)
target_link_libraries(bench_fit PRIVATE panto::fit benchmark::benchmark)
target_compile_definitions(bench_fit PRIVATE PANTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
