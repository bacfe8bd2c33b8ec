// Plain-data 3D fields on a uniform Cartesian grid (analytic fields, resampled CFD data).
// Node index i + nx·(j + ny·k); node (i, j, k) sits at origin + spacing ⊙ (i, j, k).
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace panto::render {

struct Field3D {
  std::string name;  ///< ends in its unit, e.g. "q_criterion_1ps2"
  std::vector<float> values;
};

struct UniformGrid3D {
  int nx = 0, ny = 0, nz = 0;
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d spacing_m = Eigen::Vector3d::Ones();
  std::vector<Field3D> fields;

  std::size_t nodes() const { return std::size_t(nx) * std::size_t(ny) * std::size_t(nz); }
  std::size_t node(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(nx) * (std::size_t(j) + std::size_t(ny) * std::size_t(k));
  }
  Eigen::Vector3d position_m(int i, int j, int k) const {
    return origin_m + spacing_m.cwiseProduct(Eigen::Vector3d(i, j, k));
  }
  Eigen::Vector3d upper_m() const { return position_m(nx - 1, ny - 1, nz - 1); }
  bool has(const std::string& name) const;
  /// Throws panto::InputError naming the field and the fields present.
  const Field3D& field(const std::string& name) const;
  void set_field(Field3D f);
  /// Trilinear interpolation; false outside the grid.
  bool sample(const Field3D& f, const Eigen::Vector3d& p_m, double& value) const;
};

/// Grid over [lo, hi] with n nodes per axis; no fields.
UniformGrid3D make_uniform_grid(const Eigen::Vector3d& lo_m, const Eigen::Vector3d& hi_m, int nx,
                                int ny, int nz);

/// From node velocity fields u, v, w adds "velocity_magnitude_mps" and "q_criterion_1ps2"
/// (Q = ½(‖Ω‖² − ‖S‖²) = −½ ∂u_i/∂x_j ∂u_j/∂x_i), central differences inside, one-sided at
/// the faces.
void add_derived_fields(UniformGrid3D& grid, const std::string& u_name = "u_mps",
                        const std::string& v_name = "v_mps", const std::string& w_name = "w_mps");

}  // namespace panto::render
