// A hand-made two-body surrogate for the rom tests: the strip's and the support's lift per
// span on the pan-head section, driven by the strip heave (m) and the strip velocity (m/s),
// at Ts = 0.5 ms. The numbers are plausible, not fitted: a mean lift of 40 and 25 N/m, a
// lightly damped lag on the heave, an aerodynamic damping term −20 (N/m)/(m/s) on the
// velocity straight through (no delay), and a residual with a 100 Hz peak (AR(2), r = 0.97).
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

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

// two_body_model() with the POD of a velocity field on a 5 × 5 raster (u and v stacked, 50
// rows; point 3 excluded in both, rows 3 and 28) keeping 2 modes, each mode's coefficient with its own model of
// the two inputs at Ts = 0.4 ms (values plausible, not fitted).
inline SurrogateModel pod_arx_model() {
  SurrogateModel m = testing::two_body_model(false);
  const int n = 50, snapshots = 8;
  Eigen::MatrixXd X(n, snapshots);
  for (int p = 0; p < n; ++p)
    for (int s = 0; s < snapshots; ++s) X(p, s) = std::sin(0.3 * p + s) + 0.1 * p * std::cos(0.7 * s);
  std::vector<bool> excluded(n, false);
  excluded[3] = excluded[28] = true;
  PodField f{"velocity", "m/s", Pod::compute(X, Eigen::VectorXd::Constant(n, 0.25), excluded, 2)};
  f.components = {"u_mps", "v_mps"};
  f.raster = {5, 5, Eigen::Vector2d(-0.75, 0.25), Eigen::Vector2d(0.5, 0.5)};
  f.arx.sample_time_s = 4e-4;
  for (int i = 0; i < 2; ++i) {
    OutputModel c;
    c.name = "a" + std::to_string(i + 1);
    c.unit = "m/s*m";
    c.mean = 0.01 * i;
    c.scale = 0.3 + i;
    c.model = ArxModel(ArxOrders{1, {1, 2}, {0, 1}}, Eigen::VectorXd::Constant(1, 0.5 - 0.2 * i),
                       {Eigen::VectorXd::Constant(1, 0.2), Eigen::Vector2d(-0.1, 0.05)});
    c.noise = ArNoise(Eigen::VectorXd::Constant(1, 0.3), 0.02);
    c.fit = {"linear least squares", "", 0, kNotComputed, kNotComputed, 0.0, true, "l2", 0.0};
    c.validation.runs = {"held_back"};
    c.validation.fit_percent = 71.25 + i;
    f.arx.coefficients.push_back(c);
  }
  f.arx.validation_runs = {"held_back"};
  f.arx.field_error = 0.375;
  f.arx.projection_error = 0.125;
  m.pod.push_back(f);
  return m;
}

}  // namespace panto::rom::testing
