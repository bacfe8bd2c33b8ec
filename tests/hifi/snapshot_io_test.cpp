#include "hifi/run/snapshot_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/npy.h"
#include "test_grids.h"

namespace panto::hifi {
namespace {

namespace fs = std::filesystem;
using Vec = Eigen::Vector2d;

using testing::pose;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("panto_snapshot_io_" + name);
  fs::remove_all(dir);
  return dir;
}

// Two background blocks side by side and a circle's O-grid over them (three blocks, two
// components), the body moving between snapshots.
struct Scene {
  CompositeMesh reference;
  Mesh mesh;
  Polygon wall_G;
  Scene() {
    const auto left = testing::uniform_block(-1, 0, -1, 1, 24, 48, {"farfield", "", "farfield", "farfield"}, "left");
    const auto right = testing::uniform_block(0, 1, -1, 1, 24, 48, {"", "farfield", "farfield", "farfield"}, "right");
    const auto body = testing::polar_block(Vec::Zero(), 0.2, 0.5, 64, 16);
    reference = composite_mesh({{left, right}, {body}});
    mesh = reference.mesh;
    wall_G = testing::wall_polygon(body);
  }
  void move(const Eigen::Isometry2d& X) { move_component(reference.mesh, reference.block_component, 1, X, mesh); }
};

const std::vector<OversetComponent> kComponents = {{"background", 0}, {"body", 1}};

// u, v, p differing from cell to cell and snapshot to snapshot
void flow_of(const Mesh& m, double t, std::vector<double>& u, std::vector<double>& v, std::vector<double>& p) {
  const auto n = std::size_t(m.n_cells);
  u.resize(n);
  v.resize(n);
  p.resize(n);
  for (std::size_t c = 0; c < n; ++c) {
    u[c] = std::sin(3 * m.C[c].x() + t);
    v[c] = std::cos(2 * m.C[c].y() - t);
    p[c] = double(c) * 1e-3 + t;
  }
}

TEST(SnapshotIo, RoundTripOfCellsGeometryPosesAndValues) {
  Scene s;
  const OversetAssembler as(s.mesh, s.reference.block_component, kComponents);
  const fs::path dir = scratch("round_trip");
  SnapshotWriter w(dir, s.mesh, s.reference.block_component, kComponents);

  const std::vector<Eigen::Isometry2d> X = {pose(0.05, -0.03, 0.1), pose(0.05, -0.03, 0.1), pose(0.08, 0.01, -0.2)};
  std::vector<OversetAssembly> assemblies;
  std::vector<std::vector<Vec>> centres;
  std::vector<std::vector<double>> us, vs, ps;
  OversetAssembly a;
  for (std::size_t k = 0; k < X.size(); ++k) {
    s.move(X[k]);
    a = as.assemble(s.mesh, {{}, {transformed(s.wall_G, X[k])}}, k ? &a : nullptr);
    std::vector<double> u, v, p;
    flow_of(s.mesh, 0.1 * double(k), u, v, p);
    w.write(long(10 * k), 0.1 * double(k), u, v, p, s.mesh, &a, {ComponentPose{}, ComponentPose::of(X[k])});
    assemblies.push_back(a);
    centres.push_back(s.mesh.C);
    us.push_back(u);
    vs.push_back(v);
    ps.push_back(p);
  }

  const SnapshotIndex idx = read_snapshot_index(dir);
  ASSERT_EQ(idx.n_cells, s.mesh.n_cells);
  ASSERT_EQ(idx.blocks.size(), 3u);
  for (std::size_t b = 0; b < 3; ++b) {
    EXPECT_EQ(idx.blocks[b].name, s.mesh.blocks[b].name);
    EXPECT_EQ(idx.blocks[b].first_cell, s.mesh.block_offset[b]);
    EXPECT_EQ(idx.blocks[b].ni, s.mesh.blocks[b].ni);
    EXPECT_EQ(idx.blocks[b].nj, s.mesh.blocks[b].nj);
    EXPECT_EQ(idx.blocks[b].component, s.reference.block_component[b]);
  }
  ASSERT_EQ(idx.components.size(), 2u);
  EXPECT_EQ(idx.components[1].name, "body");
  EXPECT_EQ(idx.components[1].priority, 1);
  EXPECT_EQ(idx.area_m2, s.mesh.V);
  for (int c = 0; c < s.mesh.n_cells; ++c) EXPECT_EQ(idx.component[std::size_t(c)], as.component_of_cell(c));
  // the second snapshot has the first one's pose: one geometry file for both
  ASSERT_EQ(idx.geometries.size(), 2u);
  ASSERT_EQ(idx.snapshots.size(), 3u);
  EXPECT_EQ(idx.snapshots[0].geometry, 0);
  EXPECT_EQ(idx.snapshots[1].geometry, 0);
  EXPECT_EQ(idx.snapshots[2].geometry, 1);
  EXPECT_FALSE(fs::exists(dir / "geometry_00000010.npy"));
  for (std::size_t k = 0; k < X.size(); ++k) {
    const SnapshotEntry& e = idx.snapshots[k];
    EXPECT_EQ(e.step, long(10 * k));
    EXPECT_EQ(e.time_s, 0.1 * double(k));
    const SnapshotGeometry& g = idx.geometries[std::size_t(e.geometry)];
    EXPECT_EQ(g.centre_m, centres[k]);
    EXPECT_EQ(g.type, assemblies[k].type);
    ASSERT_EQ(e.poses.size(), 2u);
    EXPECT_EQ(e.poses[0].translation_m, Vec::Zero());
    EXPECT_EQ(e.poses[1].translation_m, X[k].translation());
    EXPECT_EQ(e.poses[1].angle_rad, ComponentPose::of(X[k]).angle_rad);
    // the pose maps the generated grid onto the stored centres (move_component's X_WG)
    const int c = s.mesh.block_offset[2] + 17;
    EXPECT_LT((e.poses[1].X_WG() * s.reference.mesh.C[std::size_t(c)] - g.centre_m[std::size_t(c)]).norm(), 1e-15);
    const SnapshotFields f = read_snapshot(idx, k);
    EXPECT_EQ(f.u_mps, us[k]);
    EXPECT_EQ(f.v_mps, vs[k]);
    EXPECT_EQ(f.p_m2ps2, ps[k]);
  }
  // numpy reads the same rows: (cells, 3)
  std::vector<std::size_t> shape;
  read_npy(dir / "snapshot_00000020.npy", shape);
  EXPECT_EQ(shape, (std::vector<std::size_t>{std::size_t(s.mesh.n_cells), 3}));
}

TEST(SnapshotIo, AContinuedRunKeepsTheEarlierEntries) {
  Scene s;
  const fs::path dir = scratch("continued");
  std::vector<double> u, v, p;
  flow_of(s.mesh, 0, u, v, p);
  Json earlier;
  {
    SnapshotWriter w(dir, s.mesh, s.reference.block_component, kComponents);
    w.write(5, 0.5, u, v, p, s.mesh, nullptr, std::vector<ComponentPose>(2));
    earlier = w.entries();
  }
  SnapshotWriter w(dir, s.mesh, s.reference.block_component, kComponents, earlier);
  w.write(10, 1.0, u, v, p, s.mesh, nullptr, std::vector<ComponentPose>(2));
  const SnapshotIndex idx = read_snapshot_index(dir);
  ASSERT_EQ(idx.snapshots.size(), 2u);
  EXPECT_EQ(idx.snapshots[0].step, 5);
  EXPECT_EQ(idx.snapshots[1].step, 10);
  // without an assembly every cell is field
  for (const auto t : idx.geometries.back().type) ASSERT_EQ(t, CellType::field);
}

TEST(SnapshotIo, BadFilesAreNamed) {
  Scene s;
  const fs::path dir = scratch("bad");
  std::vector<double> u, v, p;
  flow_of(s.mesh, 0, u, v, p);
  SnapshotWriter w(dir, s.mesh, s.reference.block_component, kComponents);
  w.write(5, 0.5, u, v, p, s.mesh, nullptr, std::vector<ComponentPose>(2));
  auto error_of = [&]() {
    try {
      const SnapshotIndex idx = read_snapshot_index(dir);
      read_snapshot(idx, 0);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error_of(), "(no error)");
  // a truncated snapshot
  const fs::path snap = dir / "snapshot_00000005.npy";
  fs::resize_file(snap, fs::file_size(snap) - 8);
  EXPECT_EQ(error_of(), snap.string() + ": truncated data");
  // a geometry file of another mesh
  write_npy(dir / "geometry_00000005.npy", std::vector<double>(30, 1.0), 10, 3);
  EXPECT_EQ(error_of(), (dir / "geometry_00000005.npy").string() + " shape = (10, 3): expected (" +
                            std::to_string(s.mesh.n_cells) + ", 3)");
  // the index of the first format, which had no geometry
  write_json_atomic(dir / "index.json", Json{{"columns", {"u_mps", "v_mps", "p_m2ps2"}}, {"snapshots", Json::array()}});
  EXPECT_EQ(error_of(), (dir / "index.json").string() +
                            ": format = (missing): expected 2 (an index without cell geometry cannot be read)");
  // wrong pose count
  EXPECT_THROW(w.write(6, 0.6, u, v, p, s.mesh, nullptr, std::vector<ComponentPose>(1)), InputError);
}

}  // namespace
}  // namespace panto::hifi
