#include "render/vts_reader.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/vtk.h"

namespace panto::render {
namespace {

namespace fs = std::filesystem;

// Round trip through core's writer: nodes, cell fields, U split into u/v, renamed fields,
// cell types, and the last entry of a .pvd.
TEST(VtsReader, ReadsWhatTheHifiWriterWrites) {
  const fs::path dir = fs::temp_directory_path() / "panto_render_vts";
  fs::create_directories(dir);
  const int ni = 3, nj = 2;  // cells
  std::vector<Eigen::Vector2d> nodes;
  for (int j = 0; j <= nj; ++j)
    for (int i = 0; i <= ni; ++i) nodes.emplace_back(0.5 * i, 0.25 * j + 0.1 * i);
  std::vector<double> U, p, type;
  for (int c = 0; c < ni * nj; ++c) {
    U.push_back(c);
    U.push_back(-c);
    p.push_back(10.0 + c);
    type.push_back(c == 4 ? 0.0 : c == 5 ? -1.0 : 1.0);
  }
  write_vts(dir / "fields_000001.vts", ni, nj, nodes, {{"U", 2, U}, {"p", 1, p}, {"cellType", 1, type}});
  write_pvd(dir / "fields.pvd", {{0.0, "a.vts", 0}, {0.1, "fields_000001.vts", 0}});

  const Block2D b = read_vts_block(dir / "fields_000001.vts");
  EXPECT_EQ(b.ni, ni + 1);
  EXPECT_EQ(b.nj, nj + 1);
  EXPECT_DOUBLE_EQ(b.x_m[b.node(2, 1)], 1.0);
  EXPECT_DOUBLE_EQ(b.y_m[b.node(2, 1)], 0.45);
  EXPECT_EQ(b.field("u_mps").location, FieldLocation::kCell);
  EXPECT_DOUBLE_EQ(b.field("u_mps").values[3], 3.0);
  EXPECT_DOUBLE_EQ(b.field("v_mps").values[3], -3.0);
  EXPECT_DOUBLE_EQ(b.field("p_m2ps2").values[2], 12.0);
  EXPECT_EQ(b.type(0, 0), CellType::kField);
  EXPECT_EQ(b.type(1, 1), CellType::kHole);
  EXPECT_EQ(b.type(2, 1), CellType::kFringe);
  EXPECT_EQ(last_pvd_dataset(dir / "fields.pvd"), dir / "fields_000001.vts");
  fs::remove_all(dir);
}

TEST(VtsReader, RejectsWhatItCannotRead) {
  const fs::path dir = fs::temp_directory_path() / "panto_render_vts_bad";
  fs::create_directories(dir);
  std::ofstream(dir / "binary.vts")
      << "<VTKFile type=\"StructuredGrid\"><StructuredGrid WholeExtent=\"0 1 0 1 0 0\"><Piece>"
         "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"binary\">AAAA</DataArray></Points>"
         "</Piece></StructuredGrid></VTKFile>";
  try {
    read_vts_block(dir / "binary.vts");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("only ascii"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "volume.vts") << "<VTKFile type=\"StructuredGrid\"><StructuredGrid WholeExtent=\"0 1 0 1 0 1\">";
  EXPECT_THROW(read_vts_block(dir / "volume.vts"), std::runtime_error);
  EXPECT_THROW(read_vts_block(dir / "missing.vts"), std::runtime_error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace panto::render
