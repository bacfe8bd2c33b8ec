#include "pcs/aero_load.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/config.h"
#include "core/error.h"
#include "pcs/pcs_case.h"
#include "pcs/simulation.h"
#include "tests/pcs/lagged_lift_load.h"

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
    auto aero = pc.aero.make(pc);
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

// The cross-flow principle for one tube: only the normal velocity component loads it.
TEST(FrameAero, TubeInCrossFlowFollowsTheIndependencePrinciple) {
  const double rho = 1.2, d = 0.1, L = 2.0, cn = 1.2, v = 100.0;
  const double q = 0.5 * rho * v * v * d * L * cn;
  EXPECT_NEAR(tube_cross_flow_lift_N(rho, d, L, cn, 0.0, -v, 0.0), 0.0, 1e-12);         // along the flow
  EXPECT_NEAR(tube_cross_flow_lift_N(rho, d, L, cn, M_PI / 2, -v, 0.0), 0.0, 1e-9 * q);  // upright: drag only
  for (double theta : {0.2, 0.35, 0.8, 2.5}) {
    const double s = std::sin(theta), c = std::cos(theta);
    EXPECT_NEAR(tube_cross_flow_lift_N(rho, d, L, cn, theta, -v, 0.0), q * std::abs(s) * s * c, 1e-9 * q) << theta;
    // mirrored inclination, mirrored lift
    EXPECT_NEAR(tube_cross_flow_lift_N(rho, d, L, cn, -theta, -v, 0.0),
                -tube_cross_flow_lift_N(rho, d, L, cn, theta, -v, 0.0), 1e-9 * q);
  }
}

// Table 1 pantograph at 450 km/h: the lower arm (rising towards the leading knee) is lifted,
// the upper frame (falling from the knee to the pan head) pushed down, and a member moving up
// feels less lift than at rest (aerodynamic damping). Masses without the frame's names are an
// input error naming the key.
TEST(FrameAero, LiftsTheLowerArmLoadsTheUpperFrameAndDampsTheirMotion) {
  const std::string base =
      "[pantograph]\npreset = \"li2025_table1\"\n[catenary]\nk0_from = \"midspan_string\"\n"
      "[run]\nspeed_kmh = 450\nevaluation = 1\n[frame_aero]\nmodel = \"quasi_steady\"\n";
  Config c = Config::from_string(base, "case.toml");
  const PcsCase pc = PcsCase::from_config(c.root(), c);
  NoAero none;
  auto fa = pc.make_frame_aero(none);
  ASSERT_TRUE(fa);
  auto* frame = dynamic_cast<FrameAero*>(fa.get());
  ASSERT_NE(frame, nullptr);
  const Eigen::Vector2d rest = frame->lifts_at_rest_N();
  EXPECT_GT(rest(0), 50.0);
  EXPECT_LT(rest(1), -20.0);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4), v = Eigen::VectorXd::Zero(4), out(4);
  v(0) = v(1) = 0.5;  // both members moving up at 0.5 m/s
  fa->forces(0.0, q, v, out);
  EXPECT_LT(out(0), rest(0));
  EXPECT_LT(out(1), rest(1));
  EXPECT_EQ(out(2), 0.0);
  EXPECT_EQ(out(3), 0.0);
  const Eigen::VectorXd mean = fa->mean_forces(0, 1, 4);
  EXPECT_DOUBLE_EQ(mean(0), rest(0));
  EXPECT_DOUBLE_EQ(mean(1), rest(1));
  // the uplift target still holds with the frame loads in
  const PcsResult r = run_pcs(pc, *fa);
  EXPECT_NEAR(r.raw.mean_N, 266.4, 0.01 * 266.4);

  Config two = Config::from_string(
      "[pantograph]\npreset = \"en50318\"\n[catenary]\nk0_from = \"midspan_string\"\n[run]\nspeed_kmh = 250\n"
      "[frame_aero]\nmodel = \"quasi_steady\"\n",
      "case.toml");
  try {
    PcsCase::from_config(two.root(), two);
    FAIL() << "a pantograph without a lower arm was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame_aero.model"), std::string::npos) << e.what();
  }
}

// A load that wraps another (the frame loads around the section's, the sum) passes the start
// state on: a surrogate measuring its inputs from the start position must see it.
class StartRecorder final : public AeroLoad {
 public:
  void forces(double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::VectorXd& out) const override { out.setZero(); }
  Eigen::VectorXd mean_forces(double, double, int dof) const override { return Eigen::VectorXd::Zero(dof); }
  void start(const Eigen::VectorXd& q, const Eigen::VectorXd&) override { q0 = q; }
  std::string describe() const override { return "start recorder"; }
  Eigen::VectorXd q0;
};

TEST(AeroLoad, WrappersPassTheStartStateOn) {
  Config c = Config::from_string(
      "[pantograph]\npreset = \"li2025_table1\"\n[catenary]\nk0_from = \"midspan_string\"\n"
      "[run]\nspeed_kmh = 450\nevaluation = 0.01\n[frame_aero]\nmodel = \"quasi_steady\"\n",
      "case.toml");
  const PcsCase pc = PcsCase::from_config(c.root(), c);
  StartRecorder inner, second;
  auto frame = pc.make_frame_aero(inner);
  run_pcs(pc, *frame);
  ASSERT_EQ(inner.q0.size(), 4);
  EXPECT_GT(inner.q0.norm(), 0.0);  // the static equilibrium under the uplift
  SumAero sum(inner, second);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(4, 1.0, 4.0);
  sum.start(q, Eigen::VectorXd::Zero(4));
  EXPECT_EQ(inner.q0, q);
  EXPECT_EQ(second.q0, q);
}

// The sum evaluates both models, commits both and saves both, in turn.
TEST(SumAero, AddsTheForcesAndCommitsAndSavesBothModels) {
  ConstantAero constant((Eigen::VectorXd(4) << 1.0, 2.0, 3.0, 4.0).finished());
  test_loads::LaggedLift lift(2, 10.0, 20.0, 5e-3);
  SumAero sum(constant, lift);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(4), out(4);
  v(2) = 0.1;
  sum.commit(1e-3, q, v);  // z = 1e-3/5e-3 · (10 − 20 · 0.1) = 1.6 N
  EXPECT_DOUBLE_EQ(lift.lift_N(), 1.6);
  sum.forces(2e-3, q, v, out);
  EXPECT_TRUE(out == (Eigen::VectorXd(4) << 1.0, 2.0, 3.0 + lift.lift_N(), 4.0).finished()) << out.transpose();
  EXPECT_EQ(sum.mean_forces(0, 1, 4)(2), 13.0);  // 3 + F0
  std::stringstream record;
  sum.save(record);
  test_loads::LaggedLift other(2, 10.0, 20.0, 5e-3);
  SumAero loaded(constant, other);
  loaded.load(record);
  EXPECT_EQ(other.lift_N(), lift.lift_N());
}

}  // namespace
}  // namespace panto::pcs

namespace panto::pcs {
namespace {

// A load model implemented above pcs ([aero] model = "surrogate") is built through the reader
// the application registers: without one, the case is refused on aero.model; with one, the
// reader sees the case (its masses) and its factory makes a fresh model per run.
TEST(AeroLoad, ExternalModelIsBuiltThroughItsRegisteredReader) {
  const std::string text =
      "[pantograph]\npreset = \"li2025_table1\"\n[catenary]\nk0_from = \"midspan_string\"\n"
      "[run]\nspeed_kmh = 300\nevaluation = 1\n[aero]\nmodel = \"surrogate\"\n";
  {
    Config c = Config::from_string(text, "case.toml");
    try {
      PcsCase::from_config(c.root(), c);
      FAIL() << "no reader registered";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("aero.model = \"surrogate\": a model this build can make"), std::string::npos)
          << e.what();
    }
  }
  struct Factory final : ExternalAeroFactory {
    int mass = 0;
    std::unique_ptr<AeroLoad> make(const PcsCase&) const override {
      return std::make_unique<test_loads::LaggedLift>(mass, -10.0, 5.0, 0.01);
    }
  };
  int reads = 0;
  register_external_aero(AeroModel::kSurrogate, [&](ConfigSection, const Config&, const PcsCase& pc) {
    ++reads;
    auto f = std::make_shared<Factory>();
    f->mass = pc.pantograph.top();
    return f;
  });
  Config c = Config::from_string(text, "case.toml");
  const PcsCase pc = PcsCase::from_config(c.root(), c);
  EXPECT_EQ(reads, 1);
  auto a = pc.aero.make(pc), b = pc.aero.make(pc);
  const PcsResult ra = run_pcs(pc, *a), rb = run_pcs(pc, *b);
  EXPECT_EQ(ra.contact_force_N, rb.contact_force_N);  // each run starts from a model at rest
  EXPECT_LT(ra.aero_N[std::size_t(pc.pantograph.top())].back(), -5.0);  // the lag approached its −10 N
}

}  // namespace
}  // namespace panto::pcs
