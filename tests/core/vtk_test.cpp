#include "core/vtk.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace panto {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("panto_vtk_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(Vti, RoundTripOfTypesAndMetadata) {
  const fs::path dir = scratch("round_trip");
  const int nx = 7, ny = 5;
  std::vector<double> a(nx * ny), b(nx * ny), c(nx * ny);
  for (int k = 0; k < nx * ny; ++k) {
    a[std::size_t(k)] = std::sin(0.3 * k) * 1e3;
    b[std::size_t(k)] = (k % 5) - 2;
    c[std::size_t(k)] = k % 3;
  }
  write_vti(dir / "x.vti", {-0.25, 1.5}, {0.1, 0.2}, nx, ny,
            {{"a", a}, {"b", b, VtiType::int8}, {"c", c, VtiType::uint8}},
            {{"TimeValue", {0.1}}, {"window_m", {-0.3, 0.4, 1.4, 2.4}}});
  const VtiImage img = read_vti(dir / "x.vti");
  EXPECT_EQ(img.nx, nx);
  EXPECT_EQ(img.ny, ny);
  EXPECT_EQ(img.origin_m, Eigen::Vector2d(-0.25, 1.5));
  EXPECT_EQ(img.spacing_m, Eigen::Vector2d(0.1, 0.2));
  ASSERT_EQ(img.fields.size(), 3u);
  for (int k = 0; k < nx * ny; ++k) {
    EXPECT_EQ(img.field("a")->values[std::size_t(k)], double(float(a[std::size_t(k)])));
    EXPECT_EQ(img.field("b")->values[std::size_t(k)], b[std::size_t(k)]);
    EXPECT_EQ(img.field("c")->values[std::size_t(k)], c[std::size_t(k)]);
  }
  EXPECT_EQ(img.field("b")->type, VtiType::int8);
  EXPECT_EQ(img.meta("TimeValue")->values, std::vector<double>{0.1});
  EXPECT_EQ(img.meta("window_m")->values, (std::vector<double>{-0.3, 0.4, 1.4, 2.4}));
  // raw binary: 4 + 1 + 1 bytes a point and an 8-byte header per array, besides the XML
  const auto size = fs::file_size(dir / "x.vti");
  EXPECT_GE(size, std::uintmax_t(nx * ny * 6 + 3 * 8));
  EXPECT_LT(size, std::uintmax_t(nx * ny * 6 + 3 * 8 + 1200));
}

TEST(Vti, BadInputAndBadFiles) {
  const fs::path dir = scratch("bad");
  auto write_error = [&](const std::vector<VtiField>& f) {
    try {
      write_vti(dir / "w.vti", {0, 0}, {1, 1}, 2, 2, f);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(write_error({{"u", {1, 2, 3}}}),
            "vti '" + (dir / "w.vti").string() + "' field 'u' = 3 values: expected one per point (4)");
  EXPECT_EQ(write_error({{"owner", {0, 1, 2, 200}, VtiType::int8}}),
            "vti '" + (dir / "w.vti").string() + "' field 'owner'[3] = 200: expected an integer that Int8 holds");
  EXPECT_EQ(write_error({{"a b", {0, 1, 2, 3}}}),
            "vti '" + (dir / "w.vti").string() + "' field name = \"a b\": expected a name of letters, digits, '_', '-', '.'");

  write_vti(dir / "ok.vti", {0, 0}, {1, 1}, 4, 3, {{"u", std::vector<double>(12, 2.0)}});
  const std::string ok = read_all(dir / "ok.vti");
  auto read_error = [&](const std::string& content) {
    std::ofstream(dir / "r.vti", std::ios::binary) << content;
    try {
      read_vti(dir / "r.vti");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string r = (dir / "r.vti").string();
  EXPECT_EQ(read_error(ok), "(no error)");
  // cut inside the data: 48 bytes of u at byte 8 after the '_'
  const auto data = ok.find('_', ok.find("<AppendedData")) + 1;
  EXPECT_EQ(read_error(ok.substr(0, data + 30)), r + ": truncated: point array 'u' needs 56 bytes at byte " +
                                                     std::to_string(data) + ", the file has " +
                                                     std::to_string(data + 30));
  EXPECT_EQ(read_error(ok.substr(0, 100)), r + ": truncated XML header");
  EXPECT_EQ(read_error("P6 1 1 255\n"), r + ": not a VTK XML file (no <VTKFile>)");
  std::string base64 = ok;
  base64.replace(base64.find("encoding=\"raw\""), 14, "encoding=\"base64\"");
  EXPECT_EQ(read_error(base64), r + ": expected <AppendedData encoding=\"raw\"> (the files write_vti writes)");
  std::string doubles = ok;
  doubles.replace(doubles.find("Float32"), 7, "Float64");
  EXPECT_EQ(read_error(doubles), r + ": point array 'u' of type \"Float64\": expected Float32, Int8 or UInt8");
}

}  // namespace
}  // namespace panto
