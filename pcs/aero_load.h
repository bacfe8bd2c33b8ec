// Aerodynamic forces on the lumped masses. The one door through which flow reaches the
// structure (DESIGN.md): none, constant, a CSV time series from any CFD, and later the
// surrogate (rom) and the live CFD (hifi) behind the same interface.
#pragma once

#include <array>
#include <filesystem>
#include <istream>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "core/csv.h"
#include "core/error.h"

namespace panto::pcs {

/// The contract between a load model and the time integrator that calls it (PcsSimulator;
/// through it the coupling loop of hifi/coupling/coupling.h):
///  - `forces` and `mean_forces` are evaluations. They may be called any number of times per
///    step — every coupling sub-iteration solves the step again — and leave the model as it
///    was (const; a cache such as TableAero's search hint is not state).
///  - `commit` is called exactly once per accepted step, after it, with the time and the
///    structural state at its end. A model with a history (the lags of an ARX surrogate) moves
///    it there and nowhere else, so a rejected trial leaves no trace; trials never commit.
///  - `save` / `load` write and read what `commit` moves, so that a model built from the same
///    settings and loaded evaluates and commits as the saved one would have. A model without
///    such state writes nothing.
class AeroLoad {
 public:
  virtual ~AeroLoad() = default;
  /// Vertical aerodynamic force on each mass at time t, given the structural state at the
  /// start of the step (q, v: displacements and velocities of the masses, SI). `out_N` has
  /// one entry per mass (upwards positive: lift).
  virtual void forces(double t_s, const Eigen::VectorXd& q_m, const Eigen::VectorXd& v_mps,
                      Eigen::VectorXd& out_N) const = 0;
  /// Mean force on each mass over [t0, t1], for setting the uplift to meet a mean contact
  /// force; state-dependent models return their best estimate.
  virtual Eigen::VectorXd mean_forces(double t0_s, double t1_s, int dof) const = 0;
  /// The step ending at t_s, with the state (q, v) at its end, is accepted.
  virtual void commit(double /*t_s*/, const Eigen::VectorXd& /*q_m*/, const Eigen::VectorXd& /*v_mps*/) {}
  /// The structure's start state (its static equilibrium, at rest), once, before the first
  /// step of a run that starts afresh (not of one loaded from a checkpoint): a model whose
  /// inputs are measured from where the structure starts takes its origin here. A load that
  /// wraps another forwards it, as it forwards commit, save and load.
  virtual void start(const Eigen::VectorXd& /*q_m*/, const Eigen::VectorXd& /*v_mps*/) {}
  virtual void save(std::ostream& /*o*/) const {}
  /// Throws std::runtime_error for a record that is not this model's.
  virtual void load(std::istream& /*i*/) {}
  virtual std::string describe() const = 0;
};

class NoAero final : public AeroLoad {
 public:
  void forces(double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::VectorXd& out) const override {
    out.setZero();
  }
  Eigen::VectorXd mean_forces(double, double, int dof) const override { return Eigen::VectorXd::Zero(dof); }
  std::string describe() const override { return "none"; }
};

class ConstantAero final : public AeroLoad {
 public:
  explicit ConstantAero(Eigen::VectorXd forces_N) : f_(std::move(forces_N)) {}
  void forces(double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::VectorXd& out) const override {
    out = f_;
  }
  Eigen::VectorXd mean_forces(double, double, int) const override { return f_; }
  std::string describe() const override;

 private:
  Eigen::VectorXd f_;
};

/// Forces set from outside before each step and held until set again: the door through which
/// a flow solver coupled step by step (hifi/coupling/coupling.h) loads the pantograph. `mean_forces`
/// returns the forces set at the time it is asked, so an uplift target set at initialisation
/// takes the forces given then as the mean.
class SettableAero final : public AeroLoad {
 public:
  explicit SettableAero(int dof) : f_(Eigen::VectorXd::Zero(dof)) {}
  void set(const Eigen::VectorXd& forces_N) {
    PANTO_CHECK(forces_N.size() == f_.size(), "one aerodynamic force per lumped mass");
    f_ = forces_N;
  }
  const Eigen::VectorXd& get() const { return f_; }
  void forces(double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::VectorXd& out) const override {
    out = f_;
  }
  Eigen::VectorXd mean_forces(double, double, int) const override { return f_; }
  /// The forces held: what the next evaluation returns unless set again.
  void save(std::ostream& o) const override;
  void load(std::istream& i) override;
  std::string describe() const override { return "set per coupling step"; }

 private:
  Eigen::VectorXd f_;
};

/// The sum of two load models, e.g. the CFD section's and a surrogate's of the parts the
/// section leaves out. Both are kept by reference and committed, saved and loaded in turn.
class SumAero final : public AeroLoad {
 public:
  SumAero(AeroLoad& first, AeroLoad& second) : first_(first), second_(second) {}
  void forces(double t_s, const Eigen::VectorXd& q_m, const Eigen::VectorXd& v_mps, Eigen::VectorXd& out_N) const override;
  Eigen::VectorXd mean_forces(double t0_s, double t1_s, int dof) const override;
  void commit(double t_s, const Eigen::VectorXd& q_m, const Eigen::VectorXd& v_mps) override;
  void start(const Eigen::VectorXd& q_m, const Eigen::VectorXd& v_mps) override;
  void save(std::ostream& o) const override;
  void load(std::istream& i) override;
  std::string describe() const override { return first_.describe() + " + " + second_.describe(); }

 private:
  AeroLoad& first_;
  AeroLoad& second_;
  mutable Eigen::VectorXd second_N_;  // workspace of an evaluation, not state
};

/// Forces interpolated linearly in time from a table (CSV with a time column and one column
/// per loaded mass, e.g. exported from Fluent or OpenFOAM force monitors). Outside the table
/// the series repeats (`repeat`) or holds its end values.
class TableAero final : public AeroLoad {
 public:
  /// `columns[i]` names the table column for mass i ("" = no force on that mass).
  TableAero(const CsvTable& table, const std::string& time_column,
            const std::vector<std::string>& columns, double scale, double time_offset_s,
            bool repeat, const std::string& source_name);
  void forces(double t_s, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::VectorXd& out) const override;
  Eigen::VectorXd mean_forces(double t0_s, double t1_s, int dof) const override;
  std::string describe() const override { return "table " + source_; }

 private:
  double map_time(double t) const;
  std::vector<double> time_;
  std::vector<std::vector<double>> values_;  // per mass; empty = no force
  double scale_, offset_;
  bool repeat_;
  std::string source_;
  mutable std::size_t hint_ = 0;
};

/// Quasi-steady lift of the two frame members, the lower arm and the upper frame, added to the
/// loads of another model (the CFD's, on the pan head and strip). Each member is a circular
/// tube at its working-pose inclination θ from the horizontal (four-bar kinematics), in the
/// air's velocity relative to it, U = (−v_train, −ẏ) with ẏ the velocity of the member's
/// lumped mass. By the cross-flow (independence) principle (Hoerner 1965, "Fluid-Dynamic
/// Drag", §3-11) only the velocity component normal to the axis, U_n = U − (U·e) e, loads the
/// tube: F = ½ ρ d L C_n |U_n| U_n, of which the vertical part acts on the mass. At rest
/// F_y = ½ ρ v² d L C_n |sin θ| sin θ cos θ: upwards on the lower arm (inclined up towards the
/// knee, which leads), downwards on the upper frame (inclined the other way), and the ẏ term
/// is the members' aerodynamic damping.
enum class FrameAeroModel { kNone, kQuasiSteady };
constexpr std::array<std::string_view, 2> enum_names(FrameAeroModel) { return {"none", "quasi_steady"}; }

struct FrameAeroSettings {
  FrameAeroModel model = FrameAeroModel::kNone;
  double lower_arm_diameter_m = 0.08;    ///< assumed (the paper gives no member sizes)
  double upper_frame_diameter_m = 0.06;  ///< assumed: one equivalent tube for the frame
  double normal_drag_coefficient = 1.2;  ///< C_n of a circular cylinder in cross-flow, subcritical
  double density_kg_per_m3 = 1.225;
};

/// The vertical force on a tube of diameter d and length L whose axis is at θ from the
/// horizontal (+x), in air moving at (u_x, u_y) relative to it.
double tube_cross_flow_lift_N(double density, double diameter_m, double length_m, double normal_drag_coefficient,
                              double theta_rad, double u_x, double u_y);

class FrameAero final : public AeroLoad {
 public:
  /// Adds the frame loads to `inner` (kept by reference). `lower_arm`/`upper_frame`: mass
  /// indices; angles of the lower arm δ and the upper frame's axis θ_uf (from the knee towards
  /// the pan head); member lengths.
  FrameAero(AeroLoad& inner, const FrameAeroSettings& s, double train_speed_mps, int lower_arm, int upper_frame,
            double lower_arm_angle_rad, double upper_frame_axis_angle_rad, double lower_arm_length_m,
            double upper_frame_length_m);
  void forces(double t_s, const Eigen::VectorXd& q_m, const Eigen::VectorXd& v_mps, Eigen::VectorXd& out_N) const override;
  Eigen::VectorXd mean_forces(double t0_s, double t1_s, int dof) const override;
  /// The frame lift has no state of its own: these are the inner model's.
  void commit(double t_s, const Eigen::VectorXd& q_m, const Eigen::VectorXd& v_mps) override;
  void start(const Eigen::VectorXd& q_m, const Eigen::VectorXd& v_mps) override;
  void save(std::ostream& o) const override;
  void load(std::istream& i) override;
  std::string describe() const override;
  /// The frame lifts at rest (lower arm, upper frame), N.
  Eigen::Vector2d lifts_at_rest_N() const;

 private:
  double lift(int member, double member_velocity_mps) const;
  AeroLoad& inner_;
  FrameAeroSettings s_;
  double speed_;
  int index_[2];
  double angle_[2], diameter_[2], length_[2];
};

}  // namespace panto::pcs
