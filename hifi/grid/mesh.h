// The face-based finite-volume mesh that hifi's solvers work on, assembled from structured
// blocks (structured_block.h). Cells are the blocks' quadrilaterals, numbered block by block,
// i fastest; internal faces join an owner and a neighbour (owner < neighbour within a block
// seam); boundary faces belong to named patches. Sides of blocks that carry the same
// "periodic" patch name on opposite sides (i-min/i-max or j-min/j-max of one block) are
// glued by index; a block's `periodic_i` glues its i sides; sides with an empty patch name are
// glued to the coincident side of another block (matched by face centre).
//
// 2D, per unit depth: "areas" of faces are lengths (m), "volumes" of cells are areas (m²).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "hifi/grid/structured_block.h"

namespace panto::hifi {

struct Patch {
  std::string name;
  std::vector<int> cell;              ///< owner cell of each face
  std::vector<Eigen::Vector2d> Sf;    ///< outward area vector (length × unit normal), m
  std::vector<Eigen::Vector2d> Cf;    ///< face centre, m
  std::size_t size() const { return cell.size(); }
};

struct Mesh {
  int n_cells = 0;
  std::vector<Eigen::Vector2d> C;  ///< cell centroids, m
  std::vector<double> V;           ///< cell areas, m²
  // internal faces
  std::vector<int> owner, neighbour;
  std::vector<Eigen::Vector2d> Sf;  ///< area vector pointing from owner to neighbour, m
  std::vector<Eigen::Vector2d> Cf;  ///< face centre, m
  std::vector<Eigen::Vector2d> d;   ///< owner centroid → neighbour centroid (periodic-aware), m
  std::vector<double> w;            ///< owner weight of linear interpolation, φ_f = w φ_P + (1 − w) φ_N
  std::vector<Patch> patches;
  // structure kept for output and donor search
  std::vector<int> block_offset;    ///< first cell of each block
  std::vector<StructuredBlock> blocks;

  int n_faces() const { return int(owner.size()); }
  int cell_index(int block, int i, int j) const {
    return block_offset[std::size_t(block)] + i + blocks[std::size_t(block)].ni * j;
  }
  const Patch* patch(const std::string& name) const;
  /// Σ over cells of V: the domain area.
  double total_volume() const;
};

/// Assembles the mesh. Throws std::invalid_argument naming the block and cell for a cell of
/// non-positive area, and naming the block and side for a "" side with no matching side.
Mesh assemble_mesh(const std::vector<StructuredBlock>& blocks);

}  // namespace panto::hifi
