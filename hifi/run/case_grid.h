// The grid of a flow case: its structured blocks (Cartesian blocks, body O-grids, or body
// O-grids overset on a Cartesian background), assembled into one mesh at the reference pose,
// with the quality figures the summary reports.
#pragma once

#include <string>
#include <vector>

#include "hifi/grid/grid_gen.h"
#include "hifi/run/hifi_case.h"
#include "hifi/grid/mesh.h"
#include "hifi/grid/structured_block.h"

namespace panto::hifi {

struct CaseGrid {
  std::vector<StructuredBlock> blocks;
  /// Overset: the component of each block (0 the background, k + 1 the body grid of
  /// HifiCase::bodies[k]); empty for a single grid.
  std::vector<int> block_component;
  Mesh reference_mesh;               ///< at t = 0, every component at its reference pose
  BlockQuality quality;              ///< worst over the blocks (max_growth_ratio included)
  std::vector<double> body_growth;   ///< each body O-grid's largest radial growth ratio
  std::vector<std::string> walls;    ///< the wall patches, in mesh order
  std::vector<std::string> log_lines;  ///< what the grid's generation reports
};

/// Builds the case's grid. InputError for a patch without a boundary condition.
CaseGrid build_case_grid(const HifiCase& c);

}  // namespace panto::hifi
