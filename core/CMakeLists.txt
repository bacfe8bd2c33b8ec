# panto::core — units, errors, the case key table, typed config, CSV/JSON I/O, logging, progress, signals.
add_library(panto_core
  case_keys.cpp config.cpp csv.cpp json.cpp log.cpp npy.cpp progress.cpp interrupt.cpp signal.cpp vtk.cpp)
add_library(panto::core ALIAS panto_core)
target_include_directories(panto_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(panto_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::TOMLPP)
