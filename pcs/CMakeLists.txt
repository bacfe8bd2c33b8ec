# panto::pcs — pantograph, catenary, contact, Newmark, kinematics, EN statistics (paper §3).
add_library(panto_pcs
  aero_load.cpp case_keys.cpp catenary.cpp kinematics.cpp newmark.cpp pantograph.cpp pcs_case.cpp
  simulation.cpp statistics.cpp contact_summary.cpp plausibility.cpp)
add_library(panto::pcs ALIAS panto_pcs)
target_link_libraries(panto_pcs PUBLIC panto::core Eigen3::Eigen)
