#include "fit/surrogate_fit.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "fit/arx_ls.h"
#include "fit/arx_oe.h"
#include "fit/validation.h"
#include "rom/surrogate_aero.h"
#include "tests/fit/test_systems.h"

namespace panto::fit {
namespace {

constexpr double kTs = 1e-3;

// A section-like data set in physical units: strip heave (σ 2 mm) and velocity (σ 0.05 m/s)
// drive the known system of test_systems.h; the lift per span is 40 N/m + 5 N/m × (its output
// plus a shedding-like residual: AR(2) with poles 0.97 e^{±i 2π 100 Hz Ts}, σ = 1).
TrainingRun physical_run(const std::string& name, Eigen::Index n, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd u(n, 2);
  for (Eigen::Index k = 0; k < n; ++k) u.row(k) << normal(engine), normal(engine);
  const double r = 0.97, w = 2 * std::numbers::pi * 100 * kTs;
  const rom::ArNoise shedding(Eigen::Vector2d(2 * r * std::cos(w), -r * r), 1.0);
  const rom::ArNoise unit(shedding.coefficients(), 1.0 / shedding.variance());  // σ = 1
  const Eigen::VectorXd y = testing::true_system().simulate(u, Eigen::VectorXd::Zero(2)) + unit.simulate(n, seed + 7);
  TrainingRun run{name, "sha256:" + name, Eigen::MatrixXd(n, 2), Eigen::MatrixXd(n, 1)};
  run.u.col(0) = 0.002 * u.col(0);
  run.u.col(1) = 0.05 * u.col(1);
  run.y.col(0) = (40.0 + 5.0 * y.array()).matrix();
  return run;
}

TrainingSet physical_set(Eigen::Index n, std::uint64_t seed, int runs) {
  TrainingSet set(kTs, {{"strip_heave", "m"}, {"strip_velocity", "m/s"}}, {{"strip_lift", "N/m"}});
  for (int i = 0; i < runs; ++i) set.add_run(physical_run("run" + std::to_string(seed) + "_" + std::to_string(i), n, seed * 31 + i));
  return set;
}

// The whole chain on runs with known answers: normalise, least-squares start, output-error
// fit, AR residual, validation on unseen runs, model file, and the model driven as a pcs load
// by the physical motions reproduces the fitted model's own free run in newtons per metre.
TEST(SurrogateFit, FitWriteReadAndDriveTheSurrogate) {
  const auto t0 = std::chrono::steady_clock::now();
  const TrainingSet train = physical_set(6000, 1, 2), valid = physical_set(4000, 2, 1);
  const ChannelScaling scaling = train.scaling();
  const TrainingSet nt = train.normalised(scaling), nv = valid.normalised(scaling);
  const ArxLsResult ls = fit_arx_ls(nt, 0, testing::true_orders());
  OutputFit f;
  f.oe = fit_arx_oe(nt, 0, ls.model, false);
  f.noise = fit_residual_noise(nt, 0, f.oe.model, 4);
  ValidationSettings vs;
  vs.bands = {{80, 120}, {1, 50}};
  f.validation = validate(nv, 0, f.oe.model, f.noise, vs, &scaling);
  const rom::SurrogateModel model = make_surrogate(train, scaling, {f}, "test: known system");
  const double fit_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ timing ] fit chain on 2 × 6000 training + 4000 validation samples: %.3f s (OE solver %.4f s)\n", fit_s,
              f.oe.summary.time_s);

  // The normalised model is the known one rescaled (a is scale-free); the residual keeps its
  // 100 Hz peak, and its σ in N/m (model units × output scale) is 5 N/m: the relative standard
  // error of a sample σ of this AR(2) over 12000 samples is √(Σρ²/2N) ≈ √(16.7/24000) ≈ 2.6 %,
  // so 10 % is four of it.
  EXPECT_NEAR(model.outputs[0].model.a()(0), 1.5, 0.02);
  EXPECT_NEAR(model.outputs[0].model.a()(1), -0.7, 0.02);
  EXPECT_NEAR(f.noise.peak_frequency_Hz(kTs), 100.0, 2.0);
  EXPECT_NEAR(f.noise.sigma() * scaling.output_scale(0), 5.0, 0.5);
  EXPECT_EQ(model.outputs[0].covariance_method, "window sandwich");
  EXPECT_EQ(model.training_runs.size(), 2u);
  EXPECT_EQ(model.training_runs[0].case_hash, "sha256:run1_0");
  EXPECT_GT(f.validation.fit_percent, 70.0);
  EXPECT_NEAR(f.validation.sigma_ratio, 1.0, 0.1);
  ASSERT_TRUE(f.validation.bands[0].valid);
  EXPECT_NEAR(f.validation.bands[0].model / f.validation.bands[0].measured, 1.0, 0.3);

  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "panto_surrogate_fit";
  std::filesystem::remove_all(dir);
  rom::write_surrogate(dir, model);
  const rom::SurrogateModel back = rom::read_surrogate(dir);
  EXPECT_EQ(back.outputs[0].model.parameters(false), model.outputs[0].model.parameters(false));

  // The strip is mass 3 of a 4-mass pantograph; one pcs step per model sample.
  rom::SurrogateAeroSettings s;
  s.inputs = {{rom::SurrogateInputBinding::Quantity::kDisplacement, 3}, {rom::SurrogateInputBinding::Quantity::kVelocity, 3}};
  s.outputs = {{3, 1.0}};
  s.noise = false;
  rom::SurrogateAero aero(back, s, 4);
  const TrainingRun& run = valid.runs()[0];
  const Eigen::VectorXd sim = back.outputs[0].model.simulate(nv.runs()[0].u, nv.runs()[0].y.col(0));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4), v = Eigen::VectorXd::Zero(4);
  for (Eigen::Index k = 1; k < run.samples(); ++k) {
    q(3) = run.u(k, 0);
    v(3) = run.u(k, 1);
    aero.commit(double(k) * kTs, q, v);
    ASSERT_EQ(aero.sample_index(), k);
    // The start differs (rest against measured outputs) and decays as 0.84^k: after 300 samples
    // the two runs agree to round-off.
    if (k >= 300) {
      ASSERT_NEAR(aero.held_outputs_N_per_m()(0), back.outputs[0].mean + back.outputs[0].scale * sim(k), 1e-9) << k;
    }
  }
}

TEST(SurrogateFit, ResidualNoiseIsTheSimulationResidual) {
  const TrainingSet set = testing::make_set(20000, 9, testing::Disturbance::kOutputColoured, 1.0);
  // With the true model the residual is the AR(1) output noise itself: φ = 0.9, σ = 1
  // (σ of a 20000-sample AR(1) estimate: √((1 + φ²)/(1 − φ²)/(2N)) ≈ 2 %).
  const rom::ArNoise n = fit_residual_noise(set, 0, testing::true_system(), 1);
  EXPECT_NEAR(n.coefficients()(0), 0.9, 0.01);
  EXPECT_NEAR(n.sigma(), 1.0, 0.08);
}

}  // namespace
}  // namespace panto::fit
