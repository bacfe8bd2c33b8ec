panto_test(rom_tests LABEL rom LIBS panto::rom
  SOURCES reflection_test.cpp arx_model_test.cpp ar_noise_test.cpp pod_test.cpp pod_arx_test.cpp npy_f32_test.cpp surrogate_model_test.cpp
          surrogate_aero_test.cpp)
