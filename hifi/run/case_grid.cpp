#include "hifi/run/case_grid.h"

#include <algorithm>
#include <cstdio>

#include "core/error.h"

namespace panto::hifi {

CaseGrid build_case_grid(const HifiCase& c) {
  CaseGrid g;
  g.blocks = c.blocks;
  const bool overset = c.grid_type == GridType::kOverset;
  char line[256];
  double growth = 0;
  if (overset) g.block_component.assign(g.blocks.size(), 0);
  if (c.grid_type == GridType::kOGrid) g.blocks.clear();
  for (std::size_t k = 0; k < c.bodies.size() && c.grid_type != GridType::kBlocks; ++k) {
    const BodyGrid& b = c.bodies[k];
    OGridOptions opt;
    opt.name = overset ? b.name : "o_grid";
    opt.wall_patch = b.name;
    if (overset) opt.farfield_patch = "overset";
    const OGrid og = o_grid(b.polygon, b.cells_around, b.cells_radial, b.first_cell_height_m, b.outer_radius_m, opt);
    g.body_growth.push_back(og.growth_ratio_max);
    growth = std::max(growth, og.growth_ratio_max);
    g.blocks.push_back(og.block);
    if (overset) g.block_component.push_back(int(k) + 1);
  }
  for (const auto& b : g.blocks) {
    const BlockQuality qb = quality(b);
    g.quality.max_skew_deg = std::max(g.quality.max_skew_deg, qb.max_skew_deg);
    g.quality.max_aspect_ratio = std::max(g.quality.max_aspect_ratio, qb.max_aspect_ratio);
    growth = std::max(growth, qb.max_growth_ratio);
  }
  g.quality.max_growth_ratio = growth;
  g.reference_mesh = assemble_mesh(g.blocks);
  for (std::size_t k = 0; k < c.bodies.size() && c.grid_type != GridType::kBlocks; ++k) {
    const BodyGrid& b = c.bodies[k];
    std::snprintf(line, sizeof line,
                  "grid: O-grid %d x %d = %d cells around the %s '%s', first cell %.3g m, outer radius %.3g m, growth %.3f, "
                  "max skew %.1f deg",
                  b.cells_around, b.cells_radial, b.cells_around * b.cells_radial, to_string(b.shape).c_str(), b.name.c_str(),
                  b.first_cell_height_m, b.outer_radius_m, g.body_growth[k], g.quality.max_skew_deg);
    g.log_lines.push_back(line);
  }
  if (c.grid_type != GridType::kOGrid) {
    std::snprintf(line, sizeof line, "grid: %zu Cartesian blocks%s, %d cells in all, %zu patches, growth %.3f",
                  g.blocks.size() - (overset ? c.bodies.size() : 0), overset ? " under them" : "",
                  g.reference_mesh.n_cells, g.reference_mesh.patches.size(), growth);
    g.log_lines.push_back(line);
  }
  for (const auto& p : g.reference_mesh.patches) {
    if (!c.boundaries.count(p.name))
      throw InputError("boundary." + p.name, "(missing)", "patch '" + p.name + "' needs a boundary condition");
    if (c.boundaries.at(p.name).kind == FlowBoundary::Kind::kWall) g.walls.push_back(p.name);
  }
  return g;
}

}  // namespace panto::hifi
