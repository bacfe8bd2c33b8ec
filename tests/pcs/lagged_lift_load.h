// A load model with a history, for the tests of AeroLoad's evaluate/commit contract: the lift
// on one mass lags a target, F0 − c ẏ, by a first-order lag τ dz/dt = F0 − c ẏ − z stepped by
// forward Euler at each commit, z ← z + (t − t_last)/τ (F0 − c ẏ − z). Evaluations return z
// and move nothing, so any number of trials per step give the same force; the commits and
// evaluations are counted.
#pragma once

#include <cstdint>
#include <string>

#include "core/binary_io.h"
#include "pcs/aero_load.h"

namespace panto::pcs::test_loads {

class LaggedLift final : public AeroLoad {
 public:
  LaggedLift(int mass, double mean_force_N, double damping_Ns_per_m, double lag_s)
      : mass_(mass), f0_(mean_force_N), c_(damping_Ns_per_m), tau_(lag_s) {}
  void forces(double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::VectorXd& out) const override {
    ++evaluations_;
    out.setZero();
    out(mass_) = z_N_;
  }
  Eigen::VectorXd mean_forces(double, double, int dof) const override {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(dof);
    f(mass_) = f0_;
    return f;
  }
  void commit(double t_s, const Eigen::VectorXd&, const Eigen::VectorXd& v_mps) override {
    ++commits_;
    z_N_ += (t_s - t_last_s_) / tau_ * (f0_ - c_ * v_mps(mass_) - z_N_);
    t_last_s_ = t_s;
  }
  void save(std::ostream& o) const override {
    binary::write(o, z_N_);
    binary::write(o, t_last_s_);
  }
  void load(std::istream& i) override {
    binary::read(i, z_N_);
    binary::read(i, t_last_s_);
  }
  std::string describe() const override { return "lagged lift"; }

  double lift_N() const { return z_N_; }
  long commits() const { return commits_; }
  long evaluations() const { return evaluations_; }

 private:
  int mass_;
  double f0_, c_, tau_;
  double z_N_ = 0, t_last_s_ = 0;
  long commits_ = 0;
  mutable long evaluations_ = 0;  // bookkeeping of the test, not the model's state
};

}  // namespace panto::pcs::test_loads
