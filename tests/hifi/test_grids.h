// Small grids built inline for the hifi tests (the grid generators have their own tests).
#pragma once

#include "hifi/structured_block.h"

namespace panto::hifi::testing {

/// Uniform Cartesian block [x0, x1] × [y0, y1] with ni × nj cells; patch names per side.
inline StructuredBlock uniform_block(double x0, double x1, double y0, double y1, int ni, int nj,
                                     std::array<std::string, 4> patches, const std::string& name = "box") {
  StructuredBlock b;
  b.name = name;
  b.ni = ni;
  b.nj = nj;
  b.side_patch = patches;
  b.nodes.resize(std::size_t((ni + 1) * (nj + 1)));
  for (int j = 0; j <= nj; ++j)
    for (int i = 0; i <= ni; ++i) b.node(i, j) = {x0 + (x1 - x0) * i / ni, y0 + (y1 - y0) * j / nj};
  return b;
}

}  // namespace panto::hifi::testing
