// `panto compare`: two coupled runs' contact-force and strip statistics over one window after
// the release, a hifi run's clock shifted by its hold.
#include "app/coupled_compare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "core/error.h"

namespace panto::app {
namespace {
namespace fs = std::filesystem;

// A run directory with F = mean + amp (1 + growth t) sin(2π 10 t) and the strip at 1 mm sin, from
// t0 to t0 + 1 s on its own clock; hifi runs hold for `hold_s` first.
fs::path make_run(const std::string& name, bool hifi, double hold_s, double mean, double amp, double growth = 0) {
  const fs::path dir = fs::temp_directory_path() / ("panto_compare_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir / "timeseries");
  if (hifi) std::ofstream(dir / "case.resolved.toml") << "[motion]\ntype = 'pantograph'\nstart_s = " << hold_s << "\n";
  std::ofstream f(dir / "timeseries" / (hifi ? "pantograph.csv" : "pcs.csv"));
  f << "# a comment line\ntime_s,contact_force_N,x_contact_strip_m\n";
  for (int k = 0; k <= 10000; ++k) {
    const double t = 1e-4 * k;
    f << (t + (hifi ? hold_s : 0)) << "," << mean + amp * (1 + growth * t) * std::sin(2 * std::numbers::pi * 10 * t) << ","
      << 1e-3 * std::sin(2 * std::numbers::pi * 10 * t) << "\n";
  }
  return dir;
}

TEST(CoupledCompare, StatisticsOverTheWindowSinceTheRelease) {
  const fs::path hifi = make_run("hifi", true, 0.024, 200, 40);
  const fs::path same = make_run("same", false, 0, 202, 42);
  const fs::path off = make_run("off", false, 0, 210, 60);
  const Json j = compare_coupled_runs(hifi, same, {.from_s = 0.05, .to_s = 0.95});
  EXPECT_EQ(j["window_s"][0].get<double>(), 0.05);
  EXPECT_EQ(j["window_s"][1].get<double>(), 0.95);
  EXPECT_NEAR(j["statistics"]["contact_force_mean_N"]["reference"].get<double>(), 200, 0.01);
  EXPECT_NEAR(j["statistics"]["contact_force_std_N"]["reference"].get<double>(), 40 / std::sqrt(2.0), 0.01);
  EXPECT_NEAR(j["statistics"]["strip_displacement_std_mm"]["candidate"].get<double>(), 1 / std::sqrt(2.0), 1e-3);
  EXPECT_TRUE(j["pass"].get<bool>()) << j["table"].get<std::string>();
  const Json k = compare_coupled_runs(hifi, off, {.from_s = 0.05, .to_s = 0.95});
  EXPECT_FALSE(k["statistics"]["contact_force_mean_N"]["pass"].get<bool>());  // +5 %
  EXPECT_FALSE(k["statistics"]["contact_force_std_N"]["pass"].get<bool>());   // +50 %
  EXPECT_TRUE(k["statistics"]["strip_displacement_std_mm"]["pass"].get<bool>());
  EXPECT_FALSE(k["pass"].get<bool>());
}

// A reference whose σ grows between its halves widens the σ tolerance to that spread.
TEST(CoupledCompare, TheReferencesHalfToHalfSpreadWidensTheSigmaTolerance) {
  const fs::path drifting = make_run("drift", false, 0, 200, 40, 1.0);
  const fs::path other = make_run("other", false, 0, 200, 52);
  const Json j = compare_coupled_runs(drifting, other, {});
  const Json& s = j["statistics"]["contact_force_std_N"];
  EXPECT_GT(s["half_spread"].get<double>(), 0.1 * s["reference"].get<double>());
  EXPECT_EQ(s["tolerance"].get<double>(), s["half_spread"].get<double>());
}

TEST(CoupledCompare, AWindowOutsideTheRunsOrADirectoryWithoutHistoriesIsAnInputError) {
  const fs::path a = make_run("a", false, 0, 200, 40);
  EXPECT_THROW(compare_coupled_runs(a, a, {.from_s = 2.0, .to_s = 3.0}), InputError);
  EXPECT_THROW(compare_coupled_runs(a, fs::temp_directory_path(), {}), InputError);
}

}  // namespace
}  // namespace panto::app
