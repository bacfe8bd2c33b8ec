// `panto report MODEL` end to end without a CFD run: two run directories made as a hifi run
// writes them (timeseries/motion.csv, forces.csv, case.resolved.toml) from a known system,
// a model trained from one and validated on the other (`panto rom train`), a POD with its
// raster added to the model file, and the report of the model directory.
#include "app/model_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "app/rom_commands.h"
#include "core/csv.h"
#include "core/json.h"
#include "rom/ar_noise.h"
#include "rom/arx_model.h"
#include "rom/surrogate_model.h"

namespace panto::app {
namespace {
namespace fs = std::filesystem;

constexpr double kDt = 1e-3;  // s, the runs' step and the model's sample time

fs::path tmp(const std::string& name) { return fs::temp_directory_path() / ("panto_model_report_test_" + name); }

// A run of the lift 30 N/m + 4 N/m × (G u + e): u white heave (σ 2 mm) and rate (σ 0.05 m/s),
// G = (q⁻¹ + 0.5 q⁻²) / (1 − 1.5 q⁻¹ + 0.7 q⁻²) on the heave and −0.8 on the rate, e an AR(2)
// with a 100 Hz peak (σ 0.2): a shedding-like residual.
void write_run(const fs::path& dir, Eigen::Index n, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd u(n, 2);
  for (Eigen::Index k = 0; k < n; ++k) u.row(k) << normal(engine), normal(engine);
  const rom::ArxModel g(rom::ArxOrders{2, {2, 1}, {1, 0}}, Eigen::Vector2d(1.5, -0.7),
                        {Eigen::Vector2d(1.0, 0.5), Eigen::VectorXd::Constant(1, -0.8)});
  const double r = 0.95, w = 2 * std::numbers::pi * 100 * kDt;
  const rom::ArNoise shape(Eigen::Vector2d(2 * r * std::cos(w), -r * r), 1.0);
  const rom::ArNoise e(shape.coefficients(), 0.04 / shape.variance());
  const Eigen::VectorXd y = g.simulate(u, Eigen::VectorXd::Zero(2)) + e.simulate(n, seed + 1);
  CsvTable motion, forces;
  std::vector<double> t, heave, rate, lift;
  for (Eigen::Index k = 0; k < n; ++k) {
    t.push_back(double(k) * kDt);
    heave.push_back(0.002 * u(k, 0));
    rate.push_back(0.05 * u(k, 1));
    lift.push_back(30.0 + 4.0 * y(k));
  }
  motion.add_column("time_s", t);
  motion.add_column("y_m", heave);
  motion.add_column("v_mps", rate);
  forces.add_column("time_s", t);
  forces.add_column("Fy_N_per_m", lift);
  fs::remove_all(dir);
  write_csv(dir / "timeseries" / "motion.csv", motion);
  write_csv(dir / "timeseries" / "forces.csv", forces);
  std::ofstream(dir / "case.resolved.toml") << "[case]\nname = \"" << dir.filename().string() << "\"\n";
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + part.size())) ++n;
  return n;
}

// A POD of three travelling waves (six modes) on a 12 × 8 raster (the corner point left out), with a measured
// frequency point for the Bode plot, added to the trained model.
void add_pod_and_frequency_point(const fs::path& model) {
  rom::SurrogateModel m = rom::read_surrogate(model);
  const int nx = 12, ny = 8, snapshots = 10;
  Eigen::MatrixXd X(nx * ny, snapshots);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      for (int s = 0; s < snapshots; ++s) X(i + nx * j, s) = 1.0 + std::sin(0.6 * i - 0.5 * s) * std::cos(0.3 * j) +
                                 0.5 * std::sin(1.3 * i - 1.1 * s) * std::sin(0.7 * j) +
                                 0.25 * std::cos(0.4 * i + 0.9 * j - 1.7 * s);
  std::vector<bool> excluded(nx * ny, false);
  excluded[0] = true;
  rom::PodField pod{"p", "m2/s2", rom::Pod::compute(X, Eigen::VectorXd::Constant(nx * ny, 1e-4), excluded, 6)};
  pod.raster = rom::PodRaster{nx, ny, Eigen::Vector2d(0.005, -0.035), Eigen::Vector2d(0.01, 0.01)};
  m.pod.push_back(pod);
  const std::complex<double> g = m.outputs[0].model.frequency_response(0, 50.0, kDt);
  const double to_physical = m.outputs[0].scale / m.inputs[0].scale;
  m.outputs[0].validation.frequency.push_back(
      {0, 50.0, 1.05 * std::abs(g) * to_physical, std::abs(g) * to_physical, 1 / 1.05, 0.02});
  rom::write_surrogate(model, m);
}

TEST(ModelReport, TrainedModelReportEmbedsAndNamesEveryImage) {
  write_run(tmp("train"), 4000, 11);
  write_run(tmp("valid"), 3000, 12);
  std::ofstream(tmp("train.toml")) << "[train]\nname = \"known system\"\nsample_time_s = 0.001\nruns = [\"" +
                                          tmp("train").string() + "\"]\nvalidation_runs = [\"" + tmp("valid").string() +
                                          "\"]\n"
                                          "[[input]]\nname = \"heave_m\"\nunit = \"m\"\ncolumn = \"y_m\"\n"
                                          "[[input]]\nname = \"rate_mps\"\nunit = \"m/s\"\ncolumn = \"v_mps\"\n"
                                          "[[output]]\nname = \"lift\"\ncolumn = \"Fy_N_per_m\"\n"
                                          "[model]\nna = [2]\nnb = [2]\ndelays = [1, 0]\nnoise_order = 4\n";
  const fs::path model = tmp("model");
  fs::remove_all(model);
  rom_train(tmp("train.toml"), model, true);
  // the free run on the validation run, the residual PSD, nothing of the training run
  EXPECT_TRUE(fs::exists(model / "fit" / "lift_panto_model_report_test_valid.csv"));
  EXPECT_TRUE(fs::exists(model / "fit" / "lift_residual_psd.csv"));
  EXPECT_FALSE(fs::exists(model / "fit" / "lift_panto_model_report_test_train.csv"));
  add_pod_and_frequency_point(model);

  EXPECT_TRUE(is_model_directory(model));
  EXPECT_FALSE(is_model_directory(tmp("train")));
  const fs::path page = write_model_report(model);
  EXPECT_EQ(page, model / "report.html");
  const std::string html = text_of(page);
  const Json index = read_json(model / "images" / "index.json");
  std::vector<std::string> files;
  for (const Json& e : index) files.push_back(e["file"].get<std::string>());
  for (const char* expected :
       {"free_run_lift_panto_model_report_test_valid.png", "residual_psd_lift.png", "poles_lift.png", "bode_heave_m_lift.png",
        "bode_rate_mps_lift.png", "pod_energy_p.png", "pod_mean_p.png", "pod_mode_p_1.png", "pod_mode_p_4.png"})
    EXPECT_NE(std::find(files.begin(), files.end(), expected), files.end()) << expected;
  EXPECT_FALSE(fs::exists(model / "images" / "pod_mode_p_5.png"));  // the first four modes
  for (const std::string& f : files) {
    EXPECT_GT(fs::file_size(model / "images" / f), 5000u) << f;
    EXPECT_NE(html.find("(images/" + f + ")"), std::string::npos) << f;
  }
  EXPECT_EQ(count(html, "src=\"data:image/png;base64,"), files.size());  // self-contained
  EXPECT_EQ(count(html, "src=\"http"), 0u);
  for (const char* part : {"Coefficients of lift", "standard error", "fnv1a64:", "panto_model_report_test_valid",
                           "Frequency checks (validation)", "natural frequency (Hz)", "12 × 8 at 0.01 × 0.01 m"})
    EXPECT_NE(html.find(part), std::string::npos) << part;
  EXPECT_EQ(html.find("No fit records"), std::string::npos);

  // a model without MODEL/fit/ (trained before it existed): the report says so, no free-run image
  fs::remove_all(model / "fit");
  fs::remove_all(model / "images");
  const std::string bare = text_of(write_model_report(model));
  EXPECT_NE(bare.find("No fit records"), std::string::npos);
  EXPECT_FALSE(fs::exists(model / "images" / "free_run_lift_panto_model_report_test_valid.png"));
  EXPECT_TRUE(fs::exists(model / "images" / "residual_psd_lift.png"));  // the AR model alone
}

}  // namespace
}  // namespace panto::app
