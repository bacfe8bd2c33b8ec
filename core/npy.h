// NumPy .npy files (format version 1.0): little-endian float64 arrays, C order, readable with
// numpy.load. Used for the POD snapshots.
#pragma once

#include <filesystem>
#include <vector>

namespace panto {

/// Writes a 2D array of shape (rows, cols) from row-major data (data.size() = rows·cols).
void write_npy(const std::filesystem::path& path, const std::vector<double>& data, std::size_t rows,
               std::size_t cols);
/// Reads a float64 C-order array; returns its data and shape.
std::vector<double> read_npy(const std::filesystem::path& path, std::vector<std::size_t>& shape);

}  // namespace panto
