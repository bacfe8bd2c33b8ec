#include "hifi/overset/overset.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace panto::hifi {

namespace {

using Vec = Eigen::Vector2d;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Parametric tolerance for "inside" a donor quadrilateral; points on a shared edge are inside both.
constexpr double kParamTol = 1e-10;

double cross(const Vec& a, const Vec& b) { return a.x() * b.y() - a.y() * b.x(); }

// Inverts x(s, t) = (1−s)(1−t) q0 + s(1−t) q1 + s t q2 + (1−s) t q3 by Newton from the centre.
bool invert_bilinear(const std::array<Vec, 4>& q, const Vec& p, double& s, double& t) {
  s = t = 0.5;
  // Rounding of x(s, t) is relative to the coordinates, not to the quadrilateral's size.
  const double tol = 1e-13 * ((q[2] - q[0]).norm() + (q[3] - q[1]).norm() + q[0].lpNorm<Eigen::Infinity>());
  for (int it = 0; it < 30; ++it) {
    const Vec x = (1 - s) * (1 - t) * q[0] + s * (1 - t) * q[1] + s * t * q[2] + (1 - s) * t * q[3];
    const Vec r = p - x;
    if (r.norm() <= tol) return true;
    const Vec xs = (1 - t) * (q[1] - q[0]) + t * (q[2] - q[3]);
    const Vec xt = (1 - s) * (q[3] - q[0]) + s * (q[2] - q[1]);
    const double det = cross(xs, xt);
    if (!(std::abs(det) > 1e-300)) return false;
    s += cross(r, xt) / det;
    t += cross(xs, r) / det;
    if (!(std::abs(s) < 1e6 && std::abs(t) < 1e6)) return false;
  }
  return false;
}

std::array<Vec, 4> cell_nodes(const StructuredBlock& b, int i, int j) {
  return {b.node(i, j), b.node(i + 1, j), b.node(i + 1, j + 1), b.node(i, j + 1)};
}

// Edge k of a cell runs from corner k to corner k+1: 0 j-min, 1 i-max, 2 j-max, 3 i-min.
// Returns the edge p is farthest outside of (−1 if p is inside or on the cell).
int farthest_outside_edge(const std::array<Vec, 4>& q, const Vec& p) {
  int worst = -1;
  double worst_d = 0;
  for (int k = 0; k < 4; ++k) {
    const Vec e = q[std::size_t((k + 1) % 4)] - q[std::size_t(k)];
    const double len = e.norm();
    const double d = cross(e, p - q[std::size_t(k)]) / len;  // > 0 inside a counter-clockwise cell
    if (d < -1e-12 * len && d < worst_d) {
      worst_d = d;
      worst = k;
    }
  }
  return worst;
}

struct BucketGrid {
  Eigen::AlignedBox2d box;
  int nx = 1, ny = 1;
  double inv_dx = 0, inv_dy = 0;
  std::vector<int> offset, cells;

  void build(const Mesh& mesh, const std::vector<int>& blocks) {
    int n = 0;
    for (int b : blocks) {
      n += mesh.blocks[std::size_t(b)].cells();
      for (const auto& x : mesh.blocks[std::size_t(b)].nodes) box.extend(x);
    }
    const Vec size = box.sizes();
    const double pad = 1e-9 * size.norm();
    box.min().array() -= pad;
    box.max().array() += pad;
    const double aspect = box.sizes().x() / box.sizes().y();
    nx = std::max(1, int(std::ceil(std::sqrt(n * aspect))));
    ny = std::max(1, int(std::ceil(double(n) / nx)));
    inv_dx = nx / box.sizes().x();
    inv_dy = ny / box.sizes().y();
    std::vector<std::array<int, 4>> range;
    range.reserve(std::size_t(n));
    std::vector<int> count(std::size_t(nx * ny) + 1, 0);
    for (int b : blocks) {
      const auto& B = mesh.blocks[std::size_t(b)];
      for (int j = 0; j < B.nj; ++j)
        for (int i = 0; i < B.ni; ++i) {
          Eigen::AlignedBox2d cb;
          for (const auto& x : cell_nodes(B, i, j)) cb.extend(x);
          const auto r = std::array<int, 4>{ix(cb.min().x() - pad), ix(cb.max().x() + pad),
                                            iy(cb.min().y() - pad), iy(cb.max().y() + pad)};
          range.push_back(r);
          for (int y = r[2]; y <= r[3]; ++y)
            for (int x = r[0]; x <= r[1]; ++x) ++count[std::size_t(x + nx * y) + 1];
        }
    }
    for (std::size_t k = 1; k < count.size(); ++k) count[k] += count[k - 1];
    offset = count;
    cells.resize(std::size_t(count.back()));
    std::size_t k = 0;
    for (int b : blocks) {
      const int n_b = mesh.blocks[std::size_t(b)].cells();
      for (int l = 0; l < n_b; ++l, ++k) {
        const auto& r = range[k];
        for (int y = r[2]; y <= r[3]; ++y)
          for (int x = r[0]; x <= r[1]; ++x) cells[std::size_t(count[std::size_t(x + nx * y)]++)] = mesh.block_offset[std::size_t(b)] + l;
      }
    }
  }
  int ix(double x) const { return std::clamp(int((x - box.min().x()) * inv_dx), 0, nx - 1); }
  int iy(double y) const { return std::clamp(int((y - box.min().y()) * inv_dy), 0, ny - 1); }
};

// Rotation angle and translation taking the reference anchors to the current ones.
Eigen::Isometry2d pose_from_anchors(const Vec& a_ref, const Vec& b_ref, const Vec& a, const Vec& b) {
  const Vec u = b_ref - a_ref, v = b - a;
  const double angle = (u.squaredNorm() > 0) ? std::atan2(cross(u, v), u.dot(v)) : 0.0;
  Eigen::Isometry2d X = Eigen::Isometry2d::Identity();
  X.linear() = Eigen::Rotation2Dd(angle).toRotationMatrix();
  X.translation() = a - X.linear() * a_ref;
  return X;
}

// Least-squares linear weights at p from the points x_k: φ ≈ a0 + g·(x − p), weights 1/r²
// (regularised), so w_k = ω_k b_kᵀ M⁻¹ e0 with b_k = (1, (x_k − p)/h) and M = Σ ω_k b_k b_kᵀ.
// Σ w_k = 1 and linear fields are exact by construction. False if the points are collinear.
bool least_squares_weights(const Mesh& mesh, const Vec& p, double h, DonorStencil& s) {
  if (s.n < 3) return false;
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  std::array<Eigen::Vector3d, kMaxDonorStencil> basis;
  std::array<double, kMaxDonorStencil> omega{};
  for (int k = 0; k < s.n; ++k) {
    const Vec r = (mesh.C[std::size_t(s.cell[std::size_t(k)])] - p) / h;
    basis[std::size_t(k)] = Eigen::Vector3d(1, r.x(), r.y());
    omega[std::size_t(k)] = 1 / (r.squaredNorm() + 0.01);
    M += omega[std::size_t(k)] * basis[std::size_t(k)] * basis[std::size_t(k)].transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M, Eigen::EigenvaluesOnly);
  if (!(eig.eigenvalues()(0) > 1e-10 * eig.eigenvalues()(2))) return false;
  const Eigen::Vector3d y = M.ldlt().solve(Eigen::Vector3d::UnitX());
  for (int k = 0; k < s.n; ++k) s.weight[std::size_t(k)] = omega[std::size_t(k)] * basis[std::size_t(k)].dot(y);
  s.least_squares = true;
  s.valid = true;
  return true;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::vector<int> OversetAssembly::type_codes() const {
  std::vector<int> out(type.size());
  for (std::size_t c = 0; c < type.size(); ++c) out[c] = int(type[c]);
  return out;
}

void OversetAssembly::interpolate(std::vector<double>& phi) const {
  PANTO_CHECK(phi.size() == type.size(), "field size does not match the assembly");
  for (std::size_t k = 0; k < receptor.size(); ++k) {
    double v = 0;
    for (int s = stencil_offset[k]; s < stencil_offset[k + 1]; ++s)
      v += stencil_weight[std::size_t(s)] * phi[std::size_t(stencil_cell[std::size_t(s)])];
    phi[std::size_t(receptor[k])] = v;
  }
}

void OversetAssembly::interpolate(std::vector<Eigen::Vector2d>& u) const {
  PANTO_CHECK(u.size() == type.size(), "field size does not match the assembly");
  for (std::size_t k = 0; k < receptor.size(); ++k) {
    Vec v = Vec::Zero();
    for (int s = stencil_offset[k]; s < stencil_offset[k + 1]; ++s)
      v += stencil_weight[std::size_t(s)] * u[std::size_t(stencil_cell[std::size_t(s)])];
    u[std::size_t(receptor[k])] = v;
  }
}

void OversetAssembly::append_rows(std::vector<Eigen::Triplet<double>>& triplets, Eigen::VectorXd& rhs,
                                  const std::vector<double>* frozen) const {
  PANTO_CHECK(std::size_t(rhs.size()) == type.size(), "right-hand side size does not match the assembly");
  PANTO_CHECK(!frozen || frozen->size() == type.size(), "frozen field size does not match the assembly");
  for (std::size_t k = 0; k < receptor.size(); ++k) {
    const int r = receptor[k];
    triplets.emplace_back(r, r, 1.0);
    for (int s = stencil_offset[k]; s < stencil_offset[k + 1]; ++s)
      triplets.emplace_back(r, stencil_cell[std::size_t(s)], -stencil_weight[std::size_t(s)]);
    rhs(r) = 0;
  }
  auto identity_row = [&](int c) {
    triplets.emplace_back(c, c, 1.0);
    rhs(c) = frozen ? (*frozen)[std::size_t(c)] : 0.0;
  };
  for (std::size_t c = 0; c < type.size(); ++c)
    if (type[c] == CellType::hole) identity_row(int(c));
  for (const auto& o : orphans) identity_row(o.cell);
}

// ---------------------------------------------------------------------------------------------

namespace {

std::vector<int> cell_blocks(const Mesh& mesh) {
  std::vector<int> out(std::size_t(mesh.n_cells));
  for (std::size_t b = 0; b < mesh.blocks.size(); ++b)
    std::fill_n(out.begin() + mesh.block_offset[b], mesh.blocks[b].cells(), int(b));
  return out;
}

}  // namespace

CompositeMesh composite_mesh(const std::vector<std::vector<StructuredBlock>>& blocks_per_component) {
  std::vector<StructuredBlock> all;
  std::vector<int> component;
  for (std::size_t k = 0; k < blocks_per_component.size(); ++k)
    for (const auto& b : blocks_per_component[k]) {
      all.push_back(b);
      component.push_back(int(k));
    }
  CompositeMesh out{assemble_mesh(all), component};
  const auto block = cell_blocks(out.mesh);
  for (int f = 0; f < out.mesh.n_faces(); ++f) {
    const int bo = block[std::size_t(out.mesh.owner[std::size_t(f)])];
    const int bn = block[std::size_t(out.mesh.neighbour[std::size_t(f)])];
    if (component[std::size_t(bo)] != component[std::size_t(bn)])
      throw InputError("composite mesh: block '" + all[std::size_t(bo)].name + "' of component " +
                       std::to_string(component[std::size_t(bo)]) + " is connected to block '" +
                       all[std::size_t(bn)].name + "' of component " + std::to_string(component[std::size_t(bn)]) +
                       ": expected component grids to meet only through \"overset\" sides");
  }
  return out;
}

Polygon transformed(const Polygon& polygon_G, const Eigen::Isometry2d& X_WG) {
  Polygon out;
  out.points.reserve(polygon_G.points.size());
  for (const auto& p : polygon_G.points) out.points.push_back(X_WG * p);
  return out;
}

void move_component(const Mesh& reference, const std::vector<int>& block_component, int component,
                    const Eigen::Isometry2d& X_WG, Mesh& mesh) {
  if (reference.blocks.size() != mesh.blocks.size() || reference.n_cells != mesh.n_cells ||
      reference.n_faces() != mesh.n_faces() || block_component.size() != mesh.blocks.size())
    throw InputError("move_component: reference mesh", std::to_string(reference.n_cells) + " cells",
                     "expected the same blocks as the moved mesh (" + std::to_string(mesh.n_cells) +
                         " cells) and one component per block");
  const Eigen::Matrix2d R = X_WG.linear();
  std::vector<char> in(std::size_t(mesh.n_cells), 0);
  for (std::size_t b = 0; b < mesh.blocks.size(); ++b) {
    if (block_component[b] != component) continue;
    const auto& nodes_ref = reference.blocks[b].nodes;
    auto& nodes = mesh.blocks[b].nodes;
    for (std::size_t k = 0; k < nodes.size(); ++k) nodes[k] = X_WG * nodes_ref[k];
    const int off = mesh.block_offset[b];
    for (int c = off; c < off + mesh.blocks[b].cells(); ++c) {
      in[std::size_t(c)] = 1;
      mesh.C[std::size_t(c)] = X_WG * reference.C[std::size_t(c)];
      mesh.V[std::size_t(c)] = reference.V[std::size_t(c)];
    }
  }
  for (std::size_t f = 0; f < mesh.owner.size(); ++f) {
    if (!in[std::size_t(mesh.owner[f])]) continue;
    mesh.Sf[f] = R * reference.Sf[f];
    mesh.Cf[f] = X_WG * reference.Cf[f];
    mesh.d[f] = R * reference.d[f];
    mesh.w[f] = reference.w[f];
  }
  for (std::size_t p = 0; p < mesh.patches.size(); ++p) {
    auto& patch = mesh.patches[p];
    const auto& patch_ref = reference.patches[p];
    for (std::size_t k = 0; k < patch.size(); ++k) {
      if (!in[std::size_t(patch.cell[k])]) continue;
      patch.Sf[k] = R * patch_ref.Sf[k];
      patch.Cf[k] = X_WG * patch_ref.Cf[k];
    }
  }
}

// ---------------------------------------------------------------------------------------------


struct OversetAssembler::Search {
  struct Component {
    BucketGrid buckets;
    int anchor_a = -1, anchor_b = -1;  ///< two far-apart cells whose centres give the pose
    Vec anchor_a_ref = Vec::Zero(), anchor_b_ref = Vec::Zero();
  };
  std::vector<Component> components;
};

OversetAssembler::OversetAssembler(const Mesh& mesh, std::vector<int> block_component,
                                   std::vector<OversetComponent> components, OversetOptions options)
    : block_component_(std::move(block_component)), components_(std::move(components)), options_(std::move(options)) {
  const int nc = int(components_.size());
  if (block_component_.size() != mesh.blocks.size())
    throw InputError("overset block_component", std::to_string(block_component_.size()) + " entries",
                     "expected one per mesh block (" + std::to_string(mesh.blocks.size()) + ")");
  for (std::size_t b = 0; b < block_component_.size(); ++b)
    if (block_component_[b] < 0 || block_component_[b] >= nc)
      throw InputError("overset block_component[" + std::to_string(b) + "]", std::to_string(block_component_[b]),
                       "expected a component index in [0, " + std::to_string(nc) + ")");
  if (options_.fringe_layers < 1)
    throw InputError("overset.fringe_layers", std::to_string(options_.fringe_layers), "must be >= 1");
  if (!(options_.overlap_margin_cells >= 0))
    throw InputError("overset.overlap_margin_cells", std::to_string(options_.overlap_margin_cells), "must be >= 0");
  if (!(options_.overlap_fraction >= 0 && options_.overlap_fraction < 1))
    throw InputError("overset.overlap_fraction", std::to_string(options_.overlap_fraction), "must be in [0, 1)");
  if (options_.max_walk_steps < 1)
    throw InputError("overset.max_walk_steps", std::to_string(options_.max_walk_steps), "must be >= 1");

  n_cells_ = mesh.n_cells;
  const auto n = std::size_t(n_cells_);
  cell_block_ = cell_blocks(mesh);
  cell_component_.resize(n);
  component_blocks_.assign(std::size_t(nc), {});
  for (std::size_t b = 0; b < mesh.blocks.size(); ++b) component_blocks_[std::size_t(block_component_[b])].push_back(int(b));
  for (std::size_t c = 0; c < n; ++c) cell_component_[c] = block_component_[std::size_t(cell_block_[c])];

  adjacency_offset_.assign(n + 1, 0);
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const int P = mesh.owner[std::size_t(f)], N = mesh.neighbour[std::size_t(f)];
    if (cell_component_[std::size_t(P)] != cell_component_[std::size_t(N)])
      throw InputError("overset mesh: block '" + mesh.blocks[std::size_t(cell_block_[std::size_t(P)])].name +
                       "' is connected to block '" + mesh.blocks[std::size_t(cell_block_[std::size_t(N)])].name +
                       "' of another component: expected component grids to meet only through overset sides");
    ++adjacency_offset_[std::size_t(P) + 1];
    ++adjacency_offset_[std::size_t(N) + 1];
  }
  for (std::size_t c = 0; c < n; ++c) adjacency_offset_[c + 1] += adjacency_offset_[c];
  adjacency_.resize(std::size_t(adjacency_offset_[n]));
  {
    std::vector<int> fill(adjacency_offset_.begin(), adjacency_offset_.end() - 1);
    for (int f = 0; f < mesh.n_faces(); ++f) {
      const int P = mesh.owner[std::size_t(f)], N = mesh.neighbour[std::size_t(f)];
      adjacency_[std::size_t(fill[std::size_t(P)]++)] = N;
      adjacency_[std::size_t(fill[std::size_t(N)]++)] = P;
    }
  }

  h_m_.resize(n);
  for (std::size_t c = 0; c < n; ++c) h_m_[c] = std::sqrt(mesh.V[c]);

  // Distance to the overset boundary: exact point-to-segment distance to the patch faces.
  delta_m_.assign(n, kInf);
  overset_fringe_.assign(n, 0);
  thickness_m_.assign(static_cast<std::size_t>(nc), 0.0);
  if (const Patch* patch = mesh.patch(options_.overset_patch)) {
    std::vector<std::vector<std::array<Vec, 2>>> segments(static_cast<std::size_t>(nc));
    for (std::size_t k = 0; k < patch->size(); ++k) {
      const Vec half(-0.5 * patch->Sf[k].y(), 0.5 * patch->Sf[k].x());
      segments[std::size_t(cell_component_[std::size_t(patch->cell[k])])].push_back(
          {patch->Cf[k] - half, patch->Cf[k] + half});
    }
    for (std::size_t c = 0; c < n; ++c) {
      const auto& segs = segments[std::size_t(cell_component_[c])];
      double d2 = kInf;
      for (const auto& s : segs) {
        const Vec e = s[1] - s[0];
        const double t = std::clamp((mesh.C[c] - s[0]).dot(e) / e.squaredNorm(), 0.0, 1.0);
        d2 = std::min(d2, (mesh.C[c] - s[0] - t * e).squaredNorm());
      }
      delta_m_[c] = std::sqrt(d2);
    }
    thickness_m_.assign(static_cast<std::size_t>(nc), 0.0);
    for (std::size_t c = 0; c < n; ++c)
      if (std::isfinite(delta_m_[c]))
        thickness_m_[std::size_t(cell_component_[c])] = std::max(thickness_m_[std::size_t(cell_component_[c])], delta_m_[c]);
    std::vector<int> front, next;
    for (int c : patch->cell)
      if (!overset_fringe_[std::size_t(c)]) {
        overset_fringe_[std::size_t(c)] = 1;
        front.push_back(c);
      }
    for (int layer = 1; layer < options_.fringe_layers; ++layer) {
      next.clear();
      for (int c : front)
        for (int k = adjacency_offset_[std::size_t(c)]; k < adjacency_offset_[std::size_t(c) + 1]; ++k) {
          const int nb = adjacency_[std::size_t(k)];
          if (!overset_fringe_[std::size_t(nb)]) {
            overset_fringe_[std::size_t(nb)] = 1;
            next.push_back(nb);
          }
        }
      std::swap(front, next);
    }
  }

  auto search = std::make_shared<Search>();
  search->components.resize(std::size_t(nc));
  for (int k = 0; k < nc; ++k) {
    auto& S = search->components[std::size_t(k)];
    if (component_blocks_[std::size_t(k)].empty()) continue;
    S.buckets.build(mesh, component_blocks_[std::size_t(k)]);
    S.anchor_a = mesh.block_offset[std::size_t(component_blocks_[std::size_t(k)].front())];
    double far = -1;
    for (int b : component_blocks_[std::size_t(k)])
      for (int c = mesh.block_offset[std::size_t(b)]; c < mesh.block_offset[std::size_t(b)] + mesh.blocks[std::size_t(b)].cells(); ++c) {
        const double d = (mesh.C[std::size_t(c)] - mesh.C[std::size_t(S.anchor_a)]).squaredNorm();
        if (d > far) {
          far = d;
          S.anchor_b = c;
        }
      }
    S.anchor_a_ref = mesh.C[std::size_t(S.anchor_a)];
    S.anchor_b_ref = mesh.C[std::size_t(S.anchor_b)];
  }
  search_ = std::move(search);
}

DonorSearch::DonorSearch(const OversetAssembler& assembler, const Mesh& mesh, const std::vector<CellType>& type)
    : as_(assembler), mesh_(mesh), type_(type) {
  PANTO_CHECK(mesh.n_cells == as_.n_cells_ && mesh.blocks.size() == as_.block_component_.size() &&
                  type.size() == std::size_t(mesh.n_cells),
              "the mesh or the cell types are not those the overset assembler was built for");
  // Current pose of each component relative to the construction mesh (rigid motion only).
  const auto nc = as_.components_.size();
  X_RW_.assign(nc, Eigen::Isometry2d::Identity());
  for (std::size_t k = 0; k < nc; ++k) {
    const auto& S = as_.search_->components[k];
    if (S.anchor_a < 0) continue;
    X_RW_[k] = pose_from_anchors(S.anchor_a_ref, S.anchor_b_ref, mesh.C[std::size_t(S.anchor_a)],
                                 mesh.C[std::size_t(S.anchor_b)])
                   .inverse();
  }
}

void DonorSearch::block_ij(int c, int& b, int& i, int& j) const {
  b = as_.cell_block_[std::size_t(c)];
  const int local = c - mesh_.block_offset[std::size_t(b)];
  const int ni = mesh_.blocks[std::size_t(b)].ni;
  i = local % ni;
  j = local / ni;
}

bool DonorSearch::may_contain(int k, const Vec& p) const {
  const auto& S = as_.search_->components[std::size_t(k)];
  return S.anchor_a >= 0 && S.buckets.box.contains(X_RW_[std::size_t(k)] * p);
}

// Stencil walk over the cells of the seed's block; −1 when it leaves the block.
int DonorSearch::walk(int seed, const Vec& p, bool& left_through_overset, OversetStats* st) const {
  int b, i, j;
  block_ij(seed, b, i, j);
  const auto& B = mesh_.blocks[std::size_t(b)];
  const int max_steps = as_.options_.max_walk_steps;
  if (st) ++st->n_walks;
  left_through_overset = false;
  for (int step = 0; step <= max_steps; ++step) {
    const int k = farthest_outside_edge(cell_nodes(B, i, j), p);
    if (k < 0) {
      if (st) st->max_walk_steps = std::max(st->max_walk_steps, step);
      return mesh_.block_offset[std::size_t(b)] + i + B.ni * j;
    }
    int side = -1;
    if (k == 0 && --j < 0) side = 2;
    if (k == 2 && ++j >= B.nj) side = 3;
    if (k == 1 && ++i >= B.ni) {
      if (B.periodic_i) i = 0; else side = 1;
    }
    if (k == 3 && --i < 0) {
      if (B.periodic_i) i = B.ni - 1; else side = 0;
    }
    if (side >= 0) {
      if (st) st->max_walk_steps = std::max(st->max_walk_steps, step);
      left_through_overset = B.side_patch[std::size_t(side)] == as_.options_.overset_patch;
      return -1;
    }
  }
  if (st) st->max_walk_steps = std::max(st->max_walk_steps, max_steps);
  return -1;
}

int DonorSearch::bucket_find(int k, const Vec& p, OversetStats* st) const {
  if (st) ++st->n_bucket_searches;
  const auto& G = as_.search_->components[std::size_t(k)].buckets;
  const Vec q = X_RW_[std::size_t(k)] * p;
  if (!G.box.contains(q)) return -1;
  const std::size_t bucket = std::size_t(G.ix(q.x()) + G.nx * G.iy(q.y()));
  for (int s = G.offset[bucket]; s < G.offset[bucket + 1]; ++s) {
    const int c = G.cells[std::size_t(s)];
    int b, i, j;
    block_ij(c, b, i, j);
    if (farthest_outside_edge(cell_nodes(mesh_.blocks[std::size_t(b)], i, j), p) < 0) return c;
  }
  return -1;
}

// A walk from a nearby seed, else the bucket grid (a distant seed would walk O(√N) cells).
int DonorSearch::locate(int k, const Vec& p, int seed, bool trust_overset_exit, OversetStats* st) const {
  if (!may_contain(k, p)) return -1;
  if (as_.options_.walk) {
    if (seed >= 0 && as_.cell_component_[std::size_t(seed)] == k) {
      bool through_overset = false;
      const int c = walk(seed, p, through_overset, st);
      if (c >= 0) return c;
      if (through_overset && trust_overset_exit) return -1;
    }
  }
  return bucket_find(k, p, st);
}

bool DonorSearch::least_squares_at(int e, const Vec& p, bool field_only, DonorStencil& s) const {
  s = DonorStencil{};
  const auto& type = type_;
  const auto& adjacency_offset = as_.adjacency_offset_;
  const auto& adjacency = as_.adjacency_;
  auto add = [&](int c) {
    if (type[std::size_t(c)] == CellType::hole || (field_only && type[std::size_t(c)] != CellType::field)) return;
    for (int k = 0; k < s.n; ++k)
      if (s.cell[std::size_t(k)] == c) return;
    if (s.n < kMaxDonorStencil) s.cell[std::size_t(s.n++)] = c;
  };
  add(e);
  for (int k = adjacency_offset[std::size_t(e)]; k < adjacency_offset[std::size_t(e) + 1]; ++k) {
    const int nb = adjacency[std::size_t(k)];
    add(nb);
    for (int l = adjacency_offset[std::size_t(nb)]; l < adjacency_offset[std::size_t(nb) + 1]; ++l)
      add(adjacency[std::size_t(l)]);
  }
  if (!least_squares_weights(mesh_, p, as_.h_m_[std::size_t(e)], s)) return false;
  for (int k = 0; k < s.n; ++k) s.n_fringe += type[std::size_t(s.cell[std::size_t(k)])] == CellType::fringe;
  return true;
}

DonorStencil DonorSearch::stencil(int e, const Vec& p) const {
  const auto& type = type_;
  int b, i, j;
  block_ij(e, b, i, j);
  const auto& B = mesh_.blocks[std::size_t(b)];
  const int off = mesh_.block_offset[std::size_t(b)];
  double xi = 0.5, eta = 0.5;
  if (!invert_bilinear(cell_nodes(B, i, j), p, xi, eta)) xi = eta = 0.5;
  // The quadrilateral of centres around p is most likely the one toward p's quadrant.
  const int a0 = xi < 0.5 ? i - 1 : i, b0 = eta < 0.5 ? j - 1 : j;
  const std::array<std::array<int, 2>, 4> candidates = {
      {{a0, b0}, {2 * i - 1 - a0, b0}, {a0, 2 * j - 1 - b0}, {2 * i - 1 - a0, 2 * j - 1 - b0}}};
  DonorStencil best;
  for (auto [ia, jb] : candidates) {
    if (jb < 0 || jb + 1 >= B.nj) continue;
    int ia1 = ia + 1;
    if (B.periodic_i) {
      ia = (ia + B.ni) % B.ni;
      ia1 = ia1 % B.ni;
    } else if (ia < 0 || ia1 >= B.ni) {
      continue;
    }
    const std::array<int, 4> cs = {off + ia + B.ni * jb, off + ia1 + B.ni * jb, off + ia1 + B.ni * (jb + 1),
                                   off + ia + B.ni * (jb + 1)};
    bool has_hole = false;
    int n_fringe = 0;
    std::array<Vec, 4> q;
    for (std::size_t k = 0; k < 4; ++k) {
      has_hole = has_hole || type[std::size_t(cs[k])] == CellType::hole;
      n_fringe += type[std::size_t(cs[k])] == CellType::fringe;
      q[k] = mesh_.C[std::size_t(cs[k])];
    }
    if (has_hole || (best.valid && n_fringe >= best.n_fringe)) continue;
    double s, t;
    if (!invert_bilinear(q, p, s, t) || s < -kParamTol || s > 1 + kParamTol || t < -kParamTol || t > 1 + kParamTol)
      continue;
    best = DonorStencil{};
    best.valid = true;
    best.n = 4;
    best.n_fringe = n_fringe;
    for (std::size_t k = 0; k < 4; ++k) best.cell[k] = cs[k];
    best.weight[0] = (1 - s) * (1 - t);
    best.weight[1] = s * (1 - t);
    best.weight[2] = s * t;
    best.weight[3] = (1 - s) * t;
    if (n_fringe == 0) return best;
  }
  DonorStencil ls;
  if (least_squares_at(e, p, true, ls)) return ls;
  if (best.valid) return best;
  if (least_squares_at(e, p, false, ls)) return ls;
  return DonorStencil{};
}

// ---------------------------------------------------------------------------------------------

OversetAssembly OversetAssembler::assemble(const Mesh& mesh, const std::vector<std::vector<Polygon>>& walls_W,
                                           const OversetAssembly* previous) const {
  const auto t0 = std::chrono::steady_clock::now();
  const int nc = int(components_.size());
  if (walls_W.size() != components_.size())
    throw InputError("overset walls", std::to_string(walls_W.size()) + " lists",
                     "expected one per component (" + std::to_string(nc) + ")");
  PANTO_CHECK(mesh.n_cells == n_cells_ && mesh.blocks.size() == block_component_.size(),
              "the mesh is not the one the overset assembler was built for");
  const auto n = std::size_t(n_cells_);
  const int nf = options_.fringe_layers;
  const double m = options_.overlap_margin_cells;

  OversetAssembly a;
  a.type.assign(n, CellType::field);
  a.component = cell_component_;
  auto& type = a.type;
  OversetStats& st = a.stats;

  const DonorSearch search(*this, mesh, type);

  // 1. Hole cutting by the walls of the other components. Points nearer the vertices' mean
  // than the nearest edge are inside (the disc about it crosses no edge), those farther than
  // the farthest vertex outside; the winding test decides the rest (a thin ring for a
  // circle's polygon: its cost had been a third of a moving body's reassembly).
  for (int k = 0; k < nc; ++k)
    for (const auto& poly : walls_W[std::size_t(k)]) {
      Eigen::AlignedBox2d box;
      Eigen::Vector2d centre = Eigen::Vector2d::Zero();
      for (const auto& x : poly.points) {
        box.extend(x);
        centre += x;
      }
      centre /= double(std::max<std::size_t>(poly.points.size(), 1));
      double r_out2 = 0, r_in2 = 0;
      if (poly.contains(centre)) {
        r_in2 = std::numeric_limits<double>::infinity();
        for (int e = 0; e < poly.size(); ++e) {
          const Eigen::Vector2d a = poly.point(e), ab = poly.point(e + 1) - a;
          const double t = ab.squaredNorm() > 0 ? std::clamp((centre - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
          r_in2 = std::min(r_in2, (a + t * ab - centre).squaredNorm());
        }
      }
      for (const auto& x : poly.points) r_out2 = std::max(r_out2, (x - centre).squaredNorm());
      for (std::size_t c = 0; c < n; ++c) {
        if (cell_component_[c] == k || !box.contains(mesh.C[c])) continue;
        const double d2 = (mesh.C[c] - centre).squaredNorm();
        if (d2 > r_out2) continue;
        if (d2 < r_in2 || poly.contains(mesh.C[c])) type[c] = CellType::hole;
      }
    }

  // 2. Overlap minimisation, the receiving components in descending priority so that the
  // holes of a covering component are known when it covers another.
  std::vector<int> order(static_cast<std::size_t>(nc));
  for (int k = 0; k < nc; ++k) order[std::size_t(k)] = k;
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
    return components_[std::size_t(x)].priority > components_[std::size_t(y)].priority;
  });
  if (options_.minimise_overlap) {
    std::vector<int> host(n, -1);
    for (int L : order)
      for (int H : order) {
        if (!(components_[std::size_t(H)].priority > components_[std::size_t(L)].priority)) continue;
        for (int b : component_blocks_[std::size_t(L)]) {
          const auto& B = mesh.blocks[std::size_t(b)];
          const int off = mesh.block_offset[std::size_t(b)];
          for (int j = 0; j < B.nj; ++j)
            for (int i = 0; i < B.ni; ++i) {
              const int c = off + i + B.ni * j;
              host[std::size_t(c)] = -1;
              if (type[std::size_t(c)] == CellType::hole || !search.may_contain(H, mesh.C[std::size_t(c)])) continue;
              int seed = i > 0 ? host[std::size_t(c - 1)] : -1;
              if (seed < 0 && j > 0) seed = host[std::size_t(c - B.ni)];
              const int e = search.locate(H, mesh.C[std::size_t(c)], seed, true, &st);
              host[std::size_t(c)] = e;
              if (e < 0 || type[std::size_t(e)] == CellType::hole || overset_fringe_[std::size_t(e)]) continue;
              const double bound_m =
                  std::max((nf + 2 + m) * h_m_[std::size_t(e)] + (nf + 1.5 + m) * h_m_[std::size_t(c)],
                           options_.overlap_fraction * thickness_m_[std::size_t(H)]);
              if (delta_m_[std::size_t(e)] >= bound_m) type[std::size_t(c)] = CellType::hole;
            }
        }
      }
  }

  // 3. Fringe: layers around the holes, then the layers along the overset patches.
  {
    std::vector<int> front, next;
    for (std::size_t c = 0; c < n; ++c)
      if (type[c] == CellType::hole) front.push_back(int(c));
    for (int layer = 0; layer < nf; ++layer) {
      next.clear();
      for (int c : front)
        for (int k = adjacency_offset_[std::size_t(c)]; k < adjacency_offset_[std::size_t(c) + 1]; ++k) {
          const int nb = adjacency_[std::size_t(k)];
          if (type[std::size_t(nb)] == CellType::field) {
            type[std::size_t(nb)] = CellType::fringe;
            next.push_back(nb);
          }
        }
      std::swap(front, next);
    }
    for (std::size_t c = 0; c < n; ++c)
      if (overset_fringe_[c] && type[c] == CellType::field) type[c] = CellType::fringe;
  }

  // 4–5. Donor stencils.
  std::vector<int> previous_donor;
  if (previous && options_.walk && previous->type.size() == n) {
    previous_donor.assign(n, -1);
    for (std::size_t k = 0; k < previous->receptor.size(); ++k)
      previous_donor[std::size_t(previous->receptor[k])] = previous->donor_cell[k];
  }
  a.stencil_offset.push_back(0);
  for (std::size_t c = 0; c < n; ++c) {
    if (type[c] != CellType::fringe) continue;
    const Vec& p = mesh.C[c];
    const int own = cell_component_[c];
    DonorStencil best;
    int best_component = -1, best_cell = -1;
    std::size_t best_group = 0;
    for (std::size_t g = 0; g < order.size();) {
      std::size_t g_end = g;
      while (g_end < order.size() &&
             components_[std::size_t(order[g_end])].priority == components_[std::size_t(order[g])].priority)
        ++g_end;
      for (std::size_t h = g; h < g_end; ++h) {
        const int H = order[h];
        if (H == own) continue;
        const int e = search.locate(H, p, previous_donor.empty() ? -1 : previous_donor[c], false, &st);
        if (e < 0 || type[std::size_t(e)] == CellType::hole) continue;
        const DonorStencil s = search.stencil(e, p);
        if (!s.valid) continue;
        const bool better = !best.valid || s.n_fringe < best.n_fringe ||
                            (s.n_fringe == best.n_fringe && g == best_group &&
                             mesh.V[std::size_t(e)] < mesh.V[std::size_t(best_cell)]);
        if (better) {
          best = s;
          best_component = H;
          best_cell = e;
          best_group = g;
        }
      }
      if (best.valid && best.n_fringe == 0) break;
      g = g_end;
    }
    if (!best.valid) {
      a.orphans.push_back({int(c), p});
      continue;
    }
    a.receptor.push_back(int(c));
    a.donor_component.push_back(best_component);
    a.donor_cell.push_back(best_cell);
    for (int k = 0; k < best.n; ++k) {
      a.stencil_cell.push_back(best.cell[std::size_t(k)]);
      a.stencil_weight.push_back(best.weight[std::size_t(k)]);
    }
    a.stencil_offset.push_back(int(a.stencil_cell.size()));
    st.n_interpolated_donors += best.n_fringe > 0;
    st.n_least_squares += best.least_squares;
  }

  for (const auto t : type) {
    st.n_field += t == CellType::field;
    st.n_fringe += t == CellType::fringe;
    st.n_hole += t == CellType::hole;
  }
  st.n_orphan = int(a.orphans.size());
  st.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return a;
}

CsrMatrix with_overset_rows(const CsrMatrix& M, const OversetAssembly& a) {
  CsrMatrix R;
  with_overset_rows(M, a, R);
  return R;
}

void with_overset_rows(const CsrMatrix& M, const OversetAssembly& a, CsrMatrix& R) {
  thread_local std::vector<int> receptor_of;
  receptor_of.assign(std::size_t(M.n), -1);
  for (std::size_t k = 0; k < a.receptor.size(); ++k) receptor_of[std::size_t(a.receptor[k])] = int(k);
  // the rows' lengths first, then the entries written in place (R's storage is reused)
  R.n = M.n;
  R.row_start.resize(std::size_t(M.n) + 1);
  R.row_start[0] = 0;
  for (int i = 0; i < M.n; ++i) {
    const auto c = std::size_t(i);
    int len = 0;
    if (a.type[c] == CellType::field)
      len = M.row_start[c + 1] - M.row_start[c];
    else if (receptor_of[c] >= 0)
      len = a.stencil_offset[std::size_t(receptor_of[c]) + 1] - a.stencil_offset[std::size_t(receptor_of[c])];
    R.row_start[c + 1] = R.row_start[c] + len;
  }
  R.diag.resize(std::size_t(M.n));
  R.col.resize(std::size_t(R.row_start.back()));
  R.val.resize(std::size_t(R.row_start.back()));
  for (int i = 0; i < M.n; ++i) {
    const auto c = std::size_t(i);
    auto out = std::size_t(R.row_start[c]);
    if (a.type[c] == CellType::field) {
      R.diag[c] = M.diag[c];
      const auto lo = std::size_t(M.row_start[c]), hi = std::size_t(M.row_start[c + 1]);
      std::copy(M.col.begin() + std::ptrdiff_t(lo), M.col.begin() + std::ptrdiff_t(hi), R.col.begin() + std::ptrdiff_t(out));
      std::copy(M.val.begin() + std::ptrdiff_t(lo), M.val.begin() + std::ptrdiff_t(hi), R.val.begin() + std::ptrdiff_t(out));
    } else {
      R.diag[c] = 1.0;
      if (receptor_of[c] >= 0) {
        const auto r = std::size_t(receptor_of[c]);
        for (int s = a.stencil_offset[r]; s < a.stencil_offset[r + 1]; ++s, ++out) {
          R.col[out] = a.stencil_cell[std::size_t(s)];
          R.val[out] = -a.stencil_weight[std::size_t(s)];
        }
      }
    }
  }
}

void set_overset_rhs(const OversetAssembly& a, const std::vector<double>& x, std::vector<double>& b) {
  for (std::size_t c = 0; c < b.size(); ++c)
    if (a.type[c] != CellType::field) b[c] = a.type[c] == CellType::hole ? x[c] : 0.0;
  for (const Orphan& o : a.orphans) b[std::size_t(o.cell)] = x[std::size_t(o.cell)];
}

}  // namespace panto::hifi

namespace panto::hifi {

Colouring overset_colouring(const CsrMatrix& A, const OversetAssembly& a, const RowPattern& mesh_rows,
                            const std::vector<int>& mesh_colour) {
  const int n = A.n;
  PANTO_CHECK(mesh_colour.size() == std::size_t(n) && mesh_rows.row_start.size() == std::size_t(n) + 1,
              "overset colouring: a colouring of another mesh");
  std::vector<int> colour = mesh_colour;
  int n_colours = 0;
  for (int c : colour) n_colours = std::max(n_colours, c + 1);
  // the receptors each receptor is a donor of (receptor rows read only their donors)
  std::vector<int> receptor_of(std::size_t(n), -1);
  for (std::size_t k = 0; k < a.receptor.size(); ++k) receptor_of[std::size_t(a.receptor[k])] = int(k);
  std::vector<int> reader_start(a.receptor.size() + 1, 0), readers;
  for (std::size_t k = 0; k < a.receptor.size(); ++k) {
    const auto r = std::size_t(a.receptor[k]);
    for (int e = A.row_start[r]; e < A.row_start[r + 1]; ++e) {
      const int q = receptor_of[std::size_t(A.col[std::size_t(e)])];
      if (q >= 0) ++reader_start[std::size_t(q) + 1];
    }
  }
  for (std::size_t k = 0; k < a.receptor.size(); ++k) reader_start[k + 1] += reader_start[k];
  readers.resize(std::size_t(reader_start.back()));
  std::vector<int> fill(reader_start.begin(), reader_start.end() - 1);
  for (std::size_t k = 0; k < a.receptor.size(); ++k) {
    const auto r = std::size_t(a.receptor[k]);
    for (int e = A.row_start[r]; e < A.row_start[r + 1]; ++e) {
      const int q = receptor_of[std::size_t(A.col[std::size_t(e)])];
      if (q >= 0) readers[std::size_t(fill[std::size_t(q)]++)] = int(r);
    }
  }
  std::vector<int> used;  // used[c] == r: colour c taken by a row r may not share it with
  for (std::size_t k = 0; k < a.receptor.size(); ++k) {
    const int r = a.receptor[k];
    const auto mark = [&](int j) {
      const auto c = std::size_t(colour[std::size_t(j)]);
      if (c >= used.size()) used.resize(c + 1, -1);
      used[c] = r;
    };
    for (int e = A.row_start[std::size_t(r)]; e < A.row_start[std::size_t(r) + 1]; ++e) mark(A.col[std::size_t(e)]);
    for (int q = reader_start[k]; q < reader_start[k + 1]; ++q) mark(readers[std::size_t(q)]);
    const auto own = std::size_t(colour[std::size_t(r)]);
    if (own >= used.size() || used[own] != r) continue;  // no conflict: the mesh's colour stays
    for (int e = mesh_rows.row_start[std::size_t(r)]; e < mesh_rows.row_start[std::size_t(r) + 1]; ++e)
      mark(mesh_rows.col[std::size_t(e)]);
    int c = 0;
    while (std::size_t(c) < used.size() && used[std::size_t(c)] == r) ++c;
    colour[std::size_t(r)] = c;
    n_colours = std::max(n_colours, c + 1);
  }
  return colouring_groups(std::move(colour), n_colours);
}

void OversetCoarseOperator::build(const Mesh& mesh, const OversetAssembly& a) {
  const int n = mesh.n_cells;
  PANTO_CHECK(a.type.size() == std::size_t(n), "overset assembly of another mesh");
  a_ = &a;
  // The mesh's rows, each sorted by column, once per topology (rigid motion keeps it).
  if (int(mesh_rows_.row_start.size()) != n + 1 || mesh_rows_.face.size() != 2 * std::size_t(mesh.n_faces())) {
    mesh_rows_ = RowPattern::of(mesh);
    std::vector<int> order;
    RowPattern& p = mesh_rows_;
    for (int i = 0; i < n; ++i) {
      const int b = p.row_start[std::size_t(i)], e = p.row_start[std::size_t(i) + 1];
      order.resize(std::size_t(e - b));
      for (int k = b; k < e; ++k) order[std::size_t(k - b)] = k;
      std::sort(order.begin(), order.end(), [&](int x, int y) { return p.col[std::size_t(x)] < p.col[std::size_t(y)]; });
      std::vector<int> c(order.size()), f(order.size());
      std::vector<char> o(order.size());
      for (std::size_t q = 0; q < order.size(); ++q) {
        c[q] = p.col[std::size_t(order[q])];
        f[q] = p.face[std::size_t(order[q])];
        o[q] = p.owner_side[std::size_t(order[q])];
      }
      std::copy(c.begin(), c.end(), p.col.begin() + b);
      std::copy(f.begin(), f.end(), p.face.begin() + b);
      std::copy(o.begin(), o.end(), p.owner_side.begin() + b);
    }
  }
  // (the work vectors and M_ keep their storage from one assembly to the next)
  std::vector<char>& solved = work_solved_;
  solved.resize(std::size_t(n));
  for (int c = 0; c < n; ++c) solved[std::size_t(c)] = a.type[std::size_t(c)] == CellType::field;
  for (int r : a.receptor) solved[std::size_t(r)] = 1;
  // Rows that take part: field cells and receptors; holes and orphans are identity rows. Each
  // row holds its solved face neighbours and its stencil links (receptor to donor, donor to
  // receptor), in column order: the mesh's sorted row merged with the row's links, sorted
  // (a few rows, a few entries each); a link listed from both of its ends is one entry.
  std::vector<int>& link_start = work_start_;
  std::vector<int>& links = work_cols_;  // per row's link: column, then 2 s + (0: r→d, 1: d→r)
  std::vector<int>& fill = work_fill_;
  link_start.assign(std::size_t(n) + 1, 0);
  for (std::size_t k = 0; k < a.receptor.size(); ++k) {
    const int r = a.receptor[k];
    for (int s = a.stencil_offset[k]; s < a.stencil_offset[k + 1]; ++s) {
      const int d = a.stencil_cell[std::size_t(s)];
      if (d == r || !solved[std::size_t(d)]) continue;
      ++link_start[std::size_t(r) + 1];
      ++link_start[std::size_t(d) + 1];
    }
  }
  for (int i = 0; i < n; ++i) link_start[std::size_t(i) + 1] += link_start[std::size_t(i)];
  links.resize(2 * std::size_t(link_start.back()));
  fill.assign(link_start.begin(), link_start.end() - 1);
  for (std::size_t k = 0; k < a.receptor.size(); ++k) {
    const int r = a.receptor[k];
    for (int s = a.stencil_offset[k]; s < a.stencil_offset[k + 1]; ++s) {
      const int d = a.stencil_cell[std::size_t(s)];
      if (d == r || !solved[std::size_t(d)]) continue;
      const int qr = fill[std::size_t(r)]++, qd = fill[std::size_t(d)]++;
      links[2 * std::size_t(qr)] = d;
      links[2 * std::size_t(qr) + 1] = 2 * s;
      links[2 * std::size_t(qd)] = r;
      links[2 * std::size_t(qd) + 1] = 2 * s + 1;
    }
  }
  face_slot_owner_.resize(std::size_t(mesh.n_faces()));
  face_slot_neighbour_.resize(std::size_t(mesh.n_faces()));
  link_slot_rd_.assign(a.stencil_cell.size(), -1);
  link_slot_dr_.assign(a.stencil_cell.size(), -1);
  M_.n = n;
  M_.row_start.resize(std::size_t(n) + 1);
  M_.row_start[0] = 0;
  M_.col.resize(mesh_rows_.col.size() + std::size_t(link_start.back()));
  const RowPattern& p = mesh_rows_;
  int out = 0;
  for (int i = 0; i < n; ++i) {
    const int mb = p.row_start[std::size_t(i)], me = p.row_start[std::size_t(i) + 1];
    if (!solved[std::size_t(i)]) {
      for (int k = mb; k < me; ++k)
        (p.owner_side[std::size_t(k)] ? face_slot_owner_ : face_slot_neighbour_)[std::size_t(p.face[std::size_t(k)])] = -1;
      M_.row_start[std::size_t(i) + 1] = out;
      continue;
    }
    // the row's links in column order (insertion sort: a handful)
    const int lb = link_start[std::size_t(i)], le = link_start[std::size_t(i) + 1];
    for (int q = lb + 1; q < le; ++q)
      for (int t = q; t > lb && links[2 * std::size_t(t)] < links[2 * std::size_t(t - 1)]; --t) {
        std::swap(links[2 * std::size_t(t)], links[2 * std::size_t(t - 1)]);
        std::swap(links[2 * std::size_t(t) + 1], links[2 * std::size_t(t - 1) + 1]);
      }
    int k = mb, q = lb;
    while (k < me || q < le) {
      while (k < me && !solved[std::size_t(p.col[std::size_t(k)])]) {
        (p.owner_side[std::size_t(k)] ? face_slot_owner_ : face_slot_neighbour_)[std::size_t(p.face[std::size_t(k)])] = -1;
        ++k;
      }
      const int cf = k < me ? p.col[std::size_t(k)] : std::numeric_limits<int>::max();
      const int cl = q < le ? links[2 * std::size_t(q)] : std::numeric_limits<int>::max();
      const int c = std::min(cf, cl);
      if (c == std::numeric_limits<int>::max()) break;
      const int pos = out++;
      M_.col[std::size_t(pos)] = c;
      for (; k < me && p.col[std::size_t(k)] == c; ++k)
        (p.owner_side[std::size_t(k)] ? face_slot_owner_ : face_slot_neighbour_)[std::size_t(p.face[std::size_t(k)])] = pos;
      for (; q < le && links[2 * std::size_t(q)] == c; ++q) {
        const int code = links[2 * std::size_t(q) + 1];
        (code & 1 ? link_slot_dr_ : link_slot_rd_)[std::size_t(code >> 1)] = pos;
      }
    }
    M_.row_start[std::size_t(i) + 1] = out;
  }
  M_.col.resize(std::size_t(out));
  M_.val.assign(M_.col.size(), 0.0);
  M_.diag.assign(std::size_t(n), 1.0);
}

void OversetCoarseOperator::fill(const std::vector<double>& off, const std::vector<double>& diag, double link_factor) {
  fill_values(off, diag, link_factor, false);
}

void OversetCoarseOperator::fill_values(const std::vector<double>& off, const std::vector<double>& diag,
                                        double link_factor, bool equal_links) {
  PANTO_CHECK(a_ && off.size() == face_slot_owner_.size() && diag.size() == std::size_t(M_.n),
              "overset coarse operator: values of another mesh or assembly");
  const OversetAssembly& a = *a_;
  std::fill(M_.val.begin(), M_.val.end(), 0.0);
  for (std::size_t f = 0; f < off.size(); ++f) {
    const int so = face_slot_owner_[f];
    if (so < 0) continue;
    M_.val[std::size_t(so)] += off[f];
    M_.val[std::size_t(face_slot_neighbour_[f])] += off[f];
  }
  for (std::size_t c = 0; c < diag.size(); ++c) M_.diag[c] = a.type[c] == CellType::field ? diag[c] : 1.0;
  // the receptors' kept face couplings: their rows hold nothing else yet (each entry one face)
  face_sum_.assign(a.receptor.size(), 0.0);
  for (std::size_t k = 0; k < a.receptor.size(); ++k) {
    const auto r = std::size_t(a.receptor[k]);
    for (int e = M_.row_start[r]; e < M_.row_start[r + 1]; ++e) face_sum_[k] += std::abs(M_.val[std::size_t(e)]);
  }
  receptor_scale_.assign(a.receptor.size(), 1.0);
  for (std::size_t k = 0; k < a.receptor.size(); ++k) {
    const auto r = std::size_t(a.receptor[k]);
    // a receptor whose neighbours are all holes or orphans keeps a unit scale
    const double s_r = face_sum_[k] > 0 ? face_sum_[k] : 1.0;
    M_.diag[r] = s_r;
    receptor_scale_[k] = link_factor * s_r;
    auto weight = [&](int s) { return equal_links ? 1.0 : std::abs(a.stencil_weight[std::size_t(s)]); };
    double wsum = 0;
    for (int s = a.stencil_offset[k]; s < a.stencil_offset[k + 1]; ++s)
      if (link_slot_rd_[std::size_t(s)] >= 0) wsum += weight(s);
    if (wsum <= 0) continue;
    for (int s = a.stencil_offset[k]; s < a.stencil_offset[k + 1]; ++s) {
      if (link_slot_rd_[std::size_t(s)] < 0) continue;
      const double l = link_factor * s_r * weight(s) / wsum;
      M_.val[std::size_t(link_slot_rd_[std::size_t(s)])] -= l;
      M_.val[std::size_t(link_slot_dr_[std::size_t(s)])] -= l;
      M_.diag[r] += l;
      M_.diag[std::size_t(a.stencil_cell[std::size_t(s)])] += l;
    }
  }
}

void OversetCoarseOperator::scale_receptor_rows(CsrMatrix& A) const {
  const OversetAssembly& a = *a_;
  PANTO_CHECK(A.n == M_.n && receptor_scale_.size() == a.receptor.size(), "receptor scales of another matrix");
  for (std::size_t k = 0; k < a.receptor.size(); ++k) {
    const auto r = std::size_t(a.receptor[k]);
    const double c = receptor_scale_[k];
    A.diag[r] *= c;
    for (int e = A.row_start[r]; e < A.row_start[r + 1]; ++e) A.val[std::size_t(e)] *= c;
  }
}

void OversetCoarseOperator::fill_geometric(const Mesh& mesh, double link_factor) {
  std::vector<double>&off = work_off_, &diag = work_diag_;
  off.resize(std::size_t(mesh.n_faces()));
  diag.assign(std::size_t(mesh.n_cells), 0.0);
  for (std::size_t f = 0; f < off.size(); ++f) {
    off[f] = -mesh.Sf[f].squaredNorm() / mesh.Sf[f].dot(mesh.d[f]);
    diag[std::size_t(mesh.owner[f])] -= 1.001 * off[f];
    diag[std::size_t(mesh.neighbour[f])] -= 1.001 * off[f];
  }
  fill_values(off, diag, link_factor, /*equal_links=*/true);
}

}  // namespace panto::hifi
