# panto::rom — the aerodynamic surrogate: ARX/OE force model, AR residual, POD and POD-ARX, model files,
# and SurrogateAero, its pcs load. Never links fit, hifi or app (DESIGN.md).
add_library(panto_rom arx_model.cpp ar_noise.cpp pod.cpp pod_arx.cpp npy_f32.cpp surrogate_model.cpp surrogate_aero.cpp)
add_library(panto::rom ALIAS panto_rom)
target_link_libraries(panto_rom PUBLIC panto::core panto::pcs Eigen3::Eigen)
