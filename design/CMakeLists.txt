# panto::design — design optimisation on the pcs model (issue 22): the NLopt driver, the
# pantograph problem, the [design] keys. NLopt appears nowhere else (DESIGN.md).
find_package(NLopt REQUIRED)
add_library(panto_design optimiser.cpp pantograph_problem.cpp case_keys.cpp design_case.cpp)
add_library(panto::design ALIAS panto_design)
target_link_libraries(panto_design PUBLIC panto::core panto::pcs PRIVATE NLopt::nlopt)
