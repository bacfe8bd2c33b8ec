#include "pcs/aero_load.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/config.h"
#include "core/error.h"
#include "pcs/pcs_case.h"
#include "pcs/simulation.h"

namespace panto::pcs {
namespace {

TEST(AeroLoad, TableInterpolatesAndRepeats) {
  CsvTable t;
  t.add_column("time_s", {0.0, 1.0, 2.0});
  t.add_column("lift_N", {0.0, 10.0, 0.0});
  TableAero a(t, "time_s", {"", "lift_N"}, 2.0, 0.0, true, "test");
  Eigen::VectorXd out(2), z = Eigen::VectorXd::Zero(2);
  a.forces(0.25, z, z, out);
  EXPECT_DOUBLE_EQ(out(0), 0.0);
  EXPECT_DOUBLE_EQ(out(1), 5.0);   // 2 · 2.5
  a.forces(2.5, z, z, out);        // wraps to 0.5
  EXPECT_DOUBLE_EQ(out(1), 10.0);
  a.forces(1.5, z, z, out);
  EXPECT_DOUBLE_EQ(out(1), 10.0);
  EXPECT_NEAR(a.mean_forces(0, 2, 2)(1), 10.0, 1e-6);  // mean of 2 · triangle(0, 10, 0) = 10
}

TEST(AeroLoad, TableRejectsNonIncreasingTime) {
  CsvTable t;
  t.add_column("time_s", {0.0, 1.0, 1.0});
  t.add_column("lift_N", {0.0, 1.0, 2.0});
  EXPECT_THROW(TableAero(t, "time_s", {"lift_N"}, 1.0, 0.0, true, "x.csv"), InputError);
}

// With constant aerodynamic lift the uplift is lowered so that the mean contact force still
// meets 0.00097 v² + 70 N.
TEST(AeroLoad, UpliftTargetAccountsForAeroLift) {
  const std::string base =
      "[pantograph]\npreset = \"li2025_table1\"\n"
      "[catenary]\nk0_from = \"midspan_string\"\n"
      "[run]\nspeed_kmh = 300\nevaluation = 1\n";
  auto run = [](const std::string& text) {
    Config c = Config::from_string(text, "case.toml");
    const PcsCase pc = PcsCase::from_config(c.root(), c);
    auto aero = pc.aero.make(pc.pantograph.dof());
    return run_pcs(pc, *aero);
  };
  const PcsResult with = run(base + "[aero]\nmodel = \"constant\"\nforces_N = [5.0, 10.0, 20.0, -15.0]\n");
  const PcsResult without = run(base);
  // Over whole periods the mean contact force is F_t + ΣF_aero − K1·x̄1: the target is met.
  EXPECT_NEAR(with.raw.mean_N, 157.3, 0.005 * 157.3);
  EXPECT_NEAR(without.raw.mean_N, 157.3, 0.005 * 157.3);
  // The uplift drops by the net lift of 20 N; K1 (130 N/m) times the change of x̄1 (the
  // aero loads change the spring deflections by < 2 mm) is below 0.3 N.
  EXPECT_NEAR(with.uplift_N - without.uplift_N, -20.0, 0.3);
}

}  // namespace
}  // namespace panto::pcs
