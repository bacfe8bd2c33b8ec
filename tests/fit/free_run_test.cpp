#include "fit/free_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/error.h"
#include "fit/validation.h"
#include "tests/fit/test_systems.h"

namespace panto::fit {
namespace {
namespace fs = std::filesystem;

constexpr double kTs = 1e-3;
constexpr double kNoiseSigma = 0.5;  // N/m, white, added to the lift

// The known system of test_systems.h as a model file in physical units: heave (offset 1 mm,
// scale 2 mm) and velocity (scale 0.05 m/s) in, lift per span 40 N/m + 5 N/m × G u out.
rom::SurrogateModel physical_model() {
  rom::SurrogateModel m;
  m.sample_time_s = kTs;
  m.inputs = {{"heave", "m", 0.001, 0.002}, {"velocity", "m/s", 0.0, 0.05}};
  rom::OutputModel out;
  out.name = "lift";
  out.mean = 40;
  out.scale = 5;
  out.model = testing::true_system();
  m.outputs = {out};
  return m;
}

// A run of the model's own noise-free output plus white noise of σ = kNoiseSigma; `clean`
// gets the output without the noise.
TrainingRun noisy_run(const std::string& name, Eigen::Index n, std::uint64_t seed, Eigen::VectorXd* clean) {
  std::mt19937_64 engine(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd un(n, 2);
  for (Eigen::Index k = 0; k < n; ++k) un.row(k) << normal(engine), normal(engine);
  TrainingRun r{name, "hash:" + name, Eigen::MatrixXd(n, 2), Eigen::MatrixXd(n, 1)};
  r.start_time_s = 0.25;
  r.u.col(0) = (0.001 + 0.002 * un.col(0).array()).matrix();
  r.u.col(1) = 0.05 * un.col(1);
  *clean = (40.0 + 5.0 * testing::true_system().simulate(un, Eigen::VectorXd::Zero(2)).array()).matrix();
  r.y.col(0) = *clean;
  for (Eigen::Index k = 0; k < n; ++k) r.y(k, 0) += kNoiseSigma * normal(engine);
  return r;
}

TrainingSet set_of(const std::vector<TrainingRun>& runs) {
  TrainingSet s(kTs, {{"heave", "m"}, {"velocity", "m/s"}}, {{"lift", "N/m"}});
  for (const auto& r : runs) s.add_run(r);
  return s;
}

// With the exact model, the free run is the noise-free output (its first lags from the noisy
// measurement decay with the poles' radius 0.84, so after 200 samples 0.84^200 ≈ 1e-15 of
// them is left), the residual is the added white noise, whose one-sided PSD is flat at
// 2 σ² Ts; and the fit % is the one fit/validation.h computes on the normalised set.
TEST(FreeRun, ExactModelLeavesTheAddedNoiseAndItsFlatSpectrum) {
  const rom::SurrogateModel m = physical_model();
  Eigen::VectorXd clean;
  const TrainingSet set = set_of({noisy_run("a", 20000, 3, &clean)});
  const std::vector<FreeRun> f = free_runs(m, set, true);
  ASSERT_EQ(f.size(), 1u);
  const int n0 = m.outputs[0].model.orders().first_free_sample();
  EXPECT_EQ(n0, 2);
  ASSERT_EQ(f[0].measured.size(), 20000 - n0);
  EXPECT_TRUE(f[0].validation);
  EXPECT_DOUBLE_EQ(f[0].start_time_s, 0.25 + n0 * kTs);
  EXPECT_EQ(f[0].measured, set.runs()[0].y.col(0).tail(20000 - n0));
  for (Eigen::Index k = 200; k < f[0].simulated.size(); ++k) ASSERT_NEAR(f[0].simulated(k), clean(k + n0), 1e-9) << k;

  ChannelScaling sc;
  sc.input_offset = Eigen::Vector2d(0.001, 0.0);
  sc.input_scale = Eigen::Vector2d(0.002, 0.05);
  sc.output_mean = Eigen::VectorXd::Constant(1, 40.0);
  sc.output_scale = Eigen::VectorXd::Constant(1, 5.0);
  const rom::ValidationRecord v = validate(set.normalised(sc), 0, m.outputs[0].model, rom::ArNoise(), {}, &sc);
  EXPECT_NEAR(f[0].fit_percent, v.fit_percent, 1e-9);

  const ResidualPsd p = residual_psd({&f[0]});
  EXPECT_EQ(p.segment_length, 4096);  // the largest power of two ≤ 19 998 / 4, capped at 4096
  EXPECT_EQ(p.segments, 8);           // (19 998 − 4096) / 2048 + 1
  double mean = 0;
  for (std::size_t k = 1; k + 1 < p.psd.size(); ++k) mean += p.psd[k];
  mean /= double(p.psd.size() - 2);
  // 8 segments × 2047 bins, about half of them independent (Hann, 50 % overlap): the mean is
  // within ~1.5 % of the level at one σ; 5 % is three of them
  EXPECT_NEAR(mean, 2 * kNoiseSigma * kNoiseSigma * kTs, 0.05 * 2 * kNoiseSigma * kNoiseSigma * kTs);
}

// The files keep every sample of a short run and every 2nd of a 30 000-sample one (the 20 000
// rows a file may hold), with the times of the samples kept; they read back as written, the
// PSD of every sample with them; a CSV in MODEL/fit/ that is not one of them is refused.
TEST(FreeRun, FilesRoundTripAndThinLongRecords) {
  const rom::SurrogateModel m = physical_model();
  Eigen::VectorXd clean;
  const TrainingSet set = set_of({noisy_run("short run", 3000, 5, &clean), noisy_run("long", 30000, 6, &clean)});
  const std::vector<FreeRun> f = free_runs(m, set, false);
  const fs::path dir = fs::temp_directory_path() / "panto_free_run_files";
  fs::remove_all(dir);
  EXPECT_TRUE(read_fit_records(dir).runs.empty());
  const auto files = write_fit_records(dir, f);
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].filename(), "lift_short_run.csv");
  EXPECT_EQ(files[2].filename(), "lift_residual_psd.csv");
  const FitRecords r = read_fit_records(dir);
  ASSERT_EQ(r.runs.size(), 2u);  // sorted by file name: long, short run
  const FreeRun &lg = r.runs[0], &sh = r.runs[1];
  EXPECT_EQ(sh.run, "short run");
  EXPECT_EQ(sh.every, 1);
  EXPECT_EQ(sh.measured, f[0].measured);
  EXPECT_EQ(sh.simulated, f[0].simulated);
  EXPECT_FALSE(sh.validation);
  EXPECT_EQ(sh.unit, "N/m");
  EXPECT_NEAR(sh.fit_percent, f[0].fit_percent, 1e-7);  // metadata keeps 10 digits
  EXPECT_EQ(lg.every, 2);
  ASSERT_EQ(lg.measured.size(), 14999);  // 29 998 samples, every 2nd
  for (Eigen::Index k = 0; k < lg.measured.size(); ++k) ASSERT_EQ(lg.measured(k), f[1].measured(2 * k));
  const ResidualPsd whole = residual_psd({&f[0], &f[1]});
  ASSERT_EQ(r.residual_psd.count("lift"), 1u);
  EXPECT_EQ(r.residual_psd.at("lift").psd, whole.psd);
  EXPECT_EQ(r.residual_psd.at("lift").segments, whole.segments);
  EXPECT_EQ(whole.segment_length, 512);  // from the shorter run: ≤ 2998 / 4

  std::ofstream(dir / "fit" / "notes.csv") << "# kind: other\nx\n1\n";
  try {
    read_fit_records(dir);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("notes.csv: kind = 'other'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace panto::fit
