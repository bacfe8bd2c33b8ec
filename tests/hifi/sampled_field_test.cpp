#include "hifi/run/sampled_field.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "core/error.h"
#include "core/vtk.h"
#include "hifi/linalg/csr_matrix.h"
#include "hifi/run/snapshot_io.h"
#include "test_grids.h"

namespace panto::hifi {
namespace {

namespace fs = std::filesystem;
using Vec = Eigen::Vector2d;

using testing::pose;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("panto_sampled_field_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A linear field a + b x + c y per component: the interpolation reproduces it exactly, and a
// stencil that mixed components would not.
struct Linear {
  double a, b, c;
  double operator()(const Vec& x) const { return a + b * x.x() + c * x.y(); }
};

std::vector<double> cell_field(const Mesh& mesh, const OversetAssembler& as, const std::vector<Linear>& per_component) {
  std::vector<double> phi(std::size_t(mesh.n_cells));
  for (int c = 0; c < mesh.n_cells; ++c)
    phi[std::size_t(c)] = per_component[std::size_t(as.component_of_cell(c))](mesh.C[std::size_t(c)]);
  return phi;
}

// The cell's quadrilateral as a polygon (edges count as inside).
Polygon cell_quad(const Mesh& mesh, int block, int i, int j) {
  const auto& B = mesh.blocks[std::size_t(block)];
  Polygon q;
  q.points = {B.node(i, j), B.node(i + 1, j), B.node(i + 1, j + 1), B.node(i, j + 1)};
  return q;
}

// A Cartesian background [-1, 1]² (64² cells) and a circle's O-grid (r 0.2 to 0.6, 96 × 24)
// moved to X_WG, as overset_test.cpp's scene.
struct CircleScene {
  CompositeMesh reference;
  Mesh mesh;
  StructuredBlock body_G;
  Eigen::Isometry2d X = Eigen::Isometry2d::Identity();
  explicit CircleScene(const Eigen::Isometry2d& X_WG) {
    const auto background =
        testing::uniform_block(-1, 1, -1, 1, 64, 64, {"farfield", "farfield", "farfield", "farfield"}, "background");
    body_G = testing::polar_block(Vec::Zero(), 0.2, 0.6, 96, 24);
    reference = composite_mesh({{background}, {body_G}});
    mesh = reference.mesh;
    move(X_WG);
  }
  void move(const Eigen::Isometry2d& X_WG) {
    move_component(reference.mesh, reference.block_component, 1, X_WG, mesh);
    X = X_WG;
  }
  Polygon wall() const { return transformed(testing::wall_polygon(body_G), X); }
  Polygon outer() const { return transformed(testing::wall_polygon(body_G, body_G.nj), X); }
  std::vector<std::vector<Polygon>> walls() const { return {{}, {wall()}}; }
};

const std::vector<OversetComponent> kTwoComponents = {{"background", 0}, {"body", 1}};

// The raster reaches past the background's x = 1 side (uncovered points) and its spacing is
// incommensurate with the cells', so no point lies on a cell edge.
const RasterSpec kCircleRaster{-0.937, 1.113, -0.951, 0.949, 97, 89};

TEST(SampledField, LinearFieldIsExactAndTheMaskMarksTheBody) {
  CircleScene s(pose(0.031, -0.017, 0.2));
  const OversetAssembler as(s.mesh, s.reference.block_component, kTwoComponents);
  const OversetAssembly a = as.assemble(s.mesh, s.walls());
  ASSERT_TRUE(a.orphans.empty());
  FieldSampler sampler(kCircleRaster, as);
  sampler.update(s.mesh, a, s.walls());
  const Linear f{1.5, -2.0, 0.75};
  const std::vector<double> phi = sampler.sample(cell_field(s.mesh, as, {f, f}));
  const Polygon wall = s.wall(), outer = s.outer();
  int n_body = 0, n_uncovered = 0, n_body_owned = 0;
  double max_err = 0;
  for (int j = 0; j < kCircleRaster.ny; ++j)
    for (int i = 0; i < kCircleRaster.nx; ++i) {
      const auto k = std::size_t(kCircleRaster.index(i, j));
      const Vec p = kCircleRaster.point_m(i, j);
      if (wall.contains(p)) {
        ++n_body;
        EXPECT_EQ(sampler.mask()[k], SampleMask::body) << p.transpose();
        EXPECT_EQ(phi[k], 0.0);
        EXPECT_EQ(sampler.owner()[k], -1);
      } else if (p.x() > 1) {  // past the background, far from the body grid (r < 0.6 about 0.031)
        ++n_uncovered;
        EXPECT_EQ(sampler.mask()[k], SampleMask::uncovered) << p.transpose();
        EXPECT_EQ(phi[k], 0.0);
      } else {
        ASSERT_EQ(sampler.mask()[k], SampleMask::flow) << p.transpose();
        // the body grid, whose cells are never holes here, owns everything inside its outer ring
        EXPECT_EQ(sampler.owner()[k], outer.contains(p) ? 1 : 0) << p.transpose();
        n_body_owned += sampler.owner()[k] == 1;
        max_err = std::max(max_err, std::abs(phi[k] - f(p)));
      }
    }
  // Bilinear and least-squares weights reproduce linear fields to round-off: |φ| ≤ 5 here.
  EXPECT_LT(max_err, 1e-13);
  EXPECT_GT(n_body, 100);
  EXPECT_GT(n_uncovered, 100);
  EXPECT_GT(n_body_owned, 500);
  EXPECT_EQ(sampler.stats().n_body, n_body);
  EXPECT_EQ(sampler.stats().n_uncovered, n_uncovered);
  EXPECT_EQ(sampler.stats().n_flow + n_body + n_uncovered, kCircleRaster.size());
}

TEST(SampledField, ASingleGridIsItsOwnComponent) {
  // an O-grid alone (outer side "farfield"): no holes, the body masked, outside it uncovered
  const StructuredBlock g = testing::polar_block(Vec(0.1, 0), 0.2, 0.6, 96, 24, "farfield");
  const Mesh mesh = assemble_mesh({g});
  const OversetAssembler as(mesh, {0}, {{"grid", 0}});
  const std::vector<std::vector<Polygon>> walls = {{testing::wall_polygon(g)}};
  const OversetAssembly a = as.assemble(mesh, walls);
  FieldSampler sampler(kCircleRaster, as);
  sampler.update(mesh, a, walls);
  const Linear f{-0.5, 0.25, 3.0};
  const std::vector<double> phi = sampler.sample(cell_field(mesh, as, {f}));
  const Polygon outer = testing::wall_polygon(g, g.nj), wall = testing::wall_polygon(g);
  for (int j = 0; j < kCircleRaster.ny; ++j)
    for (int i = 0; i < kCircleRaster.nx; ++i) {
      const auto k = std::size_t(kCircleRaster.index(i, j));
      const Vec p = kCircleRaster.point_m(i, j);
      const SampleMask expected = wall.contains(p)    ? SampleMask::body
                                  : outer.contains(p) ? SampleMask::flow
                                                      : SampleMask::uncovered;
      ASSERT_EQ(sampler.mask()[k], expected) << p.transpose();
      if (expected == SampleMask::flow) {
        EXPECT_NEAR(phi[k], f(p), 1e-13);
      }
    }
}

// The pan-head section of studies/panhead_450_cfd_only (the strip, priority 2, 85 mm above the
// support tube, priority 1, their O-grids overlapping, over the Cartesian background), both
// bodies moved off their reference poses.
struct PanHead {
  testing::CaseComposite cc = testing::overset_case_composite(fs::path(PANTO_SOURCE_DIR) /
                                                              "studies/panhead_450_cfd_only/case.toml");
  Mesh mesh = cc.reference;
  std::vector<Eigen::Isometry2d> X = std::vector<Eigen::Isometry2d>(cc.components.size(), Eigen::Isometry2d::Identity());
  void move(const std::vector<Eigen::Isometry2d>& X_WG) {
    X = X_WG;
    for (std::size_t k = 1; k < X.size(); ++k) move_component(cc.reference, cc.block_component, int(k), X[k], mesh);
  }
  std::vector<std::vector<Polygon>> walls() const {
    std::vector<std::vector<Polygon>> w(X.size());
    for (std::size_t k = 1; k < X.size(); ++k) w[k] = {transformed(cc.walls_G[k], X[k])};
    return w;
  }
};

const std::vector<Eigen::Isometry2d> kPanHeadPose = {Eigen::Isometry2d::Identity(), pose(0.0043, -0.0061, 0.07),
                                                     pose(-0.0027, 0.0035, -0.04)};

// The strip, the support and the gap between them, at about a quarter of the background's
// finest spacing (4 mm); the spacing is incommensurate with the cells'.
const RasterSpec kPanHeadRaster{-0.0813, 0.1207, -0.1587, 0.0693, 187, 211};

TEST(SampledField, CompositeEqualsEachGridsOwnFieldWhereItHasPriority) {
  PanHead ph;
  ASSERT_EQ(ph.cc.components.size(), 3u);
  ASSERT_EQ(ph.cc.components[1].name, "strip");
  ph.move(kPanHeadPose);
  const OversetAssembler as(ph.mesh, ph.cc.block_component, ph.cc.components);
  const OversetAssembly a = as.assemble(ph.mesh, ph.walls());
  ASSERT_TRUE(a.orphans.empty());
  FieldSampler sampler(kPanHeadRaster, as);
  sampler.update(ph.mesh, a, ph.walls());
  // a different linear field on each grid
  const std::vector<Linear> fields = {{1.0, 2.0, -3.0}, {-7.0, 0.5, 11.0}, {13.0, -5.0, 0.25}};
  const std::vector<double> phi = sampler.sample(cell_field(ph.mesh, as, fields));

  // Independently, by brute force: the components whose live cells contain each point, from
  // every cell's quadrilateral.
  const RasterSpec& r = kPanHeadRaster;
  std::vector<std::vector<char>> live_cover(ph.cc.components.size(), std::vector<char>(std::size_t(r.size()), 0));
  for (std::size_t b = 0; b < ph.mesh.blocks.size(); ++b) {
    const auto& B = ph.mesh.blocks[b];
    const int comp = ph.cc.block_component[b];
    for (int jc = 0; jc < B.nj; ++jc)
      for (int ic = 0; ic < B.ni; ++ic) {
        if (a.type[std::size_t(ph.mesh.cell_index(int(b), ic, jc))] == CellType::hole) continue;
        const Polygon q = cell_quad(ph.mesh, int(b), ic, jc);
        Eigen::AlignedBox2d box;
        for (const auto& x : q.points) box.extend(x);
        const int i0 = std::max(0, int(std::floor((box.min().x() - r.x0_m) / r.dx_m() - 0.5)));
        const int i1 = std::min(r.nx - 1, int(std::ceil((box.max().x() - r.x0_m) / r.dx_m() - 0.5)));
        const int j0 = std::max(0, int(std::floor((box.min().y() - r.y0_m) / r.dy_m() - 0.5)));
        const int j1 = std::min(r.ny - 1, int(std::ceil((box.max().y() - r.y0_m) / r.dy_m() - 0.5)));
        for (int j = j0; j <= j1; ++j)
          for (int i = i0; i <= i1; ++i)
            if (q.contains(r.point_m(i, j))) live_cover[std::size_t(comp)][std::size_t(r.index(i, j))] = 1;
      }
  }
  const std::vector<Polygon> walls = {transformed(ph.cc.walls_G[1], ph.X[1]), transformed(ph.cc.walls_G[2], ph.X[2])};
  std::vector<int> owned(3, 0);
  double max_err = 0;
  for (int j = 0; j < r.ny; ++j)
    for (int i = 0; i < r.nx; ++i) {
      const auto k = std::size_t(r.index(i, j));
      const Vec p = r.point_m(i, j);
      if (walls[0].contains(p) || walls[1].contains(p)) {
        ASSERT_EQ(sampler.mask()[k], SampleMask::body) << p.transpose();
        continue;
      }
      // the highest priority live cover: strip (2) over support (1) over background (0)
      int expected = -1;
      for (int comp : {1, 2, 0})
        if (expected < 0 && live_cover[std::size_t(comp)][k]) expected = comp;
      ASSERT_GE(expected, 0) << "the study's grids leave no gap: " << p.transpose();
      ASSERT_EQ(sampler.mask()[k], SampleMask::flow) << p.transpose();
      ASSERT_EQ(sampler.owner()[k], expected) << p.transpose();
      ++owned[std::size_t(expected)];
      // the owner's own field alone: exact for a linear field (|φ| ≤ 15 here)
      max_err = std::max(max_err, std::abs(phi[k] - fields[std::size_t(expected)](p)));
    }
  EXPECT_LT(max_err, 1e-12);
  // every grid owns part of the raster, the strip's grid part of the support's
  EXPECT_GT(owned[0], 1000);
  EXPECT_GT(owned[1], 1000);
  EXPECT_GT(owned[2], 1000);
  std::cout << "pan-head raster " << r.nx << " x " << r.ny << ": owned by background " << owned[0] << ", strip "
            << owned[1] << ", support " << owned[2] << "; " << sampler.stats().n_body << " in bodies; "
            << sampler.stats().n_least_squares << " least-squares stencils\n";
}

TEST(SampledField, WarmStartAndThreadsGiveTheColdSerialResult) {
  PanHead ph;
  ph.move(kPanHeadPose);
  const OversetAssembler as(ph.mesh, ph.cc.block_component, ph.cc.components);
  OversetAssembly a = as.assemble(ph.mesh, ph.walls());
  FieldSampler warm(kPanHeadRaster, as);
  warm.update(ph.mesh, a, ph.walls());
  // a step's motion: 0.1 mm and 0.002 rad
  std::vector<Eigen::Isometry2d> X = kPanHeadPose;
  X[1] = pose(0.0044, -0.0062, 0.072);
  X[2] = pose(-0.0026, 0.0035, -0.041);
  ph.move(X);
  a = as.assemble(ph.mesh, ph.walls(), &a);
  set_solver_threads(2);
  warm.update(ph.mesh, a, ph.walls());
  set_solver_threads(1);
  FieldSampler cold(kPanHeadRaster, as);
  cold.update(ph.mesh, a, ph.walls());
  EXPECT_EQ(warm.mask(), cold.mask());
  EXPECT_EQ(warm.owner(), cold.owner());
  // the same cells, hence the same stencils, bit for bit (no point lies on a cell edge)
  EXPECT_EQ(warm.stencil_offset(), cold.stencil_offset());
  EXPECT_EQ(warm.stencil_cell(), cold.stencil_cell());
  EXPECT_EQ(warm.stencil_weight(), cold.stencil_weight());
  EXPECT_LT(warm.stats().n_bucket_searches, cold.stats().n_bucket_searches) << "the warm start walks";
}

TEST(SampledField, RasterSpecIsValidated) {
  auto message = [](const RasterSpec& s) {
    try {
      s.validate("output.raster");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message({0, 1, 0, 1, 10, 10}), "(no error)");
  EXPECT_EQ(message({1, 0, 0, 1, 10, 10}), "output.raster.x_m = [1, 0]: expected finite x0 < x1");
  EXPECT_EQ(message({0, 1, 0, NAN, 10, 10}), "output.raster.y_m = [0, nan]: expected finite y0 < y1");
  EXPECT_EQ(message({0, 1, 0, 1, 0, 10}), "output.raster.points = [0, 10]: expected 1 to 65536 points along x and y");
  const RasterSpec s{-1, 3, 2, 4, 4, 2};
  EXPECT_EQ(s.point_m(0, 0), Vec(-0.5, 2.5));
  EXPECT_EQ(s.point_m(3, 1), Vec(2.5, 3.5));
}

// ---- frames

TEST(SampledFrame, WritesAndReadsAVti) {
  CircleScene s(pose(0.031, -0.017, 0.2));
  const OversetAssembler as(s.mesh, s.reference.block_component, kTwoComponents);
  const OversetAssembly a = as.assemble(s.mesh, s.walls());
  FieldSampler sampler(kCircleRaster, as);
  sampler.update(s.mesh, a, s.walls());
  // solid-body rotation u = (−Ω y, Ω x): the same gradient in every cell, so ω = 2Ω and
  // Q = Ω² at every flow point (derived_fields.h), to the round-off of Σ w = 1
  const double Omega = 3.0;
  const auto n = std::size_t(s.mesh.n_cells);
  std::vector<double> u(n), v(n), p(n);
  std::vector<Eigen::Matrix2d> G(n);
  for (std::size_t c = 0; c < n; ++c) {
    u[c] = -Omega * s.mesh.C[c].y();
    v[c] = Omega * s.mesh.C[c].x();
    p[c] = 0.5 * Omega * Omega * s.mesh.C[c].squaredNorm();
    G[c] << 0, -Omega, Omega, 0;
  }
  const SampledFrame f = sample_flow(sampler, 0.125, 40, u, v, p, G);
  ASSERT_EQ(f.fields.size(), 6u);
  for (std::size_t k = 0; k < f.mask.size(); ++k) {
    if (f.mask[k] != SampleMask::flow) continue;
    EXPECT_NEAR(f.field("vorticity_1ps")->values[k], 2 * Omega, 1e-13);
    EXPECT_NEAR(f.field("Q_1ps2")->values[k], Omega * Omega, 1e-13);
  }
  const fs::path dir = scratch("frame");
  write_sampled_frame(dir / "frame.vti", f);
  const SampledFrame g = read_sampled_frame(dir / "frame.vti");
  EXPECT_EQ(g.time_s, 0.125);
  EXPECT_EQ(g.step, 40);
  EXPECT_EQ(g.spec, f.spec);
  EXPECT_EQ(g.mask, f.mask);
  ASSERT_EQ(g.fields.size(), f.fields.size());
  for (std::size_t q = 0; q < f.fields.size(); ++q) {
    EXPECT_EQ(g.fields[q].name, f.fields[q].name);
    for (std::size_t k = 0; k < f.mask.size(); ++k)
      ASSERT_EQ(g.fields[q].values[k], double(float(f.fields[q].values[k]))) << f.fields[q].name << " " << k;
  }
  // 5 float32 fields, owner (int8) and mask (uint8) per point, an 8-byte header per array
  const auto points = std::uintmax_t(kCircleRaster.size());
  EXPECT_GE(fs::file_size(dir / "frame.vti"), points * 22 + 7 * 8);
  EXPECT_LT(fs::file_size(dir / "frame.vti"), points * 22 + 7 * 8 + 2000);
}

TEST(SampledFrame, ABadFileGivesOneLine) {
  const fs::path dir = scratch("bad");
  SampledFrame f;
  f.spec = {0, 1, 0, 1, 30, 20};
  f.mask.assign(600, SampleMask::flow);
  f.fields = {{"u_mps", std::vector<double>(600, 1.0)}};
  write_sampled_frame(dir / "ok.vti", f);
  std::ifstream in(dir / "ok.vti", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto error_of = [&](const std::string& content) {
    std::ofstream(dir / "bad.vti", std::ios::binary) << content;
    try {
      read_sampled_frame(dir / "bad.vti");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string truncated = error_of(bytes.substr(0, bytes.size() - 300));
  EXPECT_NE(truncated.find("bad.vti: truncated: point array 'mask'"), std::string::npos) << truncated;
  EXPECT_EQ(truncated.find('\n'), std::string::npos);
  EXPECT_NE(error_of("hello").find("bad.vti: not a VTK XML file"), std::string::npos);
  // a .vti that is not a sampled frame (no window), and a .vts
  write_vti(dir / "plain.vti", {0, 0}, {1, 1}, 2, 2, {{"u", {1, 2, 3, 4}}});
  std::ifstream plain(dir / "plain.vti", std::ios::binary);
  EXPECT_NE(error_of(std::string((std::istreambuf_iterator<char>(plain)), std::istreambuf_iterator<char>()))
                .find("bad.vti: expected FieldData TimeValue, step and window_m"),
            std::string::npos);
  panto::write_vts(dir / "grid.vts", 1, 1, {{0, 0}, {1, 0}, {0, 1}, {1, 1}}, {});
  std::ifstream vts(dir / "grid.vts", std::ios::binary);
  EXPECT_NE(error_of(std::string((std::istreambuf_iterator<char>(vts)), std::istreambuf_iterator<char>()))
                .find("bad.vti: expected a VTKFile of type \"ImageData\""),
            std::string::npos);
}

// The raster a POD of the pan-head study would use, against the study's own snapshot: the
// bodies and the near wake, x from 2 widths upstream to 6 downstream of the strip and y from
// below the support to above the strip, at 5 mm (the background's finest spacing is 4 mm).
TEST(SampledFrame, TheStudysRasterIsATenthOfItsCellSnapshot) {
  PanHead ph;
  const OversetAssembler as(ph.mesh, ph.cc.block_component, ph.cc.components);
  const OversetAssembly a = as.assemble(ph.mesh, ph.walls());
  // 180 × 110 background + 128 × 48 strip + 128 × 40 support grid cells
  ASSERT_EQ(ph.mesh.n_cells, 180 * 110 + 128 * 48 + 128 * 40);
  const fs::path dir = scratch("size");
  const auto n = std::size_t(ph.mesh.n_cells);
  std::vector<double> u(n, 125.0), v(n, 0.0), p(n, 0.0);
  std::vector<Eigen::Matrix2d> G(n, Eigen::Matrix2d::Zero());
  SnapshotWriter writer(dir / "snapshots", ph.mesh, ph.cc.block_component, ph.cc.components);
  writer.write(20, 1.6e-4, u, v, p, ph.mesh, &a, std::vector<ComponentPose>(3));
  const RasterSpec raster{-0.1, 0.3, -0.15, 0.05, 80, 40};
  FieldSampler sampler(raster, as);
  sampler.update(ph.mesh, a, ph.walls());
  write_sampled_frame(dir / "frame.vti", sample_flow(sampler, 1.6e-4, 20, u, v, p, G));
  const auto snapshot_bytes = fs::file_size(dir / "snapshots" / "snapshot_00000020.npy");
  const auto vti_bytes = fs::file_size(dir / "frame.vti");
  // the snapshot: 3 float64 per cell and the 128-byte .npy header
  EXPECT_EQ(snapshot_bytes, n * 3 * 8 + 128);
  EXPECT_LE(10 * vti_bytes, snapshot_bytes);
  std::cout << "pan-head study: " << n << " cells, snapshot " << snapshot_bytes << " bytes; raster " << raster.nx
            << " x " << raster.ny << " (u, v, p, vorticity, Q float32, owner, mask) " << vti_bytes << " bytes\n";
}

}  // namespace
}  // namespace panto::hifi
