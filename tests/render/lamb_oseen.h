// Lamb–Oseen vortex, u_θ(r) = Γ/(2π r) (1 − exp(−r²/r_c²)) (Lamb 1932; Saffman, Vortex
// Dynamics §3.3), sampled on render grids for the tests.
#pragma once

#include <cmath>

#include "render/field2d.h"

namespace panto::render::test {

struct LambOseen {
  double circulation_m2ps = 2.0;
  double core_radius_m = 0.1;
  double x0_m = 0.0, y0_m = 0.0;

  double u_theta(double r) const {
    return circulation_m2ps / (2 * M_PI * r) * (1 - std::exp(-r * r / (core_radius_m * core_radius_m)));
  }
  double du_theta_dr(double r) const {
    const double rc2 = core_radius_m * core_radius_m, e = std::exp(-r * r / rc2);
    return circulation_m2ps / (2 * M_PI) * (2 * e / rc2 - (1 - e) / (r * r));
  }
  /// For a swirl u_θ(r): ‖Ω‖² = ω²/2 with ω = u' + u/r, ‖S‖² = 2 s² with s = (u' − u/r)/2,
  /// so Q = ½(‖Ω‖² − ‖S‖²) = u u' / r.
  double q(double r) const { return u_theta(r) * du_theta_dr(r) / r; }

  /// Radius where Q changes sign (u_θ' = 0), by bisection of the closed-form Q on
  /// [0.5 r_c, 2 r_c], where Q > 0 inside and < 0 outside.
  double q_zero_radius() const {
    double lo = 0.5 * core_radius_m, hi = 2.0 * core_radius_m;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (q(mid) > 0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }

  void velocity(double x, double y, double& u, double& v) const {
    const double dx = x - x0_m, dy = y - y0_m, r = std::hypot(dx, dy);
    if (r < 1e-300) {
      u = v = 0;
      return;
    }
    const double ut = u_theta(r);
    u = -ut * dy / r;
    v = ut * dx / r;
  }

  /// Adds node fields u_mps, v_mps to the block.
  void fill(Block2D& b) const {
    Field2D u{"u_mps", FieldLocation::kNode, {}}, v{"v_mps", FieldLocation::kNode, {}};
    for (std::size_t k = 0; k < b.x_m.size(); ++k) {
      double uu, vv;
      velocity(b.x_m[k], b.y_m[k], uu, vv);
      u.values.push_back(uu);
      v.values.push_back(vv);
    }
    b.set_field(u);
    b.set_field(v);
  }
};

}  // namespace panto::render::test
