#include "pcs/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace panto::pcs {
namespace {

TEST(Kinematics, WorkingPoseFitsTheEnvelope) {
  FourBarKinematics k;
  const FourBarPose& w = k.working_pose();
  EXPECT_LT(w.residual, 1e-12);
  // Strip top at 1.58 m (paper envelope height) with the reference geometry.
  EXPECT_NEAR(w.F_m.y() + k.geometry().head_to_strip_m, 1.58, 1e-12);
}

TEST(Kinematics, ClosureResidualStaysAtRoundOffOverTheStroke) {
  FourBarKinematics k;
  FourBarPose last = k.working_pose();
  for (double dy = -0.15; dy <= 0.15; dy += 0.005) {
    const FourBarPose p = k.solve(dy, &last);
    ASSERT_TRUE(p.converged) << dy;
    EXPECT_LT(p.residual, 1e-12);
    EXPECT_NEAR(p.F_m.y(), k.working_pose().F_m.y() + dy, 1e-12);
    EXPECT_NEAR((p.C_m - k.geometry().B_m).norm(), k.geometry().BC_m, 1e-12);
    EXPECT_NEAR((p.D_m - k.geometry().A_m).norm(), k.geometry().AD_m, 1e-12);
    last = p;
  }
  // Raising the head raises the lower arm.
  EXPECT_GT(k.solve(0.1).delta_rad, k.working_pose().delta_rad);
}

TEST(Kinematics, JacobianMatchesFiniteDifferences) {
  FourBarKinematics k;
  const double d = 0.4, b = 0.3, h = 1e-6;
  const Eigen::Matrix2d J = k.jacobian(d, b);
  const Eigen::Vector2d dd = (k.residual(d + h, b, 1.0) - k.residual(d - h, b, 1.0)) / (2 * h);
  const Eigen::Vector2d db = (k.residual(d, b + h, 1.0) - k.residual(d, b - h, 1.0)) / (2 * h);
  EXPECT_NEAR(J(0, 0), dd(0), 1e-8);
  EXPECT_NEAR(J(1, 0), dd(1), 1e-8);
  EXPECT_NEAR(J(0, 1), db(0), 1e-8);
  EXPECT_NEAR(J(1, 1), db(1), 1e-8);
}

}  // namespace
}  // namespace panto::pcs
