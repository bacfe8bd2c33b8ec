# Writes an OpenFOAM case on panto's grid, for the speed and accuracy comparison
# (bench/openfoam/compare.sh). OpenFOAM itself is never a build or test dependency.
add_executable(export_openfoam export_openfoam.cpp)
target_link_libraries(export_openfoam PRIVATE panto::hifi)
