// ParaView-readable output: XML StructuredGrid (.vts, ASCII) with cell data, and the .pvd
// collection that makes a time series of them.
#pragma once

#include <filesystem>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Dense>

namespace panto {

struct VtsField {
  std::string name;
  int components = 1;          ///< 1 (scalar) or 3 (vector; 2D vectors get z = 0)
  std::vector<double> values;  ///< per cell, components interleaved
};

/// One structured block: (ni + 1)(nj + 1) nodes, i fastest, z = 0, cell fields.
void write_vts(const std::filesystem::path& path, int ni, int nj, const std::vector<Eigen::Vector2d>& nodes,
               const std::vector<VtsField>& cell_fields);

/// fields.pvd listing (time, file, part) entries; paths relative to the .pvd.
void write_pvd(const std::filesystem::path& path,
               const std::vector<std::tuple<double, std::string, int>>& entries);

}  // namespace panto
