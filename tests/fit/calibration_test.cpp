// fit/calibration.h: a fitted model's loads set to another source's mean and σ on a span, its
// dynamics kept.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "fit/calibration.h"
#include "tests/rom/test_models.h"

namespace panto::fit {
namespace {
namespace fs = std::filesystem;

TEST(Calibration, SetsEachOutputsMeanAndSigmaOnItsSpanAndKeepsItsDynamics) {
  const rom::SurrogateModel fitted = rom::testing::two_body_model(/*with_constant=*/true);
  const rom::SurrogateModel m = calibrate(fitted, {{"strip_lift", 1.2, -18.0, 1.2}}, "a 3D run", "calibrated");
  const rom::OutputModel& before = fitted.outputs[0];
  const rom::OutputModel& strip = m.outputs[0];
  // the load at input 0: mean + scale · c, per span
  EXPECT_NEAR(strip.mean + strip.scale * strip.model.c(), -18.0 / 1.2, 1e-12);
  EXPECT_NEAR(strip.noise.sigma() * strip.scale, 1.2 / 1.2, 1e-12);
  // the dynamics are the fitted ones: G, the noise's spectrum shape, the scales
  EXPECT_EQ(strip.model.a(), before.model.a());
  EXPECT_EQ(strip.model.b()[0], before.model.b()[0]);
  EXPECT_EQ(strip.noise.coefficients(), before.noise.coefficients());
  EXPECT_EQ(strip.scale, before.scale);
  EXPECT_NEAR(strip.noise.psd(100, m.sample_time_s) / before.noise.psd(100, m.sample_time_s),
              std::pow(strip.noise.sigma() / before.noise.sigma(), 2), 1e-9);
  // an output not named is untouched
  EXPECT_EQ(m.outputs[1].mean, fitted.outputs[1].mean);
  EXPECT_EQ(m.outputs[1].noise.innovation_variance(), fitted.outputs[1].noise.innovation_variance());
  ASSERT_TRUE(m.calibration.has_value());
  EXPECT_EQ(m.calibration->source, "a 3D run");
  EXPECT_EQ(m.calibration->base_model, fitted.description);
  EXPECT_EQ(m.description, "calibrated");
  ASSERT_EQ(m.calibration->outputs.size(), 1u);
  const auto& r = m.calibration->outputs[0];
  EXPECT_EQ(r.mean_before, before.mean);
  EXPECT_NEAR(r.sigma_before, before.noise.sigma() * before.scale, 1e-12);
  EXPECT_NEAR(r.noise_scale * r.sigma_before, 1.0, 1e-12);
}

// A dimensionless model is calibrated as the physical model of the targets' speed.
TEST(Calibration, MakesADimensionlessModelThePhysicalOneOfTheTargetsSpeed) {
  rom::SurrogateModel d = rom::testing::two_body_model();
  d.form = rom::SurrogateForm::kDimensionless;
  d.reduced_sample_time = 0.25;
  d.reference_length_m = 0.2;
  d.inputs = {{"strip_heave", "m", 0.0, 0.05}, {"strip_velocity", "m/s", 0.0, 0.001}};
  d.outputs[0].unit = d.outputs[1].unit = "N/m";
  d.sample_time_s = 0;
  const double U = 250 / 3.6;
  const rom::SurrogateModel m = calibrate(d, {{"strip_lift", 1.2, -56.0, 3.3}}, "s", "", U, 1.2);
  EXPECT_EQ(m.form, rom::SurrogateForm::kPhysical);
  EXPECT_NEAR(m.sample_time_s, 0.25 * 0.2 / U, 1e-15);
  EXPECT_NEAR(m.outputs[0].mean, -56.0 / 1.2, 1e-12);
  EXPECT_NEAR(m.outputs[0].noise.sigma() * m.outputs[0].scale, 3.3 / 1.2, 1e-12);
  EXPECT_NE(m.calibration->base_model.find(" m/s"), std::string::npos);  // the physical model's description
}

TEST(Calibration, IsRecordedInTheModelFile) {
  const rom::SurrogateModel m =
      calibrate(rom::testing::two_body_model(), {{"strip_lift", 1.2, -18.0, 1.2}, {"support_lift", 1.94, 12.0, 2.0}}, "src");
  const fs::path dir = fs::temp_directory_path() / "panto_calibration_roundtrip";
  fs::remove_all(dir);
  rom::write_surrogate(dir, m);
  const rom::SurrogateModel back = rom::read_surrogate(dir);
  ASSERT_TRUE(back.calibration.has_value());
  EXPECT_EQ(*back.calibration, *m.calibration);
  EXPECT_EQ(back.outputs[1].noise.innovation_variance(), m.outputs[1].noise.innovation_variance());
  // a model without calibration has no such key
  rom::write_surrogate(dir, rom::testing::two_body_model());
  EXPECT_FALSE(rom::read_surrogate(dir).calibration.has_value());
  fs::remove_all(dir);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Calibration, BadCalibrationsGiveOneClearLine) {
  const rom::SurrogateModel fitted = rom::testing::two_body_model();
  EXPECT_EQ(error_of([&] { calibrate(fitted, {{"drag", 1.2, 0, 1}}, "s"); }),
            "output[0].name = \"drag\": the model has no such output (expected one of strip_lift, support_lift)");
  EXPECT_NE(error_of([&] { calibrate(fitted, {{"strip_lift", 1.2, 0, 1}, {"strip_lift", 1, 0, 1}}, "s"); }).find("named twice"),
            std::string::npos);
  rom::SurrogateModel dimensionless = fitted;
  dimensionless.form = rom::SurrogateForm::kDimensionless;
  EXPECT_NE(error_of([&] { calibrate(dimensionless, {{"strip_lift", 1.2, 0, 1}}, "s"); }).find("speed_kmh: required"),
            std::string::npos);
  EXPECT_NE(error_of([&] { calibrate(fitted, {{"strip_lift", 1.2, 0, 1}}, "s", "", 69.4); }).find("only for a dimensionless"),
            std::string::npos);
  // the file: a missing target, a negative sigma, an unknown key
  const fs::path dir = fs::temp_directory_path() / "panto_calibration_files";
  fs::create_directories(dir);
  auto file_error = [&](const std::string& text) {
    std::ofstream(dir / "c.toml") << text;
    return error_of([&] { CalibrationSpec::from_file(dir / "c.toml"); });
  };
  const std::string head = "[calibration]\nmodel = \"m\"\nsource = \"s\"\n";
  EXPECT_NE(file_error(head + "[[output]]\nname = \"strip_lift\"\nspan_m = 1.2\nmean_N = -1\n").find("output[0].std_N"),
            std::string::npos);
  EXPECT_NE(file_error(head + "[[output]]\nname = \"strip_lift\"\nspan_m = 1.2\nmean_N = -1\nstd_N = -2\n").find("std_N = -2"),
            std::string::npos);
  EXPECT_NE(file_error(head).find("[[output]]"), std::string::npos);
  EXPECT_NE(file_error(head + "scale = 2\n[[output]]\nname = \"a\"\nspan_m = 1\nmean_N = 0\nstd_N = 0\n").find("scale"),
            std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace panto::fit
