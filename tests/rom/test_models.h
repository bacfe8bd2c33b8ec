// A hand-made two-body surrogate for the rom tests: the strip's and the support's lift per
// span on the pan-head section, driven by the strip heave (m) and the strip velocity (m/s),
// at Ts = 0.5 ms. The numbers are plausible, not fitted: a mean lift of 40 and 25 N/m, a
// lightly damped lag on the heave, an aerodynamic damping term −20 (N/m)/(m/s) on the
// velocity straight through (no delay), and a residual with a 100 Hz peak (AR(2), r = 0.97).
#pragma once

#include <cmath>
#include <numbers>

#include "rom/surrogate_model.h"

namespace panto::rom::testing {

inline SurrogateModel two_body_model(bool with_constant = false) {
  SurrogateModel m;
  m.description = "test: pan-head section, two bodies";
  m.sample_time_s = 5e-4;
  m.inputs = {{"strip_heave", "m", 0.0, 0.01}, {"strip_velocity", "m/s", 0.0, 0.1}};
  const double r = 0.97, w = 2 * std::numbers::pi * 100 * m.sample_time_s;
  const ArNoise shedding(Eigen::Vector2d(2 * r * std::cos(w), -r * r), 0.01);

  OutputModel strip;
  strip.name = "strip_lift";
  strip.mean = 40;
  strip.scale = 5;
  Eigen::Vector2d a(1.6, -0.7);
  strip.model = ArxModel(ArxOrders{2, {2, 1}, {0, 0}}, a, {Eigen::Vector2d(0.05, 0.03), Eigen::VectorXd::Constant(1, -0.4)},
                         with_constant ? 0.02 : 0.0);
  strip.with_constant = with_constant;
  strip.noise = shedding;
  strip.covariance = 1e-6 * Eigen::MatrixXd::Identity(5 + (with_constant ? 1 : 0), 5 + (with_constant ? 1 : 0));
  strip.covariance_method = "ceres";
  strip.fit = {"CONVERGENCE", "Function tolerance reached.", 12, 3.5, 0.25, 0.02, true, "huber", 0.8};
  strip.validation.runs = {"forced_a"};
  strip.validation.fit_percent = 87.5;
  strip.validation.sigma_ratio = 0.97;
  strip.validation.frequency = {{0, 20.0, 1.1, 1.0, 1.0 / 1.1, -0.05}};
  strip.validation.bands = {{80, 120, 0.5, 0.45, 16, true}, {0.1, 1, kNotComputed, kNotComputed, 2, false}};

  OutputModel support;
  support.name = "support_lift";
  support.mean = 25;
  support.scale = 3;
  support.model = ArxModel(ArxOrders{1, {1, 1}, {1, 0}}, Eigen::VectorXd::Constant(1, 0.8),
                           {Eigen::VectorXd::Constant(1, 0.1), Eigen::VectorXd::Constant(1, -0.2)});
  support.noise = ArNoise(Eigen::VectorXd::Constant(1, 0.5), 0.04);
  support.fit = {"linear least squares", "", 0, kNotComputed, kNotComputed, 0.0, true, "l2", 0.0};
  m.outputs = {strip, support};
  m.training_runs = {{"forced_a", "sha256:0123abcd", 4000}, {"forced_b", "sha256:4567ef01", 3000}};
  return m;
}

}  // namespace panto::rom::testing
