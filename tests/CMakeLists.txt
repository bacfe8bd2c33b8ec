find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per layer; each file is named after the header it tests.
function(panto_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  list(TRANSFORM T_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ REGEX "^[^/]")
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE PANTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # ctest runs tests side by side: one OpenMP thread each (thread-count independence has its own test)
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} ENVIRONMENT OMP_NUM_THREADS=1 DISCOVERY_TIMEOUT 60)
endfunction()

panto_test(core_tests LABEL core LIBS panto::core
  SOURCES core/case_keys_test.cpp core/config_test.cpp core/csv_test.cpp core/signal_test.cpp core/vtk_test.cpp)
panto_test(pcs_tests LABEL pcs LIBS panto::pcs
  SOURCES pcs/newmark_test.cpp pcs/catenary_test.cpp pcs/contact_test.cpp pcs/kinematics_test.cpp
          pcs/pcs_case_test.cpp pcs/statistics_test.cpp pcs/aero_load_test.cpp pcs/simulation_test.cpp
          pcs/plausibility_test.cpp pcs/pantograph_test.cpp)
panto_test(app_tests LABEL app LIBS panto::app panto::render
  SOURCES app/run_case_test.cpp app/case_fuzz_test.cpp app/coupled_compare_test.cpp app/run_hifi_test.cpp app/studies_test.cpp app/surrogate_load_test.cpp app/rom_commands_test.cpp
          app/model_report_test.cpp)

# The command line itself: exit codes and messages.
add_test(NAME cli.help COMMAND panto --help)
add_test(NAME cli.run_help COMMAND panto run --help)
set_tests_properties(cli.help cli.run_help PROPERTIES PASS_REGULAR_EXPRESSION "panto run")
add_test(NAME cli.rom_train_help COMMAND panto rom train --help)
set_tests_properties(cli.rom_train_help PROPERTIES PASS_REGULAR_EXPRESSION "sample_time_s")
add_test(NAME cli.report_help COMMAND panto report --help)
set_tests_properties(cli.report_help PROPERTIES PASS_REGULAR_EXPRESSION "panto report MODEL.*surrogate.json")
# `panto run --help` lists the key table: a key of each layer's sections is in it.
add_test(NAME cli.run_help_lists_keys COMMAND panto run --help)
set_tests_properties(cli.run_help_lists_keys PROPERTIES
  PASS_REGULAR_EXPRESSION "pan_head_mass_kg.*turbulence_length_scale_m.*parameter\\[\\]\\.count")
# docs/case_reference.md is what the binary generates from the key table.
add_test(NAME cli.case_reference
         COMMAND ${CMAKE_COMMAND} -DPANTO=$<TARGET_FILE:panto> -DREFERENCE=${PROJECT_SOURCE_DIR}/docs/case_reference.md
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_case_reference.cmake)
add_test(NAME cli.bad_case COMMAND panto run ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_negative_mass.toml
         --out ${CMAKE_CURRENT_BINARY_DIR}/cli_bad)
set_tests_properties(cli.bad_case PROPERTIES WILL_FAIL FALSE
  PASS_REGULAR_EXPRESSION "pantograph.masses_kg\\[2\\] = -1: must be > 0")

# Every command-line error exits 2 (the argument parser's own codes included) with one line.
add_test(NAME cli.missing_case_exits_2
         COMMAND sh -c "$<TARGET_FILE:panto> run ${CMAKE_CURRENT_BINARY_DIR}/no_such_case.toml --out ${CMAKE_CURRENT_BINARY_DIR}/cli_missing; test $? -eq 2")
add_test(NAME cli.set_error_exits_2_naming_the_set
         COMMAND sh -c "$<TARGET_FILE:panto> run ${PROJECT_SOURCE_DIR}/studies/pombo2012_table2/case.toml --out ${CMAKE_CURRENT_BINARY_DIR}/cli_set --set run.speed_kmh=abc 2>&1; test $? -eq 2")
set_tests_properties(cli.set_error_exits_2_naming_the_set PROPERTIES PASS_REGULAR_EXPRESSION "--set run.speed_kmh=abc: ")

foreach(layer rom hifi fit render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt AND TARGET panto_${layer})
    add_subdirectory(${layer})
  endif()
endforeach()
