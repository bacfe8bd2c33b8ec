#include "rom/npy_f32.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/npy.h"

namespace panto::rom {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "panto_npy_f32";
  fs::create_directories(dir);
  return dir / name;
}

// The values come back rounded to float, exactly; the header is numpy's (v1.0, 64-byte aligned).
TEST(NpyF32, RoundTripsToFloatPrecision) {
  Eigen::MatrixXd a(3, 2);
  a << 1.0, -2.5, 1.0 / 3.0, 1e-30, 12345.678, 0.1;
  const fs::path p = scratch("a.npy");
  write_npy_f32(p, a);
  EXPECT_EQ(fs::file_size(p), 128u + 6 * 4);  // a 60-character header pads to 128 bytes
  const Eigen::MatrixXd b = read_npy_f32(p);
  ASSERT_EQ(b.rows(), 3);
  ASSERT_EQ(b.cols(), 2);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(b(i), double(float(a(i))));
}

TEST(NpyF32, OneDimensionalArrayIsOneColumn) {
  const fs::path p = scratch("v.npy");
  {
    std::string header = "{'descr':'<f4','fortran_order':False,'shape':(3,),}";
    header.append(64 - 10 - header.size() - 1, ' ');  // 55 characters: one 64-byte block
    header.push_back('\n');
    std::ofstream o(p, std::ios::binary);
    o.write("\x93NUMPY\x01\x00", 8);
    o.put(char(header.size()));
    o.put(0);
    o << header;
    const float v[3] = {1.5f, 2.5f, -3.0f};
    o.write(reinterpret_cast<const char*>(v), sizeof v);
  }
  const Eigen::MatrixXd b = read_npy_f32(p);
  ASSERT_EQ(b.rows(), 3);
  ASSERT_EQ(b.cols(), 1);
  EXPECT_EQ(b(2), -3.0);
}

TEST(NpyF32, WrongOrTruncatedFilesAreOneInputErrorLine) {
  const fs::path p = scratch("t.npy");
  write_npy_f32(p, Eigen::MatrixXd::Ones(10, 10));
  fs::resize_file(p, fs::file_size(p) - 4);
  try {
    read_npy_f32(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
  const fs::path d = scratch("d.npy");
  write_npy(d, {1.0, 2.0}, 2, 1);  // float64
  EXPECT_THROW(read_npy_f32(d), InputError);
  const fs::path junk = scratch("junk.npy");
  std::ofstream(junk) << "not numpy";
  EXPECT_THROW(read_npy_f32(junk), InputError);
}

}  // namespace
}  // namespace panto::rom
