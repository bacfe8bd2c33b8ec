#include "render/marching_squares.h"

#include <cmath>

namespace panto::render {

std::vector<Segment2D> iso_lines(const Block2D& block, const std::vector<double>& values,
                                 double level) {
  std::vector<Segment2D> out;
  const int ni = block.ni, nj = block.nj;
  for (int cj = 0; cj < nj - 1; ++cj)
    for (int ci = 0; ci < ni - 1; ++ci) {
      if (block.type(ci, cj) == CellType::kHole) continue;
      // Corners counter-clockwise: 0 (i,j), 1 (i+1,j), 2 (i+1,j+1), 3 (i,j+1).
      const int n[4] = {block.node(ci, cj), block.node(ci + 1, cj), block.node(ci + 1, cj + 1),
                        block.node(ci, cj + 1)};
      double f[4];
      bool finite = true;
      int mask = 0;
      for (int k = 0; k < 4; ++k) {
        f[k] = values[n[k]] - level;
        finite = finite && std::isfinite(f[k]);
        if (f[k] > 0.0) mask |= 1 << k;
      }
      if (!finite || mask == 0 || mask == 15) continue;
      // Edge e joins corners e and (e+1)%4.
      auto point = [&](int e) {
        const int a = e, b = (e + 1) % 4;
        const double t = f[a] / (f[a] - f[b]);
        return Eigen::Vector2d(block.x_m[n[a]] + t * (block.x_m[n[b]] - block.x_m[n[a]]),
                               block.y_m[n[a]] + t * (block.y_m[n[b]] - block.y_m[n[a]]));
      };
      int crossed[4];
      int count = 0;
      for (int e = 0; e < 4; ++e)
        if (((mask >> e) & 1) != ((mask >> ((e + 1) % 4)) & 1)) crossed[count++] = e;
      if (count == 2) {
        out.push_back({point(crossed[0]), point(crossed[1])});
      } else if (count == 4) {
        // Saddle: mask 5 (corners 0, 2 above) or 10 (corners 1, 3 above).
        const double centre = 0.25 * (f[0] + f[1] + f[2] + f[3]);
        const bool above_joined = centre > 0.0;
        // If the corners above the level are joined through the centre, the lines cut off
        // the corners below it, and vice versa.
        if ((mask == 5) == above_joined) {
          out.push_back({point(0), point(1)});
          out.push_back({point(2), point(3)});
        } else {
          out.push_back({point(3), point(0)});
          out.push_back({point(1), point(2)});
        }
      }
    }
  return out;
}

std::vector<Segment2D> iso_lines(const Grid2D& grid, const std::string& field_name, double level) {
  std::vector<Segment2D> out;
  for (const Block2D& block : grid.blocks) {
    if (!block.has(field_name)) continue;
    auto seg = iso_lines(block, node_values(block, block.field(field_name)), level);
    out.insert(out.end(), seg.begin(), seg.end());
  }
  return out;
}

}  // namespace panto::render
