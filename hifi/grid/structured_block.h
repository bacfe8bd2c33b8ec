// A structured curvilinear block of quadrilateral cells in the x–y plane: the unit from
// which hifi's grids are built (body-fitted O-grids, stretched Cartesian blocks).
//
// Nodes are stored i fastest: node(i, j) = nodes[i + (ni + 1) j], 0 ≤ i ≤ ni, 0 ≤ j ≤ nj;
// cell (i, j) has corners node(i, j), node(i+1, j), node(i+1, j+1), node(i, j+1), which are
// counter-clockwise (positive area) for a valid block. Sides: 0 = i-min, 1 = i-max,
// 2 = j-min, 3 = j-max. A side carries a boundary patch name ("wall", "inlet", "outlet",
// "slip", "farfield", ...) or is glued to another side (periodic_i for O-grids; sides of
// different blocks whose nodes coincide are connected by the mesh assembly).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace panto::hifi {

struct StructuredBlock {
  std::string name;
  int ni = 0, nj = 0;                      ///< cells in i and j
  std::vector<Eigen::Vector2d> nodes;      ///< (ni + 1)(nj + 1) node positions, m
  std::array<std::string, 4> side_patch;   ///< patch name per side; "" = connected
  bool periodic_i = false;                 ///< i-min glued to i-max (nodes i = 0 and i = ni coincide)

  const Eigen::Vector2d& node(int i, int j) const { return nodes[std::size_t(i + (ni + 1) * j)]; }
  Eigen::Vector2d& node(int i, int j) { return nodes[std::size_t(i + (ni + 1) * j)]; }
  int cells() const { return ni * nj; }
};

}  // namespace panto::hifi
