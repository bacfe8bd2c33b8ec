#include "hifi/face_matrix_solve.h"

#include <algorithm>
#include <cmath>

namespace panto::hifi {

CellFaces cell_face_adjacency(const Mesh& m) {
  CellFaces cf(std::size_t(m.n_cells));
  for (int f = 0; f < m.n_faces(); ++f) {
    cf[std::size_t(m.owner[std::size_t(f)])].push_back({f, +1});
    cf[std::size_t(m.neighbour[std::size_t(f)])].push_back({f, -1});
  }
  return cf;
}

int symmetric_gauss_seidel(const Mesh& m, const CellFaces& adj, const std::vector<double>& aP,
                           const std::vector<double>& aO, const std::vector<double>& aN, const std::vector<double>& b,
                           std::vector<double>& x, const GaussSeidelControl& ctl) {
  const auto n = std::size_t(m.n_cells);
  int sweeps = 0;
  double r0 = -1;
  for (int it = 0; it < ctl.max_sweeps; ++it) {
    double res = 0, norm = 0;
    auto relax = [&](std::size_t c) {
      if (ctl.fixed && (*ctl.fixed)[c]) {
        x[c] = (*ctl.fixed_value)[c];
        return;
      }
      double s = b[c];
      for (const auto& [f, sign] : adj[c]) {
        const auto fi = std::size_t(f);
        s -= sign > 0 ? aO[fi] * x[std::size_t(m.neighbour[fi])] : aN[fi] * x[std::size_t(m.owner[fi])];
      }
      const double xn = std::max(ctl.floor, s / aP[c]);
      res += std::abs(xn - x[c]) * aP[c];
      norm += std::abs(b[c]);
      x[c] = xn;
    };
    for (std::size_t c = 0; c < n; ++c) relax(c);
    for (std::size_t c = n; c-- > 0;) relax(c);
    ++sweeps;
    if (r0 < 0) r0 = std::max(res, 1e-300);
    if (res <= ctl.tolerance * std::max(norm, 1e-300) || res <= ctl.drop * r0) break;
  }
  return sweeps;
}

}  // namespace panto::hifi
