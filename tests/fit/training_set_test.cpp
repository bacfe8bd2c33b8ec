#include "fit/training_set.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"

namespace panto::fit {
namespace {

constexpr double kPi = std::numbers::pi;

// The flow's 8 µs step to Ts = 0.4 ms (M = 50; new Nyquist 1250 Hz, cut-off 625 Hz): a 100 Hz
// sine passes (|H|² = 1/(1 + (100/625)^8) = 1 − 4e-7) in phase (zero-phase filter), a 5 kHz
// sine, which would alias to 1 kHz, is removed (|H|² = 1/(1 + 8^8) = 6e-8). Away from the ends
// (20 samples, 8 ms = five periods of the cut-off: core/signal.h's mirror padding leaves an
// edge transient of 1e-4 at 4 ms, measured) the samples are the 100 Hz sine to 1e-5 (4e-7
// seen: the pass-band droop).
TEST(TrainingSet, DecimationRemovesWhatWouldAliasAndKeepsThePhase) {
  const double dt = 8e-6, Ts = 4e-4;
  const int n = 50 * 500;  // 0.2 s
  TrainingRun raw{"r", "h", Eigen::MatrixXd(n, 1), Eigen::MatrixXd(n, 1)};
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    raw.u(k, 0) = std::sin(2 * kPi * 100 * t) + std::sin(2 * kPi * 5000 * t);
    raw.y(k, 0) = 2 * std::cos(2 * kPi * 100 * t);
  }
  const TrainingRun d = decimate(raw, dt, Ts);
  ASSERT_EQ(d.samples(), 500);
  EXPECT_EQ(d.name, "r");
  for (int k = 20; k < 500 - 20; ++k) {
    const double t = k * Ts;
    ASSERT_NEAR(d.u(k, 0), std::sin(2 * kPi * 100 * t), 1e-5) << k;
    ASSERT_NEAR(d.y(k, 0), 2 * std::cos(2 * kPi * 100 * t), 2e-5) << k;
  }
  EXPECT_THROW(decimate(raw, dt, 4.1e-4), InputError);  // not a whole multiple of 8 µs
  EXPECT_THROW(decimate(raw, dt, Ts, 1.2), InputError);
  // M = 1 is a copy.
  EXPECT_EQ(decimate(raw, dt, dt).u, raw.u);
}

TEST(TrainingSet, RunsMustBeAlignedAndComplete) {
  TrainingSet set(1e-3, {{"heave", "m"}}, {{"lift", "N/m"}});
  auto msg = [&](TrainingRun r) -> std::string {
    try {
      set.add_run(std::move(r));
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_EQ(msg({"a", "", Eigen::MatrixXd::Zero(10, 2), Eigen::MatrixXd::Zero(10, 1)}),
            "training.runs['a'].inputs = 2 columns: expected 1");
  EXPECT_EQ(msg({"b", "", Eigen::MatrixXd::Zero(10, 1), Eigen::MatrixXd::Zero(9, 1)}),
            "training.runs['b'].outputs = 9 samples: expected as many as the inputs (10)");
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(10, 1);
  bad(3, 0) = std::nan("");
  EXPECT_EQ(msg({"c", "", bad, Eigen::MatrixXd::Zero(10, 1)}), "training.runs['c'] = a non-finite value: expected finite samples");
  EXPECT_EQ(msg({"d", "", Eigen::MatrixXd::Zero(10, 1), Eigen::MatrixXd::Zero(10, 1)}), "(no error)");
  EXPECT_EQ(msg({"d", "", Eigen::MatrixXd::Zero(10, 1), Eigen::MatrixXd::Zero(10, 1)}),
            "training.runs['d'] = a second run of that name: expected unique run names");
  EXPECT_THROW(TrainingSet(0.0, {}, {{"lift", "N/m"}}), InputError);
}

// Means and standard deviations over all runs together; a constant channel keeps scale 1.
TEST(TrainingSet, ScalingNormalisesEveryChannel) {
  TrainingSet set(1e-3, {{"heave", "m"}, {"flat", "m"}}, {{"lift", "N/m"}});
  Eigen::MatrixXd u1(2, 2), y1(2, 1), u2(2, 2), y2(2, 1);
  u1 << 1, 5, 3, 5;
  y1 << 10, 20;
  u2 << 5, 5, 7, 5;
  y2 << 30, 40;
  set.add_run({"a", "", u1, y1});
  set.add_run({"b", "", u2, y2});
  const ChannelScaling s = set.scaling();
  EXPECT_DOUBLE_EQ(s.input_offset(0), 4.0);
  EXPECT_DOUBLE_EQ(s.input_scale(0), std::sqrt(5.0));  // deviations −3, −1, 1, 3
  EXPECT_DOUBLE_EQ(s.input_scale(1), 1.0);
  EXPECT_DOUBLE_EQ(s.output_mean(0), 25.0);
  EXPECT_DOUBLE_EQ(s.output_scale(0), std::sqrt(125.0));
  const TrainingSet n = set.normalised(s);
  EXPECT_DOUBLE_EQ(n.runs()[1].u(1, 0), 3.0 / std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(n.runs()[0].y(0, 0), -15.0 / std::sqrt(125.0));
  EXPECT_EQ(set.subset({"b"}).runs().size(), 1u);
  EXPECT_THROW(set.subset({"c"}), InputError);
  EXPECT_EQ(set.output_segments(0).size(), 2u);
}

}  // namespace
}  // namespace panto::fit
