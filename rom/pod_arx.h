// POD-ARX: the surrogate's flow field. The POD of the composite sampled fields of the training
// runs (rom/pod.h; fit/pod_training.h computes it) gives the mean x̄ and the kept modes φ_i; each
// mode's temporal coefficient is one more MISO output of the surrogate's motion inputs, with
// the structure of the force outputs (rom/surrogate_model.h, rom/arx_model.h),
//   a_i(t_k) = mean_i + scale_i · (G_i(q) u_k + e_{i,k}),   u_k = (motion_k − offset) / scale_in,
// at the frames' own sample time, and the field is rebuilt as x(t_k) = x̄ + Σ_i a_i(t_k) φ_i
// (reduced models of flows on POD coefficients: Lucia, Beran & Silva, Prog. Aerosp. Sci. 40, 2004;
// the ARX structure and its fits: Ljung 1999).
//
// Valid where the force model is: small motions about the training state. Each coefficient
// has its own model and its own residual: the phase coupling of a shedding pair (two modes in
// quadrature) is not kept by independent AR residuals, so a realisation with noise has the
// spectrum of each coefficient but not the travelling pattern of the vortex street; the
// deterministic part (no noise) is what the motions explain.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>

#include <Eigen/Dense>

#include "rom/surrogate_model.h"

namespace panto::rom {

/// The free run of the POD-ARX of `field` (a PodField of `model` with a POD-ARX) on `inputs`
/// (samples × model inputs, physical units as model.inputs, at field.arx.sample_time_s):
/// samples × coefficients (the field's unit·m).
///  - `measured` empty: each coefficient model starts at rest at the first input (the steady
///    state of a model that has seen u_0 for ever);
///  - else the measured coefficients (rows ≥ the longest lag, one column per coefficient): the
///    first first_free_sample() rows of each start its model, as a validation free run does
///    (ArxModel::simulate), and are returned as given.
/// `noise_seed`: none, the deterministic part; else a realisation of each coefficient's AR
/// residual (coefficient i from seed + i) is added to every simulated sample.
/// InputError for a field without POD-ARX or inputs of another width.
Eigen::MatrixXd simulate_pod_coefficients(const SurrogateModel& model, const PodField& field, const Eigen::MatrixXd& inputs,
                                          const Eigen::MatrixXd& measured = {},
                                          std::optional<std::uint64_t> noise_seed = std::nullopt);

/// x̄ + Σ_i a_i φ_i for each row of `coefficients` (samples × r, r ≤ the kept modes): points ×
/// samples. Excluded points hold 0.
Eigen::MatrixXd reconstruct_fields(const PodField& field, const Eigen::MatrixXd& coefficients);

/// Writes one field of `field`'s points (e.g. a column of reconstruct_fields) as a .vti in the
/// layout of hifi's composite sampled frames (hifi/run/sampled_field.h), so that
/// hifi::read_sampled_frame and ParaView read it: each component (PodField::components, or the
/// field's own name) as a float32 point array, a uint8 "mask" (0 flow, 1 a point the POD
/// excluded: inside a body in some training frame, or uncovered), FieldData TimeValue (s), step
/// and window_m (x0, x1, y0, y1). InputError for a field without a raster or values of another
/// size.
void write_pod_frame(const std::filesystem::path& path, const PodField& field, const Eigen::VectorXd& values, double time_s,
                     long step = 0);

/// The columns of `fields` (points × frames) as DIR/pod_<k>.vti, frame k at first_time_s + k·Ts
/// (Ts = field.arx.sample_time_s, or `sample_time_s` when given > 0), and DIR/pod.pvd listing
/// them. Returns the number of frames written.
long write_pod_frames(const std::filesystem::path& dir, const PodField& field, const Eigen::MatrixXd& fields,
                      double first_time_s, double sample_time_s = 0);

}  // namespace panto::rom
