// The aerodynamic surrogate as a pcs load: each model output (a body's lift per unit span,
// N/m; rom/surrogate_model.h) times a span (m) is a force (N) on one lumped mass, and the
// model's inputs are displacements or velocities of masses (or differences of two), so the
// pan-head section's strip heave, strip–support gap and their rates drive it.
//
// Timing. The model lives on its own sample instants t_k = k·Ts (k = 0, 1, …); the pcs steps
// at its own Δt. `commit(t, q, v)` steps the model once for every sample instant t_k with
// t_prev < t_k ≤ t (t_prev: the previous commit), with the inputs at t_k interpolated linearly
// between the states of the two commits around it; an instant that coincides with a commit
// (Ts a multiple of Δt) uses that commit's state exactly. Between instants the model output
// y_k is held, and `forces(t, q, v)` adds the model's direct part for the present state,
//   y(t) = y_k + Σ_j D_j (u_j(q, v) − u_{j,k}),  D_j = b_{j,0} if d_j = 0 (else 0),
// so an instantaneous term (aerodynamic damping ∝ ẏ) follows the structure at every pcs step
// while the lagged dynamics move at Ts; at t = t_k it is the model's y_k exactly. The hold
// delays the lagged part by Ts/2 on average: keep Ts well below the period of the fastest
// structural mode that matters (Ts ≤ T/20). Ts may be shorter than Δt (several instants per
// commit, inputs interpolated) or longer.
//
// State. The model starts at t = 0 at rest at the zero structural state (q = v = 0): its lag
// history is the steady state for those inputs and the noise starts in its stationary
// distribution from the seed. A structure that starts elsewhere sees a start-up transient
// (evaluate after a run-in). `commit` is the only place the history moves (AeroLoad's
// contract): `forces` may be called any number of times per step. `save`/`load` hold the
// lags, the held outputs, the interpolation's last commit and the noise engines, so a loaded
// model continues bit for bit; the same seed gives the same run bit for bit.
//
// Leaves out: the structure's horizontal motion and pitch (inputs are vertical motions), the
// dependence on the train speed (one model per speed), the correlation between outputs'
// residuals (each output has its own independent noise stream).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "pcs/aero_load.h"
#include "rom/surrogate_model.h"

namespace panto::rom {

/// Which structural quantity one model input is.
struct SurrogateInputBinding {
  enum class Quantity { kDisplacement, kVelocity };
  Quantity quantity = Quantity::kDisplacement;
  int mass = 0;          ///< index of the lumped mass (pcs::LumpedPantograph order)
  int relative_to = -1;  ///< ≥ 0: the input is mass − relative_to (a gap), else the mass alone
  /// The structural value (m or m/s, pcs frame: from the working position) that the training
  /// motion 0 stands for, e.g. the strip's static position in the pcs; subtracted first.
  double origin = 0;
  /// Take `origin` from the structure's start state instead (AeroLoad::start): the input is the
  /// motion from where the structure stands at rest, as a hifi-coupled run moves its grids.
  bool origin_at_start = false;
};

/// Where one model output acts.
struct SurrogateOutputBinding {
  int mass = 0;        ///< the lumped mass that carries this body's lift
  double span_m = 1;   ///< N/m × span_m = N: the length the 2D section stands for
};

struct SurrogateAeroSettings {
  std::vector<SurrogateInputBinding> inputs;    ///< one per model input
  std::vector<SurrogateOutputBinding> outputs;  ///< one per model output
  bool noise = true;                            ///< add the AR residuals
  std::uint64_t seed = 1;                       ///< of the noise streams
};

class SurrogateAero final : public pcs::AeroLoad {
 public:
  /// Throws InputError naming the field (surrogate.inputs[j].mass, …) for a binding count or
  /// a mass index that does not fit, a displacement input whose unit is not "m", a velocity
  /// input whose unit is not "m/s", an output whose unit is not "N/m" or a span ≤ 0.
  SurrogateAero(SurrogateModel model, SurrogateAeroSettings settings, int dof);

  void forces(double t_s, const Eigen::VectorXd& q_m, const Eigen::VectorXd& v_mps,
              Eigen::VectorXd& out_N) const override;
  /// The steady output for q = v = 0 without noise (the noise has zero mean), times the spans.
  Eigen::VectorXd mean_forces(double t0_s, double t1_s, int dof) const override;
  void commit(double t_s, const Eigen::VectorXd& q_m, const Eigen::VectorXd& v_mps) override;
  /// Sets the origins of the inputs bound with origin_at_start (saved with the state).
  void start(const Eigen::VectorXd& q_m, const Eigen::VectorXd& v_mps) override;
  void save(std::ostream& o) const override;
  /// Throws std::runtime_error for a record of another kind, version or model size.
  void load(std::istream& i) override;
  std::string describe() const override;

  /// The model inputs (normalised) for a structural state.
  Eigen::VectorXd model_inputs(const Eigen::VectorXd& q_m, const Eigen::VectorXd& v_mps) const;
  /// The index k of the last sample instant the model was stepped to.
  long sample_index() const { return k_; }
  /// Each output at the last sample instant, N/m (held between instants).
  Eigen::VectorXd held_outputs_N_per_m() const;
  const SurrogateModel& model() const { return m_; }

 private:
  double model_input(std::size_t j, const Eigen::VectorXd& q_m, const Eigen::VectorXd& v_mps) const;
  double physical_output(std::size_t o, double model_output) const;
  SurrogateModel m_;
  SurrogateAeroSettings s_;
  int dof_;
  std::vector<double> feedthrough_;  ///< D_{o,j}, row-major per output
  Eigen::VectorXd u_now_;            ///< commit's work space (the inputs at t), not state

  // The state commit moves and save/load carry.
  long k_ = 0;
  double t_prev_s_ = 0;
  Eigen::VectorXd u_prev_, u_held_;
  std::vector<ArxModel::State> arx_;
  std::vector<ArNoise::State> noise_;
  Eigen::VectorXd y_held_, e_held_;  ///< model output units
};

}  // namespace panto::rom
