# panto::fit — identification of the surrogate: training sets, the linear least-squares ARX
# start, the Ceres output-error refinement, order selection, validation metrics, the import of
# force histories computed by other CFD codes, and POD-ARX from the hifi runs' sampled fields
# (the hifi run library's frame reader: fit ──> hifi in DESIGN.md; no fit header exposes it).
find_package(Ceres 2.1 REQUIRED)
add_library(panto_fit training_set.cpp arx_ls.cpp arx_oe.cpp order_selection.cpp validation.cpp surrogate_fit.cpp
            excitation.cpp periodic.cpp surrogate_check.cpp train_case.cpp force_import.cpp free_run.cpp pod_training.cpp calibration.cpp)
add_library(panto::fit ALIAS panto_fit)
target_link_libraries(panto_fit PUBLIC panto::rom panto::core Eigen3::Eigen PRIVATE Ceres::ceres PkgConfig::TOMLPP panto::hifi)
