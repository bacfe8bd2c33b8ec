# panto::hifi — grids, overset assembly, incompressible URANS, FSI coupling, the run library.
# One folder a part; an arrow means "may include" (tests/check_layers.cmake checks them):
#   run/ ─> coupling/, flow/, overset/, linalg/, grid/
#   flow/ ─> overset/, linalg/, grid/      overset/ ─> linalg/, grid/      linalg/ ─> grid/
#   coupling/ ─> (pcs, core only)          grid/ ─> (core only)
find_package(OpenMP REQUIRED COMPONENTS CXX)

add_library(panto_hifi
    grid/mesh.cpp grid/grid_gen.cpp grid/polygon.cpp
    linalg/csr_matrix.cpp linalg/face_matrix_solve.cpp linalg/multigrid.cpp linalg/pressure_solver.cpp
    overset/overset.cpp
    flow/flow_solver.cpp flow/overset_pressure_hierarchy.cpp flow/fringe_mass_correction.cpp flow/scalar_transport.cpp flow/sst.cpp flow/forces.cpp flow/derived_fields.cpp
    coupling/coupling.cpp
    run/hifi_case.cpp run/case_keys.cpp run/case_grid.cpp run/flow_system.cpp run/motion_driver.cpp
    run/recorder.cpp run/checkpoint.cpp run/snapshot_io.cpp run/sampled_field.cpp run/run.cpp)
add_library(panto::hifi ALIAS panto_hifi)
# OpenMP is public: linalg/csr_matrix.h holds the parallel_for template its users instantiate
target_link_libraries(panto_hifi PUBLIC panto::core panto::pcs Eigen3::Eigen OpenMP::OpenMP_CXX)
