#include "pcs/plausibility.h"

#include <iostream>

#include <gtest/gtest.h>

#include "pcs/simulation.h"

namespace panto::pcs {
namespace {

PcsCase read(const std::string& toml) {
  Config c = Config::from_string(toml, "case.toml");
  return PcsCase::from_config(c.root(), c);
}

std::vector<std::string> codes(const std::vector<Warning>& w) {
  std::vector<std::string> out;
  for (const auto& x : w) out.push_back(x.code);
  return out;
}

bool has(const std::vector<Warning>& w, const std::string& code, const std::string& words = "") {
  for (const auto& x : w)
    if (x.code == code && x.text().find(words) != std::string::npos) return true;
  return false;
}

const char* kEn50318 = "[pantograph]\npreset = \"en50318\"\n";

TEST(Plausibility, ThePresetsAndDefaultsWarnOfNothing) {
  for (const char* preset : {"li2025_table1", "pombo2012", "en50318"}) {
    const PcsCase c = read(std::string("[pantograph]\npreset = \"") + preset + "\"\n");
    EXPECT_TRUE(case_warnings(c).empty()) << preset << ": " << case_warnings(c).front().text();
  }
}

TEST(Plausibility, AFrameOf15000kg) {
  const auto w = case_warnings(read("[pantograph]\npreset = \"en50318\"\nmasses_kg = [15000, 7.2]\n"));
  ASSERT_EQ(codes(w), std::vector<std::string>{"pantograph_mass"});
  EXPECT_EQ(w[0].text(),
            "pantograph_mass: mass frame (pantograph.masses_kg[0]) = 15000 kg is outside 0.5-50 kg (the range of real "
            "pantographs' lumped models, docs/catenary.md)");
}

TEST(Plausibility, SpringsAndDampersOutsideTheRange) {
  const auto w = case_warnings(read("[pantograph]\npreset = \"en50318\"\nstiffness_N_per_m = [5000, 4200]\n"
                                    "damping_Ns_per_m = [90, 5000]\n"));
  EXPECT_TRUE(has(w, "pantograph_stiffness", "stiffness_N_per_m[0]) = 5000 N/m is outside 0-1000 N/m for the spring "
                                             "to the roof"));
  EXPECT_TRUE(has(w, "pantograph_damping", "damping_Ns_per_m[1]) = 5000 N s/m is above 1000"));
  const auto soft = case_warnings(read("[pantograph]\npreset = \"en50318\"\nstiffness_N_per_m = [50, 100]\n"));
  EXPECT_TRUE(has(soft, "pantograph_stiffness", "stiffness_N_per_m[1]) = 100 N/m is outside 1000-200000 N/m"));
}

TEST(Plausibility, AGivenUpliftOf012N) {
  const PcsCase c = read(std::string(kEn50318) + "uplift = \"given\"\nuplift_N = 0.12\n");
  EXPECT_TRUE(has(case_warnings(c), "static_uplift", "pantograph.uplift_N = 0.12 N is outside 40-300 N"));
  EXPECT_TRUE(case_warnings(read(std::string(kEn50318) + "uplift = \"given\"\nuplift_N = 120\n")).empty());
}

TEST(Plausibility, ATargetUpliftOutsideTheRange) {
  const PcsCase c = read(kEn50318);
  ContactStatistics s;
  s.uplift_N = 350;
  EXPECT_TRUE(has(result_warnings(c, s), "static_uplift", "is 350 N, outside 40-300 N"));
  s.uplift_N = 160;
  EXPECT_TRUE(result_warnings(c, s).empty());
}

TEST(Plausibility, LossOfContactAboveTwoPerCent) {
  const PcsCase c = read(kEn50318);
  ContactStatistics s;
  s.uplift_N = 120;
  s.raw.loss_of_contact_percent = 2.5;
  EXPECT_TRUE(has(result_warnings(c, s), "loss_of_contact", "off the wire 2.5 % of the evaluation window"));
  s.raw.loss_of_contact_percent = 1.9;
  EXPECT_TRUE(result_warnings(c, s).empty());
}

TEST(Plausibility, ATimeStepOf10msIsTooCoarseForTheFilter) {
  const auto w = case_warnings(read(std::string(kEn50318) + "[run]\ntime_step_s = 1e-2\n"));
  // 1 / (0.01 · 20 Hz) = 5 steps per period of the cut-off; 20 needs 2.5 ms.
  EXPECT_TRUE(has(w, "time_step", "run.time_step_s = 0.01 s gives 5 steps per period of the 20 Hz low-pass"));
  EXPECT_TRUE(has(w, "time_step", "use at most 0.0025 s"));
  // The derived stride is 1 there, and 5 samples per period are still too few for the output.
  EXPECT_TRUE(has(w, "output_sampling", "sampled every 0.01 s, 5 samples per period of the 20 Hz low-pass"));
}

TEST(Plausibility, TheDropperPassingCanSetTheStep) {
  // 450 km/h over droppers 2 m apart: 62.5 Hz; 20 steps need 0.8 ms, Δt = 2 ms gives 8.
  const auto w = case_warnings(read(std::string(kEn50318) + "[catenary]\ndropper_spacing_m = 2\n[run]\nspeed_kmh = 450\n"
                                                            "time_step_s = 2e-3\n"));
  EXPECT_TRUE(has(w, "time_step", "8 steps per period of the dropper passing, 62.5 Hz")) << w.front().text();
}

TEST(Plausibility, TheStiffestModeOnTheWireCanSetTheStep) {
  // Table 1's strip (1.55 kg) pressed on k0 = 1e6 N/m: a mode near sqrt(1.2e6/1.55)/2π ≈ 140 Hz.
  const PcsCase c = read("[catenary]\nk0_N_per_m = 1e6\n[run]\ntime_step_s = 1e-3\n");
  const double f = c.pantograph.modes(c.stiffness.max_over_period()).frequency_Hz.back();
  EXPECT_GT(f, 100);
  EXPECT_TRUE(has(case_warnings(c), "time_step", "the pantograph's highest mode on the wire"));
}

TEST(Plausibility, AnOutputStrideTooLargeForTheFilter) {
  const auto w = case_warnings(read(std::string(kEn50318) + "[run]\noutput_stride = 100\n"));
  // 1e-4 · 100 = 10 ms: 5 samples per 20 Hz period.
  ASSERT_EQ(codes(w), std::vector<std::string>{"output_sampling"});
  EXPECT_NE(w[0].text().find("leave output_stride out for 50 samples per period"), std::string::npos) << w[0].text();
}

TEST(Plausibility, AWindowOfPartSpans) {
  const auto w = case_warnings(read(std::string(kEn50318) + "[run]\nwindow_unit = \"span\"\nevaluation = 2.5\n"));
  EXPECT_TRUE(has(w, "evaluation_window", "the evaluation window is 2.5 spans"));
}

TEST(Plausibility, PassingFrequencies) {
  const PcsCase c = read(std::string(kEn50318) + "[catenary]\nspan_m = 54\ndropper_spacing_m = 6.75\n");
  EXPECT_NEAR(span_passing_Hz(c), 300 / 3.6 / 54, 1e-12);
  EXPECT_NEAR(dropper_passing_Hz(c), 300 / 3.6 / 6.75, 1e-12);
}

}  // namespace
}  // namespace panto::pcs
