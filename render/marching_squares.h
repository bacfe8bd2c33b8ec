// Iso-lines of a node scalar on a structured block by marching squares (Lorensen & Cline's
// 2D analogue): each cell's corner signs pick the edges the line crosses, crossing points
// are linear interpolations along the edge. The two saddle cases are resolved with the
// cell-centre mean (asymptotic-decider-lite). Hole cells and cells with a non-finite corner
// are skipped. The result is a set of segments; lines do not need joining to be drawn.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "render/field2d.h"

namespace panto::render {

struct Segment2D {
  Eigen::Vector2d a_m, b_m;
};

/// Iso-line `level` of node values `values` (size ni·nj) on `block`.
std::vector<Segment2D> iso_lines(const Block2D& block, const std::vector<double>& values,
                                 double level);

/// Iso-lines of a named field over every block that has it; where blocks overlap each
/// contributes its own lines (they agree to the interpolation error).
std::vector<Segment2D> iso_lines(const Grid2D& grid, const std::string& field_name, double level);

}  // namespace panto::render
