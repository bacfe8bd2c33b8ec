panto_test(design_tests LABEL design LIBS panto::design
  SOURCES optimiser_test.cpp pantograph_problem_test.cpp)
