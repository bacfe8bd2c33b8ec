#include "pcs/pcs_case.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"

namespace panto::pcs {
namespace {

std::string error_of(const std::string& toml) {
  try {
    Config c = Config::from_string(toml, "case.toml");
    PcsCase::from_config(c.root(), c);
    c.check_all_keys_used();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// The defaults are the paper's model with the Table 2 reading of Eq. 8's k0 (docs/catenary.md):
// k0 printed as 82 300 N/m gives 40-65 % loss of contact, so a case without [catenary] now
// takes k0 from the mid-span string stiffness, as studies/pombo2012_table2 settles it.
TEST(PcsCase, DefaultsAreThePaperModelWithTheTable2Catenary) {
  Config c = Config::from_string("", "case.toml");
  const PcsCase pc = PcsCase::from_config(c.root(), c);
  EXPECT_EQ(pc.pantograph.dof(), 4);
  // k(L/2) = 4 (T_cw + T_mw) / L = 4 (20 000 + 16 000) / 50 = 2880 N/m; the shape of Eq. 8 at
  // x = 25 m (L = 50, L1 = 8): 1 − 0.467 + 0.083/√2 + 0.260 − 0.336/2.
  const double shape_mid = 1 - 0.467 + 0.083 / std::sqrt(2.0) + 0.260 - 0.336 / 2;
  EXPECT_NEAR(pc.stiffness.k0_N_per_m, 2880 / shape_mid, 1e-9);
  EXPECT_NEAR(pc.stiffness.at(25), 2880, 1e-9);
  EXPECT_DOUBLE_EQ(pc.period_m, 200);  // lcm(50, 8)
  EXPECT_NEAR(pc.target_mean_force_N, 157.3, 1e-9);  // 0.00097 · 300² + 70
  EXPECT_NE(c.resolved_toml().find("k0_from = 'midspan_string'"), std::string::npos) << c.resolved_toml();
  // 50 samples per period of the 20 Hz cut-off at Δt = 1e-4 s: every 10th step.
  EXPECT_EQ(pc.output_stride, 10);
}

TEST(PcsCase, MassNamesNameTheMasses) {
  Config c = Config::from_string("[pantograph]\npreset = \"custom\"\nmasses_kg = [15.0, 7.2]\n"
                                 "stiffness_N_per_m = [50, 4200]\ndamping_Ns_per_m = [90, 10]\n"
                                 "mass_names = [\"frame\", \"pan_head\"]\n",
                                 "case.toml");
  EXPECT_EQ(PcsCase::from_config(c.root(), c).pantograph.names, (std::vector<std::string>{"frame", "pan_head"}));
  const auto m = error_of("[pantograph]\npreset = \"en50318\"\nmass_names = [\"frame\", \"frame\"]\n");
  EXPECT_NE(m.find("pantograph.mass_names[1] = \"frame\": \"frame\" names two masses"), std::string::npos) << m;
  const auto n = error_of("[pantograph]\npreset = \"en50318\"\nmass_names = [\"frame\"]\n");
  EXPECT_NE(n.find("pantograph.mass_names = [ 'frame' ]: expected 2 names, one per mass"), std::string::npos) << n;
  const auto w = error_of("[pantograph]\npreset = \"en50318\"\nmass_names = [\"the frame\", \"head\"]\n");
  EXPECT_NE(w.find("pantograph.mass_names[0] = \"the frame\": expected a name of letters, digits and _"), std::string::npos)
      << w;
}

TEST(PcsCase, AGivenK0IsTheValueReading) {
  Config c = Config::from_string("[catenary]\nk0_N_per_m = 82300\n", "case.toml");
  const PcsCase pc = PcsCase::from_config(c.root(), c);
  EXPECT_EQ(pc.stiffness.k0_N_per_m, 82300);
  EXPECT_NE(c.resolved_toml().find("k0_from = 'value'"), std::string::npos) << c.resolved_toml();
}

TEST(PcsCase, ValueReadingWithoutK0) {
  const auto m = error_of("[catenary]\nk0_from = \"value\"\n");
  EXPECT_NE(m.find("catenary.k0_from = \"value\": needs catenary.k0_N_per_m"), std::string::npos) << m;
}

TEST(PcsCase, OutputStrideFollowsTheFilter) {
  // Δt = 1e-3 s: 50 samples per 20 Hz period is a 1 ms step, every step.
  Config c = Config::from_string("[run]\ntime_step_s = 1e-3\n", "case.toml");
  EXPECT_EQ(PcsCase::from_config(c.root(), c).output_stride, 1);
  // A 5 Hz cut-off at Δt = 1e-4 s: but the dropper passing is higher. dropper_spacing_m = 8
  // puts round(50/8) = 6 bays of 50/6 m in a span: 300/3.6 / (50/6) = 10 Hz, and
  // 1 / (1e-4 · 50 · 10) = 20.
  Config d = Config::from_string("[statistics]\nlowpass_Hz = 5\n", "case.toml");
  EXPECT_EQ(PcsCase::from_config(d.root(), d).output_stride, 20);
}

TEST(PcsCase, UnknownKey) {
  const auto m = error_of("[pantograph]\npreset = \"pombo2012\"\nmass = 3\n");
  EXPECT_NE(m.find("case.toml:3:8: unknown key 'pantograph.mass' in [pantograph]"), std::string::npos) << m;
}

TEST(PcsCase, NegativeMass) {
  const auto m = error_of("[pantograph]\npreset = \"custom\"\nmasses_kg = [10.0, 5.0, -1]\n"
                          "stiffness_N_per_m = [100, 5000, 6000]\ndamping_Ns_per_m = [30, 5, 10]\n");
  EXPECT_NE(m.find("pantograph.masses_kg[2] = -1: must be > 0"), std::string::npos) << m;
}

TEST(PcsCase, ZeroTimeStep) {
  const auto m = error_of("[run]\ntime_step_s = 0\n");
  EXPECT_NE(m.find("run.time_step_s = 0: must be in (0, 0.01]"), std::string::npos) << m;
}

TEST(PcsCase, WrongType) {
  const auto m = error_of("[run]\nspeed_kmh = \"300\"\n");
  EXPECT_NE(m.find("run.speed_kmh = \"300\": expected a number, got a string"), std::string::npos) << m;
}

TEST(PcsCase, MismatchedArrays) {
  const auto m = error_of("[pantograph]\npreset = \"pombo2012\"\nstiffness_N_per_m = [1, 2]\n");
  EXPECT_NE(m.find("pantograph.stiffness_N_per_m = [ 1, 2 ]: expected 3 values, one per mass"),
            std::string::npos) << m;
}

TEST(PcsCase, UnknownPreset) {
  const auto m = error_of("[pantograph]\npreset = \"dsa380\"\n");
  EXPECT_NE(m.find("pantograph.preset = \"dsa380\": expected one of"), std::string::npos) << m;
}

TEST(PcsCase, NonPositiveStiffnessFunction) {
  const auto m = error_of("[catenary]\nk_coefficients = [-2.0, 0, 0, 0, 0]\n");
  EXPECT_NE(m.find("the stiffness must stay > 0"), std::string::npos) << m;
}

TEST(PcsCase, MidspanStringStiffness) {
  Config c = Config::from_string(
      "[catenary]\nk0_from = \"midspan_string\"\nspan_m = 54\ndropper_spacing_m = 6.75\n", "case.toml");
  const PcsCase pc = PcsCase::from_config(c.root(), c);
  // k(L_s/2) = 4 (20 000 + 16 000) / 54 N/m.
  EXPECT_NEAR(pc.stiffness.at(27), 4 * 36000.0 / 54, 1e-9);
  EXPECT_NEAR(pc.stiffness.k0_N_per_m, 4 * 36000.0 / 54 / 0.54, 1e-9);
}

}  // namespace
}  // namespace panto::pcs
