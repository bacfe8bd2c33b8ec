#include "render/field2d.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace panto::render {

bool Block2D::has(const std::string& field_name) const {
  return std::any_of(fields.begin(), fields.end(), [&](const Field2D& f) { return f.name == field_name; });
}

const Field2D& Block2D::field(const std::string& field_name) const {
  for (const Field2D& f : fields)
    if (f.name == field_name) return f;
  std::string present;
  for (const Field2D& f : fields) present += (present.empty() ? "" : ", ") + f.name;
  throw InputError("block \"" + name + "\" field", field_name,
                   "not present (fields: " + (present.empty() ? "none" : present) + ")");
}

void Block2D::set_field(Field2D f) {
  for (Field2D& g : fields)
    if (g.name == f.name) {
      g = std::move(f);
      return;
    }
  fields.push_back(std::move(f));
}

void Block2D::validate() const {
  auto expect = [&](const std::string& member, std::size_t size, std::size_t expected) {
    if (size != expected)
      throw InputError("block \"" + name + "\"." + member, std::to_string(size) + " values",
                       "expected " + std::to_string(expected));
  };
  if (ni < 2 || nj < 2)
    throw InputError("block \"" + name + "\".ni x nj", std::to_string(ni) + "x" + std::to_string(nj),
                     "at least 2x2 nodes");
  const auto nodes = static_cast<std::size_t>(ni) * static_cast<std::size_t>(nj);
  const auto n_cells = static_cast<std::size_t>(cells());
  expect("x_m", x_m.size(), nodes);
  expect("y_m", y_m.size(), nodes);
  if (!cell_type.empty()) expect("cell_type", cell_type.size(), n_cells);
  for (const Field2D& f : fields)
    expect(f.name, f.values.size(), f.location == FieldLocation::kNode ? nodes : n_cells);
}

Eigen::Vector4d Grid2D::bounds_m() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector4d b(inf, inf, -inf, -inf);
  for (const Block2D& blk : blocks)
    for (std::size_t n = 0; n < blk.x_m.size(); ++n) {
      b[0] = std::min(b[0], blk.x_m[n]);
      b[1] = std::min(b[1], blk.y_m[n]);
      b[2] = std::max(b[2], blk.x_m[n]);
      b[3] = std::max(b[3], blk.y_m[n]);
    }
  return b;
}

Block2D make_cartesian_block(const std::string& name, double x0_m, double x1_m, double y0_m,
                             double y1_m, int ni, int nj) {
  Block2D b;
  b.name = name;
  b.ni = ni;
  b.nj = nj;
  b.x_m.resize(static_cast<std::size_t>(ni * nj));
  b.y_m.resize(b.x_m.size());
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      b.x_m[b.node(i, j)] = x0_m + (x1_m - x0_m) * i / (ni - 1);
      b.y_m[b.node(i, j)] = y0_m + (y1_m - y0_m) * j / (nj - 1);
    }
  return b;
}

std::vector<double> node_values(const Block2D& block, const Field2D& field) {
  if (field.location == FieldLocation::kNode) return field.values;
  std::vector<double> sum(static_cast<std::size_t>(block.ni * block.nj), 0.0);
  std::vector<int> count(sum.size(), 0);
  for (int cj = 0; cj < block.nj - 1; ++cj)
    for (int ci = 0; ci < block.ni - 1; ++ci) {
      if (block.type(ci, cj) == CellType::kHole) continue;
      const double v = field.values[block.cell(ci, cj)];
      for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di) {
          sum[block.node(ci + di, cj + dj)] += v;
          ++count[block.node(ci + di, cj + dj)];
        }
    }
  for (std::size_t n = 0; n < sum.size(); ++n)
    sum[n] = count[n] > 0 ? sum[n] / count[n] : std::numeric_limits<double>::quiet_NaN();
  return sum;
}

void add_derived_fields(Block2D& block, const std::string& u_name, const std::string& v_name) {
  block.validate();
  const std::vector<double> u = node_values(block, block.field(u_name));
  const std::vector<double> v = node_values(block, block.field(v_name));
  const int ni = block.ni, nj = block.nj;
  auto d_i = [&](const std::vector<double>& f, int i, int j) {
    if (i == 0) return f[block.node(1, j)] - f[block.node(0, j)];
    if (i == ni - 1) return f[block.node(ni - 1, j)] - f[block.node(ni - 2, j)];
    return 0.5 * (f[block.node(i + 1, j)] - f[block.node(i - 1, j)]);
  };
  auto d_j = [&](const std::vector<double>& f, int i, int j) {
    if (j == 0) return f[block.node(i, 1)] - f[block.node(i, 0)];
    if (j == nj - 1) return f[block.node(i, nj - 1)] - f[block.node(i, nj - 2)];
    return 0.5 * (f[block.node(i, j + 1)] - f[block.node(i, j - 1)]);
  };
  const auto n = static_cast<std::size_t>(ni * nj);
  Field2D speed{"velocity_magnitude_mps", FieldLocation::kNode, std::vector<double>(n)};
  Field2D vort{"vorticity_1ps", FieldLocation::kNode, std::vector<double>(n)};
  Field2D q{"q_criterion_1ps2", FieldLocation::kNode, std::vector<double>(n)};
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      const int k = block.node(i, j);
      const double x_xi = d_i(block.x_m, i, j), x_eta = d_j(block.x_m, i, j);
      const double y_xi = d_i(block.y_m, i, j), y_eta = d_j(block.y_m, i, j);
      const double jac = x_xi * y_eta - x_eta * y_xi;
      const double u_xi = d_i(u, i, j), u_eta = d_j(u, i, j);
      const double v_xi = d_i(v, i, j), v_eta = d_j(v, i, j);
      // ∂f/∂x = (f_ξ y_η − f_η y_ξ)/J,  ∂f/∂y = (f_η x_ξ − f_ξ x_η)/J
      const double ux = (u_xi * y_eta - u_eta * y_xi) / jac;
      const double uy = (u_eta * x_xi - u_xi * x_eta) / jac;
      const double vx = (v_xi * y_eta - v_eta * y_xi) / jac;
      const double vy = (v_eta * x_xi - v_xi * x_eta) / jac;
      speed.values[k] = std::hypot(u[k], v[k]);
      vort.values[k] = vx - uy;
      q.values[k] = -0.5 * (ux * ux + 2.0 * uy * vx + vy * vy);
    }
  block.set_field(std::move(speed));
  block.set_field(std::move(vort));
  block.set_field(std::move(q));
}

}  // namespace panto::render
