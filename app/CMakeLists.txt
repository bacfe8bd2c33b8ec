# panto::app — the run orchestration (run directories, sweeps, comparisons) and the CLI.
add_library(panto_app case_keys.cpp run_case.cpp case_kinds.cpp surrogate_load.cpp rom_commands.cpp run_hifi.cpp compare.cpp
            coupled_compare.cpp model_report.cpp run_dir.cpp run_optimise.cpp)
add_library(panto::app ALIAS panto_app)
target_link_libraries(panto_app PUBLIC panto::core panto::pcs panto::hifi panto::rom panto::fit panto::design panto::render Threads::Threads)

add_executable(panto main.cpp)
target_link_libraries(panto PRIVATE panto::app panto::render CLI11::CLI11)
