// Penalty contact (paper Eq. 9) resolved inside the Newmark step.
#include <gtest/gtest.h>

#include <cmath>

#include "core/units.h"
#include "pcs/newmark.h"

namespace panto::pcs {
namespace {

// A free mass moving up at v0 hits the wire spring k at y_c = 0 and bounces back: a half
// period of √(k/m) in contact, rebound at −v0, peak penetration v0 √(m/k), F_c = 0 in flight.
TEST(Contact, DropTestSwitchesStateAtTheRightTimes) {
  const double m = 1.0, k = 1e4, v0 = 0.5, dt = 1e-5;
  Eigen::MatrixXd M(1, 1), Z = Eigen::MatrixXd::Zero(1, 1);
  M << m;
  NewmarkContact nm(M, Z, Z, dt, {}, 0);
  Eigen::VectorXd q(1), v(1), f = Eigen::VectorXd::Zero(1);
  q << -0.01;
  v << v0;
  nm.initialise(q, v, f, k, 0.0);
  double first_contact = -1, last_contact = -1, peak = 0, fmax = 0;
  bool was = false;
  int switches = 0;
  for (int i = 1; i <= 10000; ++i) {
    const auto r = nm.step(f, k, 0.0);
    const double t = i * dt;
    EXPECT_GE(r.contact_force_N, 0.0);
    if (!r.in_contact) EXPECT_EQ(r.contact_force_N, 0.0);
    if (r.in_contact && first_contact < 0) first_contact = t;
    if (r.in_contact) last_contact = t;
    if (r.in_contact != was) ++switches;
    was = r.in_contact;
    peak = std::max(peak, nm.q()(0));
    fmax = std::max(fmax, r.contact_force_N);
  }
  const double t_hit = 0.01 / v0, t_contact = kPi * std::sqrt(m / k);
  EXPECT_EQ(switches, 2);
  EXPECT_NEAR(first_contact, t_hit, 2 * dt);                   // state decided within the step
  EXPECT_NEAR(last_contact - first_contact, t_contact, 3 * dt);  // O(Δt) switching error
  EXPECT_NEAR(peak, v0 * std::sqrt(m / k), 1e-3 * v0 * std::sqrt(m / k));
  EXPECT_NEAR(fmax, v0 * std::sqrt(m * k), 1e-3 * v0 * std::sqrt(m * k));
  EXPECT_NEAR(nm.v()(0), -v0, 0.01 * v0);
}

// In a static push against the wire the contact force is the spring force k (q − y_c).
TEST(Contact, StaticPushGivesSpringForce) {
  Eigen::MatrixXd M(1, 1), C(1, 1), K(1, 1);
  M << 2.0;
  C << 50.0;
  K << 100.0;
  NewmarkContact nm(M, C, K, 1e-3, {}, 0);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(1), v = q, f(1);
  f << 150.0;
  nm.initialise(q, v, f, 5000, 0.002);
  NewmarkContact::StepResult r;
  for (int i = 0; i < 20000; ++i) r = nm.step(f, 5000, 0.002);
  // Equilibrium: 150 = 100 q + 5000 (q − 0.002)  →  q = 160/5100.
  const double qs = 160.0 / 5100.0;
  EXPECT_NEAR(nm.q()(0), qs, 1e-9);
  EXPECT_NEAR(r.contact_force_N, 5000 * (qs - 0.002), 1e-6);
  EXPECT_TRUE(r.in_contact);
}

}  // namespace
}  // namespace panto::pcs
