// The cell–face adjacency of a mesh and a symmetric Gauss–Seidel solve of
//   a_P x_P + Σ_faces a_f x_other = b_P
// with the off-diagonal of each face seen from its owner's row (a_owner) and from its
// neighbour's row (a_neighbour), as assembled for the momentum and scalar equations
// (diagonally dominant: upwind convection, positive diffusion, the time term).
#pragma once

#include <limits>
#include <utility>
#include <vector>

#include "hifi/mesh.h"

namespace panto::hifi {

/// Per cell: (face, +1 when the cell owns it, −1 when it is the neighbour).
using CellFaces = std::vector<std::vector<std::pair<int, int>>>;
CellFaces cell_face_adjacency(const Mesh& mesh);

struct GaussSeidelControl {
  int max_sweeps = 50;
  double tolerance = 1e-8;  ///< stop when Σ a_P |Δx| ≤ tolerance · Σ |b|
  double drop = 1e-3;       ///< or when the sweep's change fell below drop × the first one's
  double floor = -std::numeric_limits<double>::infinity();  ///< x kept ≥ floor
  const std::vector<char>* fixed = nullptr;         ///< cells held at fixed_value
  const std::vector<double>* fixed_value = nullptr;
};

/// Forward and backward sweeps until a stopping test holds; returns the number of sweeps.
int symmetric_gauss_seidel(const Mesh& mesh, const CellFaces& adjacency, const std::vector<double>& a_P,
                           const std::vector<double>& a_owner, const std::vector<double>& a_neighbour,
                           const std::vector<double>& b, std::vector<double>& x, const GaussSeidelControl& control);

}  // namespace panto::hifi
