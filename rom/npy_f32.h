// NumPy .npy files (format 1.0) of little-endian float32, C order: the model file's POD
// arrays, half the size of core/npy.h's float64 (single precision is ample for modes that are
// reconstructed to plotting accuracy). Readable with numpy.load.
#pragma once

#include <filesystem>
#include <vector>

#include <Eigen/Dense>

namespace panto::rom {

/// Writes a (rows, cols) array; each value rounded to the nearest float.
void write_npy_f32(const std::filesystem::path& path, const Eigen::MatrixXd& values);
/// Reads a float32 C-order array of 1 or 2 dimensions (a 1-D array is one column). Throws
/// InputError, one line naming the file, for another magic, version, dtype, order, rank, a
/// header it cannot parse or fewer bytes than the shape needs.
Eigen::MatrixXd read_npy_f32(const std::filesystem::path& path);

}  // namespace panto::rom
