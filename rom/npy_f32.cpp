#include "rom/npy_f32.h"

#include <bit>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"

namespace panto::rom {

static_assert(std::endian::native == std::endian::little, "the .npy I/O writes the host's bytes as little-endian");

void write_npy_f32(const std::filesystem::path& path, const Eigen::MatrixXd& values) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(values.rows()) + ", " +
                       std::to_string(values.cols()) + "), }";
  // magic (6) + version (2) + header length (2) + header + '\n', padded to 64 bytes
  const std::size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header.push_back('\n');
  std::vector<float> data(std::size_t(values.size()));
  for (Eigen::Index r = 0; r < values.rows(); ++r)
    for (Eigen::Index c = 0; c < values.cols(); ++c) data[std::size_t(r * values.cols() + c)] = float(values(r, c));
  std::ofstream out(path, std::ios::binary);
  if (!out) throw IoError("cannot write '" + path.string() + "'");
  out.write("\x93NUMPY\x01\x00", 8);
  const auto len = std::uint16_t(header.size());
  out.put(char(len & 0xff));
  out.put(char(len >> 8));
  out << header;
  out.write(reinterpret_cast<const char*>(data.data()), std::streamsize(data.size() * sizeof(float)));
  if (!out) throw IoError("error while writing '" + path.string() + "'");
}

Eigen::MatrixXd read_npy_f32(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open '" + path.string() + "'");
  const std::string where = path.string() + ": ";
  char magic[8];
  if (!in.read(magic, 8) || std::string(magic, 6) != "\x93NUMPY") throw InputError(where + "not a .npy file");
  if (magic[6] != 1) throw InputError(where + ".npy format version " + std::to_string(int(magic[6])) + ": expected 1");
  const int lo = in.get(), hi = in.get();
  if (!in) throw InputError(where + "truncated .npy header");
  std::string header(std::size_t(lo | (hi << 8)), ' ');
  if (!in.read(header.data(), std::streamsize(header.size()))) throw InputError(where + "truncated .npy header");
  // A Python dict literal: numpy writes "'descr': '<f4'", other writers may drop the spaces.
  auto value_of = [&](const std::string& key) -> std::string {
    const auto at = header.find("'" + key + "'");
    if (at == std::string::npos) return "";
    auto v = header.find(':', at);
    if (v == std::string::npos) return "";
    v = header.find_first_not_of(' ', v + 1);
    return v == std::string::npos ? "" : header.substr(v);
  };
  if (value_of("descr").rfind("'<f4'", 0) != 0) throw InputError(where + "dtype: expected float32 ('<f4')");
  if (value_of("fortran_order").rfind("False", 0) != 0) throw InputError(where + "expected C order");
  // 'shape': (rows,) or (rows, cols)
  const std::string shape = value_of("shape");
  const auto close = shape.find(')');
  std::vector<Eigen::Index> dims;
  bool ok = !shape.empty() && shape[0] == '(' && close != std::string::npos;
  if (ok) {
    std::stringstream list(shape.substr(1, close - 1));
    std::string token;
    while (ok && std::getline(list, token, ','))
      if (token.find_first_not_of(' ') != std::string::npos) {
        ok = token.find_first_not_of(" 0123456789") == std::string::npos;
        if (ok) dims.push_back(Eigen::Index(std::stoll(token)));
      }
  }
  if (!ok || dims.empty() || dims.size() > 2) throw InputError(where + "shape: expected 1 or 2 dimensions");
  const Eigen::Index rows = dims[0], cols = dims.size() == 2 ? dims[1] : 1;
  std::vector<float> data(std::size_t(rows * cols));
  if (!in.read(reinterpret_cast<char*>(data.data()), std::streamsize(data.size() * sizeof(float))))
    throw InputError(where + "truncated: the shape (" + std::to_string(rows) + ", " + std::to_string(cols) + ") needs " +
                     std::to_string(data.size() * sizeof(float)) + " bytes of data");
  Eigen::MatrixXd values(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r)
    for (Eigen::Index c = 0; c < cols; ++c) values(r, c) = data[std::size_t(r * cols + c)];
  return values;
}

}  // namespace panto::rom
