#include "fit/excitation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <numbers>

#include "core/error.h"

namespace panto::fit {
namespace {

// The training runs' inputs (studies/surrogate_training/README.md): the pan-head heave on
// lines 1, 5, 9 and the gap on 3, 7, 11 of 10 Hz, from 0.024 s with a 10 ms ramp.
Multisine heave() { return Multisine::schroeder(0.1, {1, 5, 9}, 3e-3, 0.024, 0.01); }
Multisine gap() { return Multisine::schroeder(0.1, {3, 7, 11}, 0.5e-3, 0.024, 0.01); }
// The strong set (linearity): the same lines at twice the heave and four times the gap, other
// phases (the README's table).
Multisine with_phases(Multisine m, double amplitude, std::vector<double> phases) {
  m.amplitude.assign(m.harmonics.size(), amplitude);
  m.phase_rad = std::move(phases);
  return m;
}
Multisine strong_heave() { return with_phases(heave(), 6e-3, {0.7, 2.9, 4.4}); }
Multisine strong_gap() { return with_phases(gap(), 2e-3, {1.9, 5.3, 0.4}); }

TEST(Multisine, IsPeriodicPastItsRampWithItsLinesAloneAndTheirAmplitudes) {
  const Multisine m = heave();
  for (double t : {0.04, 0.0713, 0.1, 0.2})
    EXPECT_NEAR(m.value(t + m.period_s), m.value(t), 1e-15) << t;
  // DFT over one period after the ramp, 1000 samples: |Y_n| = A/2 at the lines, 0 elsewhere
  const int N = 1000;
  const double t1 = 0.034 + 0.1;
  for (int n = 0; n <= 15; ++n) {
    std::complex<double> Y = 0;
    for (int i = 0; i < N; ++i)
      Y += m.value(t1 + 0.1 * i / N) * std::exp(std::complex<double>(0, -2 * std::numbers::pi * n * i / N));
    const bool line = n == 1 || n == 5 || n == 9;
    EXPECT_NEAR(std::abs(Y) / N, line ? 1.5e-3 : 0.0, 1e-12) << "line " << n;
  }
  EXPECT_TRUE(disjoint_lines(heave(), gap()));
  EXPECT_FALSE(disjoint_lines(heave(), Multisine::schroeder(0.1, {2, 5}, 1e-3, 0, 0)));
}

TEST(Multisine, RateIsTheDerivativeRampIncluded) {
  const Multisine m = gap();
  for (double t : {0.0241, 0.028, 0.0339, 0.05, 0.31}) {
    const double h = 1e-7;
    EXPECT_NEAR(m.rate(t), (m.value(t + h) - m.value(t - h)) / (2 * h), 1e-6 * 0.5e-3 * 2 * std::numbers::pi * 110) << t;
  }
  EXPECT_EQ(m.value(0.024), 0.0);
  EXPECT_EQ(m.rate(0.01), 0.0);
}

TEST(Multisine, BadDesignNamesTheField) {
  EXPECT_THROW(Multisine::schroeder(0.0, {1}, 1e-3, 0, 0), InputError);
  EXPECT_THROW(Multisine::schroeder(0.1, {}, 1e-3, 0, 0), InputError);
  EXPECT_THROW(Multisine::schroeder(0.1, {1, 1}, 1e-3, 0, 0), InputError);
  EXPECT_THROW(Multisine::schroeder(0.1, {0, 2}, 1e-3, 0, 0), InputError);
  try {
    Multisine::schroeder(0.1, {1}, -1, 0, 0, "excitation.gap");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("excitation.gap.amplitude = -1: must be > 0"), std::string::npos);
  }
}

// The committed tables of studies/surrogate_training are these designs, sampled every 50 µs to
// 0.424 s (support: the heave; strip: heave + gap), to the 12 digits they were written with.
TEST(Multisine, TheTrainingTablesAreThisDesign) {
  const std::filesystem::path dir = std::filesystem::path(PANTO_SOURCE_DIR) / "studies/surrogate_training";
  const std::vector<std::pair<const char*, std::vector<Multisine>>> bodies = {
      {"support_motion.csv", {heave()}},
      {"strip_motion.csv", {heave(), gap()}},
      {"strong_support_motion.csv", {strong_heave()}},
      {"strong_strip_motion.csv", {strong_heave(), strong_gap()}}};
  for (const auto& [file, parts] : bodies) {
    SCOPED_TRACE(file);
    const CsvTable committed = read_csv(dir / file);
    const CsvTable made = motion_table(parts, 5e-5, 0.424);
    ASSERT_EQ(committed.rows(), made.rows());
    for (std::size_t r = 0; r < made.rows(); ++r) {
      ASSERT_NEAR(committed.column("time_s")[r], made.column("time_s")[r], 1e-12);
      ASSERT_NEAR(committed.column("y_m")[r], made.column("y_m")[r], 1e-13);
      ASSERT_NEAR(committed.column("v_mps")[r], made.column("v_mps")[r], 1e-10);
    }
  }
}

}  // namespace
}  // namespace panto::fit
