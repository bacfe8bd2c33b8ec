// write_npy / read_npy against the NPY format, version 1.0 (NumPy Enhancement Proposal 1,
// numpy/lib/format.py): magic "\x93NUMPY", version bytes 1 0, a little-endian uint16 header
// length, an ASCII dict literal padded with spaces and ended by '\n' so that the data start
// at a multiple of 64 bytes, then the raw little-endian float64 values in C order.
#include "core/npy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"

namespace panto {
namespace {

namespace fs = std::filesystem;

fs::path temp(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "panto_npy_test";
  fs::create_directories(dir);
  return dir / name;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

TEST(Npy, HeaderFollowsTheFormatSpecification) {
  const fs::path p = temp("header.npy");
  write_npy(p, std::vector<double>(12, 1.0), 3, 4);
  const std::string b = bytes_of(p);
  ASSERT_GE(b.size(), 10u);
  EXPECT_EQ(b.substr(0, 6), "\x93NUMPY");
  EXPECT_EQ(b[6], '\x01');  // major version
  EXPECT_EQ(b[7], '\x00');  // minor version
  const std::size_t header_len = std::size_t(std::uint8_t(b[8])) | std::size_t(std::uint8_t(b[9])) << 8;
  EXPECT_EQ((10 + header_len) % 64, 0u);
  const std::string header = b.substr(10, header_len);
  const std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (3, 4), }";
  EXPECT_EQ(header.substr(0, dict.size()), dict);
  EXPECT_EQ(header.back(), '\n');
  EXPECT_EQ(header.find_first_not_of(' ', dict.size()), header_len - 1) << "padding is spaces";
  EXPECT_EQ(b.size(), 10 + header_len + 12 * sizeof(double));
  // 1.0 is 0x3FF0000000000000: little-endian, the bytes 00 00 00 00 00 00 F0 3F
  EXPECT_EQ(b.substr(10 + header_len, 8), std::string("\0\0\0\0\0\0\xF0\x3F", 8));
}

// Every bit pattern comes back: NaN, ±inf, −0, subnormals are stored, not interpreted.
TEST(Npy, RoundTripKeepsShapeOrderAndEveryBit) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> data = {0.1, -0.0, std::nan(""), inf, -inf, std::numeric_limits<double>::denorm_min(),
                                    1.0 / 3.0, -2.5e300};
  const fs::path p = temp("round_trip.npy");
  write_npy(p, data, 2, 4);
  std::vector<std::size_t> shape;
  const std::vector<double> r = read_npy(p, shape);
  EXPECT_EQ(shape, (std::vector<std::size_t>{2, 4}));
  ASSERT_EQ(r.size(), data.size());
  EXPECT_EQ(std::memcmp(r.data(), data.data(), data.size() * sizeof(double)), 0);
}

// A file as numpy.save writes it: np.save(f, np.arange(5.0)), a 1-D shape "(5,)".
TEST(Npy, ReadsAOneDimensionalArrayWrittenByNumpy) {
  std::string file = std::string("\x93NUMPY\x01\x00\x76\x00", 10) +
                     "{'descr': '<f8', 'fortran_order': False, 'shape': (5,), }";
  file.append(128 - 1 - file.size(), ' ');
  file.push_back('\n');
  for (int i = 0; i < 5; ++i) {
    const double v = i;
    file.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  const fs::path p = temp("numpy_arange.npy");
  write_bytes(p, file);
  std::vector<std::size_t> shape;
  const std::vector<double> r = read_npy(p, shape);
  EXPECT_EQ(shape, (std::vector<std::size_t>{5}));
  EXPECT_EQ(r, (std::vector<double>{0, 1, 2, 3, 4}));
}

TEST(Npy, HeaderPaddingHoldsForAnyShape) {
  // the dict's length changes with the digits of the shape; the data stay 64-byte aligned
  for (const auto& [rows, cols] : {std::pair<std::size_t, std::size_t>{1, 1}, {0, 7}, {123456, 0}, {99999, 1}}) {
    const fs::path p = temp("shape.npy");
    write_npy(p, std::vector<double>(rows * cols, 2.0), rows, cols);
    const std::string b = bytes_of(p);
    const std::size_t header_len = std::size_t(std::uint8_t(b[8])) | std::size_t(std::uint8_t(b[9])) << 8;
    EXPECT_EQ((10 + header_len) % 64, 0u) << rows << " x " << cols;
    std::vector<std::size_t> shape;
    EXPECT_EQ(read_npy(p, shape).size(), rows * cols);
    EXPECT_EQ(shape, (std::vector<std::size_t>{rows, cols}));
  }
}

TEST(Npy, RejectsWhatItCannotRead) {
  std::vector<std::size_t> shape;
  const fs::path not_npy = temp("not.npy");
  write_bytes(not_npy, "time_s,force_N\n0,1\n");
  EXPECT_THROW(read_npy(not_npy, shape), InputError);

  const auto with_header = [](const std::string& dict) {
    std::string f = std::string("\x93NUMPY\x01\x00\x76\x00", 10) + dict;  // 118 header bytes
    f.append(128 - 1 - f.size(), ' ');
    f.push_back('\n');
    return f;
  };
  const fs::path f4 = temp("float32.npy");
  write_bytes(f4, with_header("{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }") + std::string(8, '\0'));
  EXPECT_THROW(read_npy(f4, shape), InputError);
  const fs::path fortran = temp("fortran.npy");
  write_bytes(fortran, with_header("{'descr': '<f8', 'fortran_order': True, 'shape': (1,), }") + std::string(8, '\0'));
  EXPECT_THROW(read_npy(fortran, shape), InputError);
  const fs::path truncated = temp("truncated.npy");
  write_bytes(truncated, with_header("{'descr': '<f8', 'fortran_order': False, 'shape': (4,), }") + std::string(24, '\0'));
  EXPECT_THROW(read_npy(truncated, shape), InputError);
  EXPECT_THROW(read_npy(temp("no_such_file.npy"), shape), IoError);
  // a shape that does not match the data is a caller's bug
  EXPECT_THROW(write_npy(temp("mismatch.npy"), std::vector<double>(5), 2, 3), InternalError);
}

}  // namespace
}  // namespace panto
