#include "render/grid3d.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace panto::render {

bool UniformGrid3D::has(const std::string& name) const {
  return std::any_of(fields.begin(), fields.end(), [&](const Field3D& f) { return f.name == name; });
}

const Field3D& UniformGrid3D::field(const std::string& name) const {
  for (const Field3D& f : fields)
    if (f.name == name) return f;
  std::string present;
  for (const Field3D& f : fields) present += (present.empty() ? "" : ", ") + f.name;
  throw InputError("3D grid field", name, "not present (fields: " + (present.empty() ? "none" : present) + ")");
}

void UniformGrid3D::set_field(Field3D f) {
  if (f.values.size() != nodes())
    throw InputError("3D grid field " + f.name, std::to_string(f.values.size()) + " values",
                     "expected " + std::to_string(nodes()));
  for (Field3D& g : fields)
    if (g.name == f.name) {
      g = std::move(f);
      return;
    }
  fields.push_back(std::move(f));
}

bool UniformGrid3D::sample(const Field3D& f, const Eigen::Vector3d& p_m, double& value) const {
  const Eigen::Vector3d g = (p_m - origin_m).cwiseQuotient(spacing_m);
  const int n[3] = {nx, ny, nz};
  int c[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    if (!(g[a] >= 0.0) || g[a] > n[a] - 1) return false;
    c[a] = std::min(static_cast<int>(g[a]), n[a] - 2);
    t[a] = g[a] - c[a];
  }
  double v = 0.0;
  for (int dk = 0; dk < 2; ++dk)
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di) {
        const double w = (di ? t[0] : 1 - t[0]) * (dj ? t[1] : 1 - t[1]) * (dk ? t[2] : 1 - t[2]);
        v += w * f.values[node(c[0] + di, c[1] + dj, c[2] + dk)];
      }
  value = v;
  return true;
}

UniformGrid3D make_uniform_grid(const Eigen::Vector3d& lo_m, const Eigen::Vector3d& hi_m, int nx,
                                int ny, int nz) {
  if (nx < 2 || ny < 2 || nz < 2)
    throw InputError("3D grid nodes", std::to_string(nx) + "x" + std::to_string(ny) + "x" + std::to_string(nz),
                     "at least 2 per axis");
  UniformGrid3D g;
  g.nx = nx;
  g.ny = ny;
  g.nz = nz;
  g.origin_m = lo_m;
  g.spacing_m = (hi_m - lo_m).cwiseQuotient(Eigen::Vector3d(nx - 1, ny - 1, nz - 1));
  return g;
}

void add_derived_fields(UniformGrid3D& grid, const std::string& u_name, const std::string& v_name,
                        const std::string& w_name) {
  const Field3D* vel[3] = {&grid.field(u_name), &grid.field(v_name), &grid.field(w_name)};
  const int n[3] = {grid.nx, grid.ny, grid.nz};
  Field3D speed{"velocity_magnitude_mps", std::vector<float>(grid.nodes())};
  Field3D q{"q_criterion_1ps2", std::vector<float>(grid.nodes())};
  for (int k = 0; k < grid.nz; ++k)
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < grid.nx; ++i) {
        const int idx[3] = {i, j, k};
        double grad[3][3];  // grad[a][b] = ∂u_a/∂x_b
        for (int b = 0; b < 3; ++b) {
          int lo[3] = {i, j, k}, hi[3] = {i, j, k};
          lo[b] = std::max(0, idx[b] - 1);
          hi[b] = std::min(n[b] - 1, idx[b] + 1);
          const double dx = (hi[b] - lo[b]) * grid.spacing_m[b];
          const std::size_t nlo = grid.node(lo[0], lo[1], lo[2]);
          const std::size_t nhi = grid.node(hi[0], hi[1], hi[2]);
          for (int a = 0; a < 3; ++a) grad[a][b] = (vel[a]->values[nhi] - vel[a]->values[nlo]) / dx;
        }
        double qq = 0.0;
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) qq -= 0.5 * grad[a][b] * grad[b][a];
        const std::size_t m = grid.node(i, j, k);
        q.values[m] = static_cast<float>(qq);
        speed.values[m] = static_cast<float>(std::sqrt(double(vel[0]->values[m]) * vel[0]->values[m] +
                                                       double(vel[1]->values[m]) * vel[1]->values[m] +
                                                       double(vel[2]->values[m]) * vel[2]->values[m]));
      }
  grid.set_field(std::move(speed));
  grid.set_field(std::move(q));
}

}  // namespace panto::render
