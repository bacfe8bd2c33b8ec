// Four-bar kinematics of a single-arm pantograph (paper §3.1.2, Eqs. 4–6, Fig. 2d): the
// lower arm A–D pivots on the base at A; the upper frame D–F pivots at the knee D and carries
// the pan-head at F; the pull rod B–C joins a base pivot B to the upper-frame extension C
// beyond the knee. The closure |C − B| = BC (Eq. 6) and the height of F (Eqs. 4–5) fix the
// lower-arm angle δ and the upper-frame angle β, solved by Newton.
//
// The paper gives no link lengths. `FourBarGeometry::reference()` is a documented choice that
// fits the pantograph envelope of the paper (2.34 m long, 1.58 m high at working height) with
// the strip 1.58 m above the roof; see docs/kinematics.md. Angles are from the horizontal,
// δ positive up, β positive with F behind (−x of) and above D. Frame: x along the track, y up.
#pragma once

#include <Eigen/Dense>

namespace panto::pcs {

struct FourBarGeometry {
  Eigen::Vector2d A_m{0.0, 0.30};   ///< lower-arm base pivot
  Eigen::Vector2d B_m{0.25, 0.15};  ///< pull-rod base pivot
  double AD_m = 1.60;               ///< lower arm, base pivot to knee
  double DF_m = 1.70;               ///< upper frame, knee to pan-head pivot
  double DC_m = 0.25;               ///< upper-frame extension, knee to pull-rod joint
  double BC_m = 0.0;                ///< pull rod; 0: set from the working pose
  double working_delta_rad = 0.349065850398866;  ///< δ at the working height (20°)
  double head_to_strip_m = 0.22;    ///< pan-head pivot F to the top of the contact strip

  /// The reference geometry with BC set so that the working pose closes.
  static FourBarGeometry reference();
};

struct FourBarPose {
  double delta_rad = 0, beta_rad = 0;
  Eigen::Vector2d D_m, C_m, F_m;  ///< knee, pull-rod joint, pan-head pivot
  double residual = 0;             ///< |Φ| at the solution (m², m)
  int iterations = 0;
  bool converged = false;
};

class FourBarKinematics {
 public:
  explicit FourBarKinematics(FourBarGeometry g = FourBarGeometry::reference());
  /// The pose whose pan-head pivot F is `dy_m` above its working height (the lumped frame
  /// displacement), by Newton from the working pose or from `guess`.
  FourBarPose solve(double dy_m, const FourBarPose* guess = nullptr) const;
  /// Positions for given angles (no closure imposed).
  FourBarPose evaluate(double delta_rad, double beta_rad) const;
  /// Closure residual Φ(δ, β) = (|C − B|² − BC², F_y − target) and its Jacobian.
  Eigen::Vector2d residual(double delta, double beta, double target_Fy) const;
  Eigen::Matrix2d jacobian(double delta, double beta) const;
  const FourBarPose& working_pose() const { return working_; }
  const FourBarGeometry& geometry() const { return g_; }

 private:
  /// The pose, Φ and its Jacobian at (δ, β) from one sine and cosine of each angle.
  struct Linearisation {
    FourBarPose pose;
    Eigen::Vector2d residual;
    Eigen::Matrix2d jacobian;
  };
  Linearisation linearise(double delta, double beta, double target_Fy) const;

  FourBarGeometry g_;
  FourBarPose working_;
};

}  // namespace panto::pcs
