// The cell–face adjacency of a mesh and the row layout of its face-based matrices
//   a_P x_P + Σ_faces a_f x_other = b_P
// assembled per face with the off-diagonal seen from the owner's row (a_owner) and from the
// neighbour's row (a_neighbour), as for the momentum, scalar and pressure equations.
#pragma once

#include <utility>
#include <vector>

#include "hifi/linalg/csr_matrix.h"
#include "hifi/grid/mesh.h"

namespace panto::hifi {

/// Per cell: (face, +1 when the cell owns it, −1 when it is the neighbour).
using CellFaces = std::vector<std::vector<std::pair<int, int>>>;
CellFaces cell_face_adjacency(const Mesh& mesh);

/// Rows of a mesh's cell matrices: entry k of row i couples cell i to cell `col[k]` through
/// face `face[k]`, of which i is the owner when owner_side[k] (faces in adjacency order).
struct RowPattern {
  std::vector<int> row_start, col, face;
  std::vector<char> owner_side;

  static RowPattern of(const Mesh& mesh);
  /// A with this pattern, its values zero.
  CsrMatrix matrix() const;
  /// Off-diagonal values in row order from the per-face coefficients.
  void gather(const std::vector<double>& a_owner, const std::vector<double>& a_neighbour, CsrMatrix& A) const;
};

}  // namespace panto::hifi
