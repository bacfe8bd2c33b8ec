# panto::hifi — grids, overset assembly, incompressible URANS, FSI coupling.
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_library(HYPRE_LIBRARY NAMES HYPRE REQUIRED)
find_path(HYPRE_INCLUDE_DIR NAMES HYPRE.h PATH_SUFFIXES hypre REQUIRED)

set(PANTO_HIFI_SOURCES csr_matrix.cpp face_matrix_solve.cpp mesh.cpp overset.cpp multigrid.cpp pressure_solver.cpp flow_solver.cpp scalar_transport.cpp sst.cpp forces.cpp hifi_case.cpp case_keys.cpp
    derived_fields.cpp sampled_field.cpp snapshot_io.cpp
    case_grid.cpp checkpoint.cpp flow_system.cpp recorder.cpp motion_driver.cpp run.cpp)
foreach(optional grid_gen.cpp polygon.cpp coupling.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${optional})
    list(APPEND PANTO_HIFI_SOURCES ${optional})
  endif()
endforeach()
add_library(panto_hifi ${PANTO_HIFI_SOURCES})
add_library(panto::hifi ALIAS panto_hifi)
target_include_directories(panto_hifi SYSTEM PRIVATE ${HYPRE_INCLUDE_DIR})
# OpenMP is public: csr_matrix.h holds the parallel_for template its users instantiate
target_link_libraries(panto_hifi PUBLIC panto::core panto::pcs Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE ${HYPRE_LIBRARY} MPI::MPI_CXX)
