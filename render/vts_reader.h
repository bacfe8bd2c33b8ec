// Reader for the 2D structured blocks a hifi run writes (RUN/fields/*.vts, listed in
// fields.pvd): VTK XML StructuredGrid, ASCII DataArrays, one piece with a single k layer.
// Arrays are renamed to panto's unit-suffixed field names (the solver's conventions):
//   U → u_mps, v_mps (z dropped) · p → p_m2ps2 (kinematic pressure) · vorticity →
//   vorticity_1ps · Q → q_criterion_1ps2 · k → k_m2ps2 · omega → omega_1ps · nut → nu_t_m2ps;
//   others keep their name. "cellType" becomes the block's cell types: 0 hole, 1 field,
//   anything else fringe. Binary or appended data and 3D extents are rejected.
#pragma once

#include <filesystem>
#include <optional>

#include "render/field2d.h"

namespace panto::render {

/// Throws std::runtime_error naming the file and what was expected.
Block2D read_vts_block(const std::filesystem::path& path);

/// The last data set listed in a .pvd collection (path resolved against the .pvd's folder),
/// or nothing for an empty collection. Throws std::runtime_error if unreadable.
std::optional<std::filesystem::path> last_pvd_dataset(const std::filesystem::path& pvd_path);

}  // namespace panto::render
