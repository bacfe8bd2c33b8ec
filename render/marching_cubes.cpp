#include "render/marching_cubes.h"

#include <array>
#include <cmath>
#include <map>

namespace panto::render {

namespace {

// Corner c of a unit cube sits at (c & 1, (c >> 1) & 1, (c >> 2) & 1).
struct EdgeDef {
  int c0, c1, axis;
};

std::array<EdgeDef, 12> make_edges() {
  std::array<EdgeDef, 12> edges{};
  int n = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int c = 0; c < 8; ++c)
      if (!((c >> axis) & 1)) edges[n++] = {c, c | (1 << axis), axis};
  return edges;
}

const std::array<EdgeDef, 12> kEdges = make_edges();

int edge_of(int a, int b) {
  for (int e = 0; e < 12; ++e)
    if ((kEdges[e].c0 == a && kEdges[e].c1 == b) || (kEdges[e].c0 == b && kEdges[e].c1 == a)) return e;
  return -1;
}

// Triangles per case as edge triples, −1 terminated.
using CaseTable = std::array<std::array<int, 32>, 256>;  // ≤ 12 crossed edges → ≤ 10 triangles

CaseTable make_table() {
  CaseTable table{};
  for (int mask = 0; mask < 256; ++mask) {
    table[mask].fill(-1);
    std::map<int, int> next;  // segment start edge → end edge
    for (int axis = 0; axis < 3; ++axis) {
      const int b = (axis + 1) % 3, c = (axis + 2) % 3;
      for (int side = 0; side < 2; ++side) {
        // Counter-clockwise seen from outside: (b, c) bits 00, 10, 11, 01 for side 1, reversed for side 0.
        int ring[4];
        const int bc[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        for (int k = 0; k < 4; ++k) {
          const int kk = side ? k : 3 - k;
          ring[k] = (side << axis) | (bc[kk][0] << b) | (bc[kk][1] << c);
        }
        bool inside[4];
        for (int k = 0; k < 4; ++k) inside[k] = (mask >> ring[k]) & 1;
        for (int k = 0; k < 4; ++k) {
          // A run of outside corners starts at k when k is outside and k−1 inside.
          if (inside[k] || !inside[(k + 3) % 4]) continue;
          int end = k;
          while (!inside[(end + 1) % 4]) end = (end + 1) % 4;
          const int e_in = edge_of(ring[(k + 3) % 4], ring[k]);
          const int e_out = edge_of(ring[end], ring[(end + 1) % 4]);
          next[e_in] = e_out;
        }
      }
    }
    int t = 0;
    while (!next.empty()) {
      std::vector<int> loop;
      int e = next.begin()->first;
      while (next.count(e)) {
        loop.push_back(e);
        const int n = next[e];
        next.erase(e);
        e = n;
      }
      for (std::size_t k = 1; k + 1 < loop.size(); ++k) {
        table[mask][t++] = loop[0];
        table[mask][t++] = loop[k];
        table[mask][t++] = loop[k + 1];
      }
    }
  }
  return table;
}

const CaseTable& case_table() {
  static const CaseTable table = make_table();
  return table;
}

}  // namespace

TriangleMesh marching_cubes(const UniformGrid3D& grid, const std::string& field_name, double level,
                            const std::string& colour_field) {
  const Field3D& f = grid.field(field_name);
  const Field3D& colour = colour_field.empty() ? f : grid.field(colour_field);
  const CaseTable& table = case_table();
  const int nx = grid.nx, ny = grid.ny, nz = grid.nz;
  const Eigen::Vector3d h = grid.spacing_m;
  TriangleMesh mesh;

  auto value = [&](int i, int j, int k) { return double(f.values[grid.node(i, j, k)]); };
  auto gradient = [&](int i, int j, int k) {
    const int ii[3] = {i, j, k}, n[3] = {nx, ny, nz};
    Eigen::Vector3d g;
    for (int a = 0; a < 3; ++a) {
      int lo[3] = {i, j, k}, hi[3] = {i, j, k};
      lo[a] = std::max(0, ii[a] - 1);
      hi[a] = std::min(n[a] - 1, ii[a] + 1);
      g[a] = (value(hi[0], hi[1], hi[2]) - value(lo[0], lo[1], lo[2])) / ((hi[a] - lo[a]) * h[a]);
    }
    return g;
  };

  // Edge → vertex ids: x/y edges on the two z layers of the slab, z edges inside it.
  const std::size_t layer = std::size_t(nx) * std::size_t(ny);
  std::vector<int> x_edges[2] = {std::vector<int>(layer, -1), std::vector<int>(layer, -1)};
  std::vector<int> y_edges[2] = {std::vector<int>(layer, -1), std::vector<int>(layer, -1)};
  std::vector<int> z_edges(layer, -1);

  auto vertex = [&](int i, int j, int k, int e, int slab_k) -> std::uint32_t {
    const EdgeDef& d = kEdges[e];
    const int dx = d.c0 & 1, dy = (d.c0 >> 1) & 1, dz = (d.c0 >> 2) & 1;
    const int ni = i + dx, nj = j + dy, nk = k + dz;
    const std::size_t idx = std::size_t(ni) + std::size_t(nx) * std::size_t(nj);
    int* slot = d.axis == 0 ? &x_edges[(nk - slab_k)][idx] : d.axis == 1 ? &y_edges[(nk - slab_k)][idx] : &z_edges[idx];
    if (*slot >= 0) return std::uint32_t(*slot);
    const int mi = ni + (d.axis == 0), mj = nj + (d.axis == 1), mk = nk + (d.axis == 2);
    const double f0 = value(ni, nj, nk) - level, f1 = value(mi, mj, mk) - level;
    const double t = f0 / (f0 - f1);
    const Eigen::Vector3d p0 = grid.position_m(ni, nj, nk), p1 = grid.position_m(mi, mj, mk);
    const Eigen::Vector3d g = (1 - t) * gradient(ni, nj, nk) + t * gradient(mi, mj, mk);
    const double c0 = colour.values[grid.node(ni, nj, nk)], c1 = colour.values[grid.node(mi, mj, mk)];
    *slot = int(mesh.positions_m.size());
    mesh.positions_m.push_back((p0 + t * (p1 - p0)).cast<float>());
    const double gn = g.norm();
    mesh.normals.push_back(gn > 0 ? Eigen::Vector3f((-g / gn).cast<float>()) : Eigen::Vector3f(0, 0, 1));
    mesh.scalars.push_back(float(c0 + t * (c1 - c0)));
    return std::uint32_t(*slot);
  };

  for (int k = 0; k < nz - 1; ++k) {
    std::swap(x_edges[0], x_edges[1]);
    std::swap(y_edges[0], y_edges[1]);
    std::fill(x_edges[1].begin(), x_edges[1].end(), -1);
    std::fill(y_edges[1].begin(), y_edges[1].end(), -1);
    std::fill(z_edges.begin(), z_edges.end(), -1);
    if (k == 0) {
      std::fill(x_edges[0].begin(), x_edges[0].end(), -1);
      std::fill(y_edges[0].begin(), y_edges[0].end(), -1);
    }
    for (int j = 0; j < ny - 1; ++j)
      for (int i = 0; i < nx - 1; ++i) {
        int mask = 0;
        for (int c = 0; c < 8; ++c)
          if (value(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)) > level) mask |= 1 << c;
        if (mask == 0 || mask == 255) continue;
        const auto& tri = table[mask];
        for (int t = 0; t < 30 && tri[t] >= 0; t += 3) {
          const std::uint32_t a = vertex(i, j, k, tri[t], k);
          const std::uint32_t b = vertex(i, j, k, tri[t + 1], k);
          const std::uint32_t c = vertex(i, j, k, tri[t + 2], k);
          mesh.indices.insert(mesh.indices.end(), {a, c, b});  // counter-clockwise seen from outside
        }
      }
  }
  return mesh;
}

}  // namespace panto::render
