#include "pcs/pcs_case.h"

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

TEST(PcsCase, DefaultsAreThePaperModel) {
  Config c = Config::from_string("", "case.toml");
  const PcsCase pc = PcsCase::from_config(c.root(), c);
  EXPECT_EQ(pc.pantograph.dof(), 4);
  EXPECT_EQ(pc.stiffness.k0_N_per_m, 82300);
  EXPECT_DOUBLE_EQ(pc.period_m, 200);  // lcm(50, 8)
  EXPECT_NEAR(pc.target_mean_force_N, 157.3, 1e-9);  // 0.00097 · 300² + 70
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
