// The pantograph–catenary simulation: the lumped pantograph (pantograph.h) on the
// stiffness-function catenary (catenary.h) through penalty contact, integrated by Newmark-β
// (newmark.h), loaded by an AeroLoad. `PcsSimulator` advances one coupling step at a time
// (sub-stepping inside) so a CFD solver can drive it; `run_pcs` runs a whole case.
#pragma once

#include <filesystem>
#include <functional>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "core/json.h"
#include "pcs/aero_load.h"
#include "pcs/contact_summary.h"
#include "pcs/pcs_case.h"
#include "pcs/statistics.h"

namespace panto::pcs {

/// Static uplift F_t that gives a mean contact force `target_N`, from the mean of the
/// equations of motion over whole periods: F_c = F_t + Σ F_aero − K_1 x̄_1, with x̄ the
/// static deflection of the chain pressed against the mean wire (mean k, mean sag).
double uplift_for_mean_force(const LumpedPantograph& p, double target_N,
                             const Eigen::VectorXd& mean_aero_N, double mean_stiffness_N_per_m,
                             double mean_wire_height_m);

/// One coupling step is a trial and a commit. `step_trial` solves tⁿ → tⁿ⁺¹ from the
/// committed state at tⁿ and may be called again to solve the same step afresh (a coupling
/// loop's sub-iterations, with new forces in a SettableAero); `commit_step` accepts the last
/// trial and is the one place the aero model is committed (AeroLoad's contract), so a model
/// with a history moves once per step however many trials there were. `advance` is both, as
/// run_pcs steps. Between a trial and its commit the accessors show the trial at tⁿ⁺¹.
class PcsSimulator {
 public:
  PcsSimulator(const PcsCase& c, AeroLoad& aero);
  /// Static equilibrium at the start position, in contact, with the aero forces at t = 0.
  void initialise();
  /// One accepted coupling step: `step_trial` then `commit_step`.
  void advance();
  /// Solves the coupling step from the committed state (= `substeps` Newmark steps of
  /// time_step_s), holding the aero forces evaluated at the start of the coupling step; an
  /// earlier trial of the same step is discarded. Does not commit the aero model.
  void step_trial();
  /// The last trial becomes the committed state; the aero model commits the step with the
  /// state at its end. Needs a `step_trial` since the last commit.
  void commit_step();
  bool has_trial() const { return has_trial_; }
  double time_s() const { return t_; }
  /// tⁿ: `time_s` less the trial step while one is pending.
  double committed_time_s() const { return has_trial_ ? committed_.t_s : t_; }
  double position_m() const { return c_.start_position_m + c_.speed_mps() * t_; }
  double contact_force_N() const { return fc_; }
  bool in_contact() const { return in_contact_; }
  double stiffness_N_per_m() const { return k_; }
  double wire_height_m() const { return yc_; }
  const Eigen::VectorXd& q() const { return nm_.q(); }
  const Eigen::VectorXd& v() const { return nm_.v(); }
  const Eigen::VectorXd& a() const { return nm_.a(); }
  const Eigen::VectorXd& aero_N() const { return f_aero_; }
  double uplift_N() const { return uplift_; }
  double coupling_step_s() const { return c_.time_step_s * c_.substeps; }

  /// The committed state (a pending trial is not kept) as a small versioned binary record:
  /// time, Newmark q v a, the catenary stepper, contact force, stiffness, wire height, contact,
  /// uplift, aero forces, then the aero model's own record (AeroLoad::save). A simulator built
  /// from the same case and load model and `load`ed in place of `initialise` continues
  /// bit-identically.
  void save(std::ostream& o) const;
  /// Throws std::runtime_error, saying which, for a record that is not a pcs simulator state,
  /// of another version, truncated, written for another case (masses, time step, substeps) or
  /// whose load-model part the aero model does not read to its end.
  void load(std::istream& i);

 private:
  /// What a coupling step changes; `committed_` keeps it at tⁿ while a trial is pending.
  struct State {
    double t_s = 0, contact_force_N = 0, stiffness_N_per_m = 0, wire_height_m = 0;
    bool in_contact = false;
    Eigen::VectorXd q_m, v_mps, a_mps2, aero_N;
    CatenaryStepper::State catenary;
  };
  void capture(State& s) const;
  void restore(const State& s);
  void step();

  const PcsCase& c_;
  AeroLoad& aero_;
  NewmarkContact nm_;
  CatenaryStepper cat_;
  double uplift_ = 0;
  double t_ = 0, fc_ = 0, k_ = 0, yc_ = 0;
  bool in_contact_ = false;
  Eigen::VectorXd f_aero_, f_;
  State committed_;  ///< the state at tⁿ while a trial is pending
  bool has_trial_ = false;
};

/// Everything a run produced: full-rate histories over the evaluation window and their
/// statistics (the shared contact schema, pcs/contact_summary.h).
struct PcsResult : ContactStatistics {
  double dt_s = 0;  ///< sample step of the histories (one coupling step)
  std::vector<double> time_s, contact_force_N, contact_force_filtered_N, stiffness_N_per_m,
      wire_height_m, contact_point_height_m, in_contact;
  std::vector<std::vector<double>> x_m, v_mps, a_mps2, aero_N;  ///< [mass][sample]
  std::vector<double> lower_arm_angle_deg, upper_frame_angle_deg;  ///< every kinematics_stride-th sample
  int kinematics_stride = 1;
  double kinematics_max_residual = 0;
  double wall_s = 0;
  long steps = 0;
  /// Empty on success; otherwise why the run stopped early (the histories end there and the
  /// statistics are not computed).
  std::string failure;

  /// summary.json body (stable keys of DESIGN.md, plus case-specific ones).
  Json summary(const PcsCase& c) const;
  /// timeseries/pcs.csv, every `stride`-th sample.
  void write_timeseries(const std::filesystem::path& path, int stride) const;
};

/// summary.json `pantograph_model`: names, masses, springs, dampers, and the undamped modes of the
/// chain free (modes_free) and pressed on the wire's mean stiffness (modes_on_wire).
Json pantograph_json(const PcsCase& c);

/// Runs the case; `on_progress(simulated_s, total_s)` is called every coupling step.
PcsResult run_pcs(const PcsCase& c, AeroLoad& aero,
                  const std::function<void(double, double)>& on_progress = {});

/// One design evaluation (issue 22): the contact force's statistics over the evaluation window,
/// raw and low-passed (mean, σ, F_max, F_min, loss of contact), the contact point's amplitude
/// and the EN 50367 checks, without histories, spectra, kinematics or per-mass figures.
struct PcsEvaluation : ContactForceStatistics {
  long steps = 0;
  double wall_s = 0;
  /// Empty on success; otherwise why the run stopped early (the statistics are not computed).
  std::string failure;
};

/// Runs a case for its contact statistics only and writes nothing. The time loop and the
/// statistics are run_pcs's own code, so every number equals the same key of run_pcs's result
/// bit for bit. Keeps its buffers between calls: an optimiser that holds one evaluator per
/// thread allocates nothing per evaluation after the first of a case.
class PcsEvaluator {
 public:
  PcsEvaluation evaluate(const PcsCase& c, AeroLoad& aero);

 private:
  std::vector<double> force_N_, filtered_N_;
};

/// PcsEvaluator().evaluate(c, aero).
PcsEvaluation evaluate(const PcsCase& c, AeroLoad& aero);

}  // namespace panto::pcs
