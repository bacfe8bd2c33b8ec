panto_test(fit_tests LABEL fit LIBS panto::fit panto::hifi
  SOURCES training_set_test.cpp arx_ls_test.cpp arx_oe_test.cpp order_selection_test.cpp validation_test.cpp
          surrogate_fit_test.cpp excitation_test.cpp force_import_test.cpp periodic_test.cpp free_run_test.cpp
          pod_training_test.cpp calibration_test.cpp)
