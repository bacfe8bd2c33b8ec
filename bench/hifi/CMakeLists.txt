# Speed of the flow step: a fixed single grid against moving and coupled overset grids of the
# same cell count (issue 4: a coupled overset step at most 1.5x a fixed single-grid step).
add_executable(bench_hifi hifi_bench.cpp)
target_link_libraries(bench_hifi PRIVATE panto::app benchmark::benchmark)
target_compile_definitions(bench_hifi PRIVATE PANTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One pressure solve on the overset benchmark's grids, with either aggregation
add_executable(bench_pressure pressure_bench.cpp)
target_link_libraries(bench_pressure PRIVATE panto::hifi benchmark::benchmark)
target_include_directories(bench_pressure PRIVATE ${PROJECT_SOURCE_DIR}/tests/hifi)

# The overset parts of a moving body's step (assembly, stand-in, colouring, hierarchy set-up)
add_executable(bench_overset_step overset_step_bench.cpp)
target_link_libraries(bench_overset_step PRIVATE panto::hifi benchmark::benchmark)
target_include_directories(bench_overset_step PRIVATE ${PROJECT_SOURCE_DIR}/tests/hifi)

# The composite sampled field (FieldSampler) of a moving pan-head section on 70k cells
add_executable(bench_sampled_field sampled_field_bench.cpp)
target_link_libraries(bench_sampled_field PRIVATE panto::hifi benchmark::benchmark)
target_include_directories(bench_sampled_field PRIVATE ${PROJECT_SOURCE_DIR}/tests/hifi)
target_compile_definitions(bench_sampled_field PRIVATE PANTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
