#include "rom/arx_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/error.h"
#include "core/signal.h"

namespace panto::rom {
namespace {

constexpr double kPi = std::numbers::pi;

// y_k = 2 r cos θ y_{k−1} − r² y_{k−2} + …: poles r e^{±iθ} by construction.
ArxModel resonant(double r, double theta) {
  ArxOrders o{2, {2, 1}, {0, 1}};
  Eigen::VectorXd a(2);
  a << 2 * r * std::cos(theta), -r * r;
  Eigen::VectorXd b0(2), b1(1);
  b0 << 0.5, 0.3;
  b1 << -0.2;
  return ArxModel(o, a, {b0, b1}, 0.1);
}

TEST(ArxModel, PolesAreTheCompanionEigenvalues) {
  const ArxModel m = resonant(0.9, 0.3);
  const Eigen::VectorXcd p = m.poles();
  ASSERT_EQ(p.size(), 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(std::abs(p(i)), 0.9, 1e-14);
    EXPECT_NEAR(std::abs(std::arg(p(i))), 0.3, 1e-14);
  }
  EXPECT_TRUE(m.is_stable());
  EXPECT_FALSE(m.is_stable(0.2));  // radius 0.9 is not inside 0.8
  EXPECT_FALSE(resonant(1.01, 0.3).is_stable());
  EXPECT_TRUE(ArxModel(ArxOrders{0, {1}, {0}}, Eigen::VectorXd(0), {Eigen::VectorXd::Ones(1)}).is_stable());
}

// The free run is the difference equation itself, written out by hand (same summation order:
// c, the a terms, then the b terms input by input).
TEST(ArxModel, SimulationIsTheDifferenceEquation) {
  const ArxModel m = resonant(0.9, 0.3);
  const int n = 50;
  Eigen::MatrixXd u(n, 2);
  for (int k = 0; k < n; ++k) {
    u(k, 0) = std::sin(0.37 * k);
    u(k, 1) = std::cos(0.11 * k * k);
  }
  Eigen::VectorXd y0(2);
  y0 << 0.4, -0.7;
  const Eigen::VectorXd y = m.simulate(u, y0);
  EXPECT_EQ(m.orders().first_free_sample(), 2);
  std::vector<double> h = {0.4, -0.7};
  for (int k = 2; k < n; ++k) {
    double v = 0.1;
    v += m.a()(0) * h[std::size_t(k - 1)];
    v += m.a()(1) * h[std::size_t(k - 2)];
    v += 0.5 * u(k, 0);
    v += 0.3 * u(k - 1, 0);
    v += -0.2 * u(k - 1, 1);
    h.push_back(v);
  }
  for (int k = 0; k < n; ++k) EXPECT_EQ(y(k), h[std::size_t(k)]) << k;
}

// On outputs the model itself produced, the one-step prediction is exact; on perturbed
// outputs it uses the measured lags (checked at one sample by hand).
TEST(ArxModel, OneStepPredictionUsesMeasuredLags) {
  const ArxModel m = resonant(0.9, 0.3);
  const int n = 40;
  Eigen::MatrixXd u(n, 2);
  for (int k = 0; k < n; ++k) u.row(k) << std::sin(0.2 * k), (k % 3 == 0 ? 1.0 : 0.0);
  const Eigen::VectorXd y = m.simulate(u, Eigen::VectorXd::Zero(2));
  EXPECT_LT((m.predict_one_step(u, y) - y).cwiseAbs().maxCoeff(), 1e-14);
  Eigen::VectorXd noisy = y;
  noisy(20) += 1.0;
  const Eigen::VectorXd p = m.predict_one_step(u, noisy);
  EXPECT_NEAR(p(21) - y(21), m.a()(0) * 1.0, 1e-14);
  EXPECT_NEAR(p(22) - y(22), m.a()(1) * 1.0, 1e-14);
  EXPECT_NEAR(p(23), y(23), 1e-14);
}

// First order with one sample of delay, y_k = a y_{k−1} + b u_{k−1}:
// G(e^{iω}) = b e^{−iω} / (1 − a e^{−iω}), |G| = b / sqrt(1 − 2a cos ω + a²),
// arg G = −ω − atan2(a sin ω, 1 − a cos ω). A long sine run settles to the same gain and
// phase (the transient decays as a^k: 0.8^2000 is nothing).
TEST(ArxModel, FrequencyResponseIsTheTransferFunctionAndTheSteadySine) {
  const double a = 0.8, b = 0.6, Ts = 1e-3;
  const ArxModel m(ArxOrders{1, {1}, {1}}, Eigen::VectorXd::Constant(1, a), {Eigen::VectorXd::Constant(1, b)});
  for (double f : {5.0, 50.0, 200.0, 450.0}) {
    const double w = 2 * kPi * f * Ts;
    const auto r = m.frequency_response(0, std::vector<double>{f}, Ts)[0];
    EXPECT_NEAR(r.gain, b / std::sqrt(1 - 2 * a * std::cos(w) + a * a), 1e-14);
    EXPECT_NEAR(std::remainder(r.phase_rad - (-w - std::atan2(a * std::sin(w), 1 - a * std::cos(w))), 2 * kPi), 0.0, 1e-13);

    const int n = 4000;
    Eigen::MatrixXd u(n, 1);
    for (int k = 0; k < n; ++k) u(k, 0) = std::sin(2 * kPi * f * k * Ts);
    const Eigen::VectorXd y = m.simulate(u, Eigen::VectorXd::Zero(1));
    std::vector<double> tail(y.data() + 2000, y.data() + n);
    const Harmonic h = first_harmonic(tail, 2000 * Ts, Ts, f);
    EXPECT_NEAR(h.amplitude, r.gain, 1e-9 * r.gain) << f;
    EXPECT_NEAR(std::remainder(h.phase_rad - r.phase_rad, 2 * kPi), 0.0, 1e-9) << f;
  }
}

TEST(ArxModel, ConstantInputSettlesToTheSteadyState) {
  const ArxModel m = resonant(0.9, 0.3);
  Eigen::Vector2d u0(1.5, -2.0);
  // (c + (0.5 + 0.3)·1.5 − 0.2·(−2)) / (1 − a1 − a2)
  const double expected = (0.1 + 0.8 * 1.5 + 0.4) / (1 - m.a().sum());
  EXPECT_NEAR(m.steady_state_output(u0), expected, 1e-14);
  Eigen::MatrixXd u = u0.transpose().replicate(600, 1);
  const Eigen::VectorXd y = m.simulate(u, Eigen::VectorXd::Zero(2));
  EXPECT_NEAR(y(599), expected, 1e-12);  // 0.9^600 ≈ 3e-28 of the start
  ArxModel::State s = m.rest_state(u0);
  EXPECT_NEAR(m.step(s, u0), expected, 1e-14);
  EXPECT_EQ(m.direct_feedthrough(0), 0.5);
  EXPECT_EQ(m.direct_feedthrough(1), 0.0);  // delayed by one sample
}

TEST(ArxModel, ParametersRoundTripWithTheirNames) {
  const ArxModel m = resonant(0.9, 0.3);
  const Eigen::VectorXd theta = m.parameters(true);
  ASSERT_EQ(theta.size(), 6);
  const ArxModel back = ArxModel::from_parameters(m.orders(), theta, true);
  EXPECT_EQ(back.parameters(true), theta);
  EXPECT_EQ(m.parameter_names(true), (std::vector<std::string>{"a1", "a2", "b0_0", "b0_1", "b1_0", "c"}));
}

TEST(ArxOrders, BadOrdersNameTheField) {
  EXPECT_THROW(ArxOrders({-1, {1}, {0}}).check("fit.orders"), InputError);
  try {
    ArxOrders{2, {1, 2}, {0}}.check("fit.orders");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "fit.orders.delay = 1 values: expected one per input (2)");
  }
}

}  // namespace
}  // namespace panto::rom
