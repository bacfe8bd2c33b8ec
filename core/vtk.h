// ParaView-readable output: XML StructuredGrid (.vts, ASCII) with cell data, XML ImageData
// (.vti, binary) with point data on a regular raster, and the .pvd collection that makes a
// time series of them.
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

/// Storage type of a .vti point array. Values are held as double in memory; float32 rounds
/// them, the integer types must hold them exactly (codes, indices).
enum class VtiType { float32, int8, uint8 };

struct VtiField {
  std::string name;
  std::vector<double> values;  ///< per point, i fastest: values[i + nx j]
  VtiType type = VtiType::float32;
};

/// A named array of float64 values (time, step, window) stored as the image's FieldData.
struct VtiMetadata {
  std::string name;
  std::vector<double> values;
};

/// A regular nx × ny raster of points x = origin + (i sx, j sy) in the x–y plane (z = 0).
struct VtiImage {
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d spacing_m = Eigen::Vector2d::Ones();
  int nx = 0, ny = 0;
  std::vector<VtiField> fields;  ///< point data
  std::vector<VtiMetadata> metadata;
  const VtiField* field(const std::string& name) const;
  const VtiMetadata* meta(const std::string& name) const;
};

/// Writes an XML ImageData file (VTK 1.0, little-endian, UInt64 block headers): the point
/// arrays as uncompressed raw binary in the appended section (4 bytes a float32 value, 1 an
/// int8/uint8 value, 8 a header per array), the metadata as ASCII FieldData (a FieldData array
/// named "TimeValue" is the time ParaView shows). Through a temporary file and a rename.
/// Throws InputError naming the field for a size that is not nx·ny, or an integer field value
/// the type cannot hold; nx, ny ≥ 1 and positive spacings are checked.
void write_vti(const std::filesystem::path& path, const Eigen::Vector2d& origin_m, const Eigen::Vector2d& spacing_m,
               int nx, int ny, const std::vector<VtiField>& point_fields, const std::vector<VtiMetadata>& metadata = {});
/// Reads a file as write_vti writes it (2D ImageData, raw appended point arrays of the three
/// types, ASCII field data). Anything else, a truncated file included, throws one InputError
/// line naming the path and what is wrong.
VtiImage read_vti(const std::filesystem::path& path);

/// fields.pvd listing (time, file, part) entries; paths relative to the .pvd.
void write_pvd(const std::filesystem::path& path,
               const std::vector<std::tuple<double, std::string, int>>& entries);

}  // namespace panto
