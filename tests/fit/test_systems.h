// Known systems and data for the fit tests, generated with seeded local engines.
//
// The system: y_k = 1.5 y_{k−1} − 0.7 y_{k−2} + 1.0 u_{1,k−1} + 0.5 u_{1,k−2} − 0.8 u_{2,k}
// (poles √0.7 e^{±0.46i}, radius 0.84; input 2 straight through like an aerodynamic damping
// term), θ = [a1, a2, b0_0, b0_1, b1_0]. Inputs are independent white Gaussian (σ = 1), which
// excites every frequency. Disturbances:
//  - equation error (ARX): A(q) y = B(q) u + e, e white: least squares is consistent;
//  - output error with coloured noise: y = B/A u + v, v an AR(1) with φ = 0.9 and σ_v given:
//    least squares is biased, output error is not.
#pragma once

#include <random>

#include <Eigen/Dense>

#include "fit/training_set.h"
#include "rom/ar_noise.h"
#include "rom/arx_model.h"

namespace panto::fit::testing {

inline rom::ArxOrders true_orders() { return rom::ArxOrders{2, {2, 1}, {1, 0}}; }

inline rom::ArxModel true_system() {
  return rom::ArxModel(true_orders(), Eigen::Vector2d(1.5, -0.7), {Eigen::Vector2d(1.0, 0.5), Eigen::VectorXd::Constant(1, -0.8)});
}

enum class Disturbance { kEquationWhite, kOutputColoured };

/// One run of n samples. `sigma` is σ_e (equation) or σ_v (output).
inline TrainingRun make_run(const std::string& name, Eigen::Index n, std::uint64_t seed, Disturbance d, double sigma) {
  std::mt19937_64 engine(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  TrainingRun r{name, "hash:" + name, Eigen::MatrixXd(n, 2), Eigen::MatrixXd(n, 1)};
  for (Eigen::Index k = 0; k < n; ++k) r.u.row(k) << normal(engine), normal(engine);
  const rom::ArxModel m = true_system();
  if (d == Disturbance::kEquationWhite) {
    rom::ArxModel::State s = m.rest_state(Eigen::Vector2d::Zero());
    for (Eigen::Index k = 0; k < n; ++k) {
      double y = m.step(s, r.u.row(k).transpose()) + sigma * normal(engine);
      s.y_past(0) = y;  // the equation error enters the recursion
      r.y(k, 0) = y;
    }
  } else {
    const Eigen::VectorXd x = m.simulate(r.u, Eigen::VectorXd::Zero(2));
    const rom::ArNoise v(Eigen::VectorXd::Constant(1, 0.9), sigma * sigma * (1 - 0.81));
    r.y.col(0) = x + v.simulate(n, seed + 1000003);
  }
  return r;
}

inline TrainingSet make_set(Eigen::Index n, std::uint64_t seed, Disturbance d, double sigma, int runs = 1) {
  TrainingSet set(1e-3, {{"heave", "m"}, {"velocity", "m/s"}}, {{"lift", "N/m"}});
  for (int r = 0; r < runs; ++r)
    set.add_run(make_run("run" + std::to_string(r), n, seed * 7919 + std::uint64_t(r), d, sigma));
  return set;
}

}  // namespace panto::fit::testing
