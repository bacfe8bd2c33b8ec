#include "hifi/grid/mesh.h"

#include <cmath>
#include <map>
#include <stdexcept>

namespace panto::hifi {

const Patch* Mesh::patch(const std::string& name) const {
  for (const auto& p : patches)
    if (p.name == name) return &p;
  return nullptr;
}

double Mesh::total_volume() const {
  double s = 0;
  for (double v : V) s += v;
  return s;
}

namespace {

using Vec = Eigen::Vector2d;

// Polygon area and centroid of a quadrilateral (shoelace).
void quad_geometry(const Vec& a, const Vec& b, const Vec& c, const Vec& d, double& area, Vec& centroid) {
  const Vec p[4] = {a, b, c, d};
  double A = 0;
  Vec cx = Vec::Zero();
  for (int k = 0; k < 4; ++k) {
    const Vec& u = p[k];
    const Vec& v = p[(k + 1) % 4];
    const double cross = u.x() * v.y() - v.x() * u.y();
    A += cross;
    cx += (u + v) * cross;
  }
  area = 0.5 * A;
  centroid = cx / (3 * A);
}

// A face from node a to node b, with the cell on its left when walking a → b... The outward
// normal of a counter-clockwise cell for its edge a → b is (dy, −dx).
Vec edge_normal(const Vec& a, const Vec& b) { return Vec(b.y() - a.y(), -(b.x() - a.x())); }

struct SideFace {
  int cell;
  Vec Sf, Cf;  // outward from `cell`
};

// The faces of one side of a block, in increasing index along the side, outward normals.
std::vector<SideFace> side_faces(const StructuredBlock& b, int side, int offset) {
  std::vector<SideFace> out;
  auto cell = [&](int i, int j) { return offset + i + b.ni * j; };
  if (side == 0 || side == 1) {
    const int i = side == 0 ? 0 : b.ni;
    for (int j = 0; j < b.nj; ++j) {
      // cell edge on i-min goes from node(i, j+1) to node(i, j) (counter-clockwise)
      const Vec a = side == 0 ? b.node(i, j + 1) : b.node(i, j);
      const Vec c = side == 0 ? b.node(i, j) : b.node(i, j + 1);
      out.push_back({cell(side == 0 ? 0 : b.ni - 1, j), edge_normal(a, c), 0.5 * (a + c)});
    }
  } else {
    const int j = side == 2 ? 0 : b.nj;
    for (int i = 0; i < b.ni; ++i) {
      const Vec a = side == 2 ? b.node(i, j) : b.node(i + 1, j);
      const Vec c = side == 2 ? b.node(i + 1, j) : b.node(i, j);
      out.push_back({cell(i, side == 2 ? 0 : b.nj - 1), edge_normal(a, c), 0.5 * (a + c)});
    }
  }
  return out;
}

}  // namespace

Mesh assemble_mesh(const std::vector<StructuredBlock>& blocks) {
  Mesh m;
  m.blocks = blocks;
  for (const auto& b : blocks) {
    if (b.ni < 1 || b.nj < 1 || b.nodes.size() != std::size_t((b.ni + 1) * (b.nj + 1)))
      throw std::invalid_argument("block '" + b.name + "': node array does not match ni, nj");
    m.block_offset.push_back(m.n_cells);
    m.n_cells += b.ni * b.nj;
  }
  m.C.resize(std::size_t(m.n_cells));
  m.V.resize(std::size_t(m.n_cells));
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    const auto& b = blocks[bi];
    for (int j = 0; j < b.nj; ++j)
      for (int i = 0; i < b.ni; ++i) {
        const int c = m.cell_index(int(bi), i, j);
        quad_geometry(b.node(i, j), b.node(i + 1, j), b.node(i + 1, j + 1), b.node(i, j + 1), m.V[std::size_t(c)],
                      m.C[std::size_t(c)]);
        if (!(m.V[std::size_t(c)] > 0))
          throw std::invalid_argument("block '" + b.name + "': cell (" + std::to_string(i) + ", " +
                                      std::to_string(j) + ") has area " + std::to_string(m.V[std::size_t(c)]) +
                                      " m^2: expected > 0 (nodes counter-clockwise, not folded)");
      }
  }

  auto add_internal = [&](int P, int N, const Vec& Sf, const Vec& Cf, const Vec& shift_N) {
    // shift_N: translation that brings N's centroid next to P across a periodic seam.
    const Vec CN = m.C[std::size_t(N)] + shift_N;
    const Vec dPN = CN - m.C[std::size_t(P)];
    m.owner.push_back(P);
    m.neighbour.push_back(N);
    m.Sf.push_back(Sf);
    m.Cf.push_back(Cf);
    m.d.push_back(dPN);
    // Weight from the distances of the centroids to the face along the normal.
    const Vec n = Sf.normalized();
    const double dP = std::abs((Cf - m.C[std::size_t(P)]).dot(n)), dN = std::abs((CN - Cf).dot(n));
    m.w.push_back(dN / (dP + dN));
  };

  // Internal faces inside each block.
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    const auto& b = blocks[bi];
    for (int j = 0; j < b.nj; ++j)
      for (int i = 0; i < b.ni; ++i) {
        const int P = m.cell_index(int(bi), i, j);
        if (i + 1 < b.ni) {
          const Vec a = b.node(i + 1, j), c = b.node(i + 1, j + 1);
          add_internal(P, m.cell_index(int(bi), i + 1, j), edge_normal(a, c), 0.5 * (a + c), Vec::Zero());
        }
        if (j + 1 < b.nj) {
          const Vec a = b.node(i + 1, j + 1), c = b.node(i, j + 1);
          add_internal(P, m.cell_index(int(bi), i, j + 1), edge_normal(a, c), 0.5 * (a + c), Vec::Zero());
        }
      }
  }

  // Seams: periodic sides of one block, and connected ("") sides between blocks.
  struct Pending {
    int block, side;
    std::vector<SideFace> faces;
  };
  std::vector<Pending> open;
  std::map<std::string, std::size_t> patch_index;
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    const auto& b = blocks[bi];
    const int off = m.block_offset[bi];
    bool glued[4] = {false, false, false, false};
    auto glue_opposite = [&](int lo, int hi) {
      // lo side's faces are owners; the hi side's matching face (same index) is the neighbour.
      const auto f_lo = side_faces(b, lo, off), f_hi = side_faces(b, hi, off);
      for (std::size_t k = 0; k < f_lo.size(); ++k) {
        const Vec shift = f_hi[k].Cf - f_lo[k].Cf;  // moves a lo-side cell across the seam
        add_internal(f_hi[k].cell, f_lo[k].cell, f_hi[k].Sf, f_hi[k].Cf, shift);
      }
      glued[lo] = glued[hi] = true;
    };
    if (b.periodic_i || (b.side_patch[0] == "periodic" && b.side_patch[1] == "periodic")) glue_opposite(0, 1);
    if (b.side_patch[2] == "periodic" && b.side_patch[3] == "periodic") glue_opposite(2, 3);
    for (int s = 0; s < 4; ++s) {
      if (glued[s]) continue;
      if (b.side_patch[std::size_t(s)].empty()) {
        open.push_back({int(bi), s, side_faces(b, s, off)});
        continue;
      }
      if (b.side_patch[std::size_t(s)] == "periodic")
        throw std::invalid_argument("block '" + b.name + "': side " + std::to_string(s) +
                                    " is \"periodic\" but its opposite side is not");
      const std::string& name = b.side_patch[std::size_t(s)];
      if (!patch_index.count(name)) {
        patch_index[name] = m.patches.size();
        m.patches.push_back({name, {}, {}, {}});
      }
      Patch& p = m.patches[patch_index[name]];
      for (const auto& f : side_faces(b, s, off)) {
        p.cell.push_back(f.cell);
        p.Sf.push_back(f.Sf);
        p.Cf.push_back(f.Cf);
      }
    }
  }
  // Connected sides: match faces by centre.
  std::vector<bool> used(open.size(), false);
  for (std::size_t a = 0; a < open.size(); ++a) {
    if (used[a]) continue;
    bool matched = false;
    for (std::size_t c = a + 1; c < open.size() && !matched; ++c) {
      if (used[c] || open[c].faces.size() != open[a].faces.size()) continue;
      const auto& fa = open[a].faces;
      const auto& fc = open[c].faces;
      const double tol = 1e-9 * std::sqrt(fa.front().Sf.norm() * fa.front().Sf.norm() + 1e-30);
      // sides may run in opposite directions
      for (int dir : {1, -1}) {
        bool ok = true;
        const std::size_t n = fa.size();
        for (std::size_t k = 0; k < n && ok; ++k) {
          const std::size_t kc = dir == 1 ? k : n - 1 - k;
          ok = (fa[k].Cf - fc[kc].Cf).norm() <= tol + 1e-12;
        }
        if (!ok) continue;
        for (std::size_t k = 0; k < n; ++k) {
          const std::size_t kc = dir == 1 ? k : n - 1 - k;
          add_internal(fa[k].cell, fc[kc].cell, fa[k].Sf, fa[k].Cf, Vec::Zero());
        }
        used[a] = used[c] = matched = true;
        break;
      }
    }
    if (!matched)
      throw std::invalid_argument("block '" + blocks[std::size_t(open[a].block)].name + "': side " +
                                  std::to_string(open[a].side) +
                                  " has no patch name and no coincident side of another block");
  }
  return m;
}

}  // namespace panto::hifi
