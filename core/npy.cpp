#include "core/npy.h"

#include <cstdint>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace panto {

void write_npy(const std::filesystem::path& path, const std::vector<double>& data, std::size_t rows,
               std::size_t cols) {
  PANTO_CHECK(data.size() == rows * cols, "npy shape does not match the data");
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + std::to_string(rows) + ", " +
                       std::to_string(cols) + "), }";
  // magic (6) + version (2) + header length (2) + header, padded with spaces to 64 bytes, '\n'
  const std::size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header.push_back('\n');
  std::ofstream out(path, std::ios::binary);
  if (!out) throw IoError("cannot write '" + path.string() + "'");
  out.write("\x93NUMPY\x01\x00", 8);
  const std::uint16_t len = std::uint16_t(header.size());
  out.put(char(len & 0xff));
  out.put(char(len >> 8));
  out << header;
  out.write(reinterpret_cast<const char*>(data.data()), std::streamsize(data.size() * sizeof(double)));
  if (!out) throw IoError("error while writing '" + path.string() + "'");
}

std::vector<double> read_npy(const std::filesystem::path& path, std::vector<std::size_t>& shape) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open '" + path.string() + "'");
  char magic[8];
  in.read(magic, 8);
  if (std::string(magic, 6) != "\x93NUMPY") throw InputError(path.string() + ": not a .npy file");
  const int lo = in.get(), hi = in.get();
  std::string header(std::size_t(lo | (hi << 8)), ' ');
  in.read(header.data(), std::streamsize(header.size()));
  if (header.find("'<f8'") == std::string::npos || header.find("'fortran_order': False") == std::string::npos)
    throw InputError(path.string() + ": expected a float64 C-order array");
  shape.clear();
  const auto a = header.find('('), b = header.find(')');
  std::stringstream dims(header.substr(a + 1, b - a - 1));
  std::string tok;
  std::size_t count = 1;
  while (std::getline(dims, tok, ','))
    if (tok.find_first_not_of(' ') != std::string::npos) {
      shape.push_back(std::stoul(tok));
      count *= shape.back();
    }
  std::vector<double> data(count);
  in.read(reinterpret_cast<char*>(data.data()), std::streamsize(count * sizeof(double)));
  if (!in) throw InputError(path.string() + ": truncated data");
  return data;
}

}  // namespace panto
