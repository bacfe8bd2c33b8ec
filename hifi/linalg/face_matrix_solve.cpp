#include "hifi/linalg/face_matrix_solve.h"

namespace panto::hifi {

CellFaces cell_face_adjacency(const Mesh& m) {
  CellFaces cf(std::size_t(m.n_cells));
  for (int f = 0; f < m.n_faces(); ++f) {
    cf[std::size_t(m.owner[std::size_t(f)])].push_back({f, +1});
    cf[std::size_t(m.neighbour[std::size_t(f)])].push_back({f, -1});
  }
  return cf;
}

RowPattern RowPattern::of(const Mesh& m) {
  RowPattern p;
  const CellFaces adj = cell_face_adjacency(m);
  p.row_start.assign(std::size_t(m.n_cells) + 1, 0);
  for (int c = 0; c < m.n_cells; ++c) {
    for (const auto& [f, sign] : adj[std::size_t(c)]) {
      p.col.push_back(sign > 0 ? m.neighbour[std::size_t(f)] : m.owner[std::size_t(f)]);
      p.face.push_back(f);
      p.owner_side.push_back(sign > 0);
    }
    p.row_start[std::size_t(c) + 1] = int(p.col.size());
  }
  return p;
}

CsrMatrix RowPattern::matrix() const {
  CsrMatrix A;
  A.n = int(row_start.size()) - 1;
  A.row_start = row_start;
  A.col = col;
  A.val.assign(col.size(), 0.0);
  A.diag.assign(std::size_t(A.n), 0.0);
  return A;
}

void RowPattern::gather(const std::vector<double>& aO, const std::vector<double>& aN, CsrMatrix& A) const {
  const auto nnz = col.size();
  parallel_for(std::size_t(0), nnz, [&](std::size_t k) {
    const auto f = std::size_t(face[k]);
    A.val[k] = owner_side[k] ? aO[f] : aN[f];
  }, 4 * kRowChunk);
}

}  // namespace panto::hifi
