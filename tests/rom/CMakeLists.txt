panto_test(rom_tests LABEL rom LIBS panto::rom
  SOURCES arx_model_test.cpp ar_noise_test.cpp pod_test.cpp)
