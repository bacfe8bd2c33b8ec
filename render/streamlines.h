// Streamlines: integral curves dx/ds = u/|u| (parametrised by arc length s, so the step is
// a length and slow regions cost no more steps than fast ones), classical RK4 with step
// doubling for error control: one step of h and two of h/2 differ by ≈ 15/16 of the
// error of the single step; the step shrinks when the difference exceeds the tolerance and
// grows (at most ×2) when it is well below it, and never exceeds the local cell size so a
// line cannot jump over a thin body or a hole. The accepted point is the two-half-step
// result with Richardson's correction (5th-order locally).
//
// 2D: velocity is sampled on an overset Grid2D (top-most block whose non-hole cell holds the
// point, bilinear in the cell's local coordinates). A line stops where the velocity is no
// longer defined: at a wall (the body is not meshed), at a hole, at the domain edge — to
// within the minimum step — or at a stagnation point, or after max_steps / max_length.
// 3D: trilinear sampling on a UniformGrid3D, stopping at the grid faces.
#pragma once

#include <Eigen/Core>

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "render/field2d.h"
#include "render/grid3d.h"

namespace panto::render {

struct StreamlineOptions {
  double initial_step_m = 0.0;  ///< 0: a quarter of the local cell size
  double tolerance_m = 0.0;     ///< local error per step; 0: 1e-3 × the local cell size
  int max_steps = 4000;         ///< per direction
  double max_length_m = std::numeric_limits<double>::infinity();  ///< per direction
  bool both_directions = true;  ///< trace upstream too
  double min_speed_mps = 1e-9;  ///< below this the line stops (stagnation)
};

enum class StreamlineStop { kLeftGrid, kHole, kStagnation, kMaxSteps, kMaxLength, kSeedOutside };

std::string to_string(StreamlineStop stop);

/// Points from the upstream end to the downstream end; the seed is one of them.
template <int Dim>
struct Streamline {
  std::vector<Eigen::Matrix<double, Dim, 1>> points_m;
  StreamlineStop stop_downstream = StreamlineStop::kSeedOutside;
  StreamlineStop stop_upstream = StreamlineStop::kSeedOutside;
  double length_m() const;
};
using Streamline2D = Streamline<2>;
using Streamline3D = Streamline<3>;

/// Velocity lookup on an overset Grid2D with per-block bins of cells for point location.
class VelocitySampler2D {
 public:
  VelocitySampler2D(const Grid2D& grid, const std::string& u_name = "u_mps",
                    const std::string& v_name = "v_mps");
  ~VelocitySampler2D();
  VelocitySampler2D(VelocitySampler2D&&) noexcept;

  enum class Status { kOk, kHole, kOutside };
  struct Sample {
    Status status = Status::kOutside;
    Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
    double cell_size_m = 0.0;
  };
  /// `hint` (one per caller; initialise to {}) speeds up nearby queries.
  struct Hint {
    std::vector<int> last_cell;
  };
  Sample sample(const Eigen::Vector2d& p_m, Hint& hint) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

std::vector<Streamline2D> trace_streamlines(const Grid2D& grid,
                                            const std::vector<Eigen::Vector2d>& seeds_m,
                                            const StreamlineOptions& options = {},
                                            const std::string& u_name = "u_mps",
                                            const std::string& v_name = "v_mps");

std::vector<Streamline3D> trace_streamlines(const UniformGrid3D& grid,
                                            const std::vector<Eigen::Vector3d>& seeds_m,
                                            const StreamlineOptions& options = {},
                                            const std::string& u_name = "u_mps",
                                            const std::string& v_name = "v_mps",
                                            const std::string& w_name = "w_mps");

/// n seeds evenly spaced on the segment a–b, ends included (n = 1: the midpoint).
std::vector<Eigen::Vector2d> seeds_on_line(const Eigen::Vector2d& a_m, const Eigen::Vector2d& b_m, int n);
std::vector<Eigen::Vector3d> seeds_on_line_3d(const Eigen::Vector3d& a_m, const Eigen::Vector3d& b_m, int n);
/// nx × ny seeds at the centres of a regular subdivision of the box lo–hi.
std::vector<Eigen::Vector2d> seeds_on_grid(const Eigen::Vector2d& lo_m, const Eigen::Vector2d& hi_m,
                                           int nx, int ny);

}  // namespace panto::render
