#include "hifi/run/snapshot_io.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/npy.h"

namespace panto::hifi {

namespace {

namespace fs = std::filesystem;

// Version of index.json's layout: 2 adds the blocks, components, cells.npy, geometry files and
// poses to version 1's columns and snapshot list (which is unchanged).
constexpr int kSnapshotFormat = 2;

std::string step_name(long step) {
  char b[32];
  std::snprintf(b, sizeof b, "%08ld", step);
  return b;
}

// The array of `path`, checked to have shape (rows, cols).
std::vector<double> read_table(const fs::path& path, std::size_t rows, std::size_t cols) {
  std::vector<std::size_t> shape;
  std::vector<double> data = read_npy(path, shape);
  if (shape.size() != 2 || shape[0] != rows || shape[1] != cols) {
    std::string got;
    for (std::size_t s : shape) got += (got.empty() ? "" : ", ") + std::to_string(s);
    throw InputError(path.string() + " shape", "(" + got + ")",
                     "expected (" + std::to_string(rows) + ", " + std::to_string(cols) + ")");
  }
  return data;
}

}  // namespace

ComponentPose ComponentPose::of(const Eigen::Isometry2d& X_WG) {
  return {X_WG.translation(), std::atan2(X_WG.linear()(1, 0), X_WG.linear()(0, 0))};
}

Eigen::Isometry2d ComponentPose::X_WG() const {
  Eigen::Isometry2d X = Eigen::Isometry2d::Identity();
  X.linear() = Eigen::Rotation2Dd(angle_rad).toRotationMatrix();
  X.translation() = translation_m;
  return X;
}

SnapshotWriter::SnapshotWriter(fs::path dir, const Mesh& mesh, std::vector<int> block_component,
                               std::vector<OversetComponent> components, Json earlier)
    : dir_(std::move(dir)), n_cells_(mesh.n_cells), components_(std::move(components)), entries_(std::move(earlier)) {
  if (block_component.size() != mesh.blocks.size())
    throw InputError("snapshot block_component", std::to_string(block_component.size()) + " entries",
                     "expected one per mesh block (" + std::to_string(mesh.blocks.size()) + ")");
  const int nc = int(components_.size());
  for (std::size_t b = 0; b < mesh.blocks.size(); ++b) {
    if (block_component[b] < 0 || block_component[b] >= nc)
      throw InputError("snapshot block_component[" + std::to_string(b) + "]", std::to_string(block_component[b]),
                       "expected a component index in [0, " + std::to_string(nc) + ")");
    blocks_.push_back({mesh.blocks[b].name, block_component[b], mesh.block_offset[b], mesh.blocks[b].ni, mesh.blocks[b].nj});
  }
  if (!entries_.is_array()) throw InputError("snapshot entries", entries_.dump(), "expected a JSON array");
  const auto n = std::size_t(n_cells_);
  std::vector<double> cells(2 * n);
  for (const auto& b : blocks_)
    for (int c = b.first_cell; c < b.first_cell + b.ni * b.nj; ++c) {
      cells[2 * std::size_t(c)] = mesh.V[std::size_t(c)];
      cells[2 * std::size_t(c) + 1] = b.component;
    }
  write_npy(dir_ / "cells.npy", cells, n, 2);
  // A continued run picks up the last geometry written before it when that file is there, so
  // that it writes the geometries an uninterrupted run would have.
  if (!entries_.empty() && entries_.back().contains("geometry")) {
    const std::string last = entries_.back().at("geometry").get<std::string>();
    std::vector<std::size_t> shape;
    if (fs::exists(dir_ / last)) {
      const std::vector<double> g = read_npy(dir_ / last, shape);
      if (shape.size() == 2 && shape[0] == n && shape[1] == 3) {
        geometry_file_ = last;
        geometry_centre_.resize(n);
        geometry_type_.resize(n);
        for (std::size_t c = 0; c < n; ++c) {
          geometry_centre_[c] = {g[3 * c], g[3 * c + 1]};
          geometry_type_[c] = CellType(int(g[3 * c + 2]));
        }
      }
    }
  }
  write_index();
}

void SnapshotWriter::write(long step, double time_s, const std::vector<double>& u, const std::vector<double>& v,
                           const std::vector<double>& p, const Mesh& mesh, const OversetAssembly* assembly,
                           const std::vector<ComponentPose>& poses) {
  const auto n = std::size_t(n_cells_);
  PANTO_CHECK(u.size() == n && v.size() == n && p.size() == n && mesh.C.size() == n, "snapshot of another mesh");
  PANTO_CHECK(!assembly || assembly->type.size() == n, "cell types of another mesh");
  if (poses.size() != components_.size())
    throw InputError("snapshot poses", std::to_string(poses.size()),
                     "expected one per component (" + std::to_string(components_.size()) + ")");
  std::vector<CellType> type = assembly ? assembly->type : std::vector<CellType>(n, CellType::field);
  if (geometry_file_.empty() || type != geometry_type_ || mesh.C != geometry_centre_) {
    geometry_file_ = "geometry_" + step_name(step) + ".npy";
    std::vector<double> g(3 * n);
    for (std::size_t c = 0; c < n; ++c) {
      g[3 * c] = mesh.C[c].x();
      g[3 * c + 1] = mesh.C[c].y();
      g[3 * c + 2] = int(type[c]);
    }
    write_npy(dir_ / geometry_file_, g, n, 3);
    geometry_centre_ = mesh.C;
    geometry_type_ = std::move(type);
  }
  std::vector<double> data(3 * n);
  for (std::size_t c = 0; c < n; ++c) {
    data[3 * c] = u[c];
    data[3 * c + 1] = v[c];
    data[3 * c + 2] = p[c];
  }
  const std::string file = "snapshot_" + step_name(step) + ".npy";
  write_npy(dir_ / file, data, n, 3);
  Json pose_list = Json::array();
  for (const auto& X : poses)
    pose_list.push_back({{"x_m", X.translation_m.x()}, {"y_m", X.translation_m.y()}, {"angle_rad", X.angle_rad}});
  entries_.push_back({{"step", step}, {"time_s", time_s}, {"file", file}, {"geometry", geometry_file_}, {"poses", pose_list}});
  write_index();
}

void SnapshotWriter::write_index() const {
  Json blocks = Json::array(), comps = Json::array();
  for (const auto& b : blocks_)
    blocks.push_back({{"name", b.name}, {"component", b.component}, {"first_cell", b.first_cell}, {"ni", b.ni}, {"nj", b.nj}});
  for (const auto& c : components_) comps.push_back({{"name", c.name}, {"priority", c.priority}});
  write_json_atomic(
      dir_ / "index.json",
      Json{{"format", kSnapshotFormat},
           {"rows", "cells of the composite mesh: block by block as in \"blocks\" (rows first_cell to first_cell + "
                    "ni nj - 1), i fastest within a block"},
           {"cells", n_cells_},
           {"columns", {"u_mps", "v_mps", "p_m2ps2"}},
           {"cells_file", {{"file", "cells.npy"}, {"columns", {"area_m2", "component"}}}},
           {"geometry_columns", {"x_m", "y_m", "cell_type"}},
           {"cell_type_codes", {{"0", "hole"}, {"1", "field"}, {"2", "fringe"}}},
           {"pose", "per component X_WG from the pose its grid was generated in: x_W = R(angle_rad) x_G + (x_m, y_m)"},
           {"blocks", blocks},
           {"components", comps},
           {"snapshots", entries_}});
}

SnapshotIndex read_snapshot_index(const fs::path& dir) {
  const fs::path index_path = dir / "index.json";
  const Json j = read_json(index_path);
  auto fail = [&](const std::string& what) { return InputError(index_path.string() + ": " + what); };
  SnapshotIndex out;
  out.dir = dir;
  try {
    if (!j.contains("format") || j.at("format").get<int>() != kSnapshotFormat)
      throw fail("format = " + (j.contains("format") ? j.at("format").dump() : std::string("(missing)")) +
                 ": expected " + std::to_string(kSnapshotFormat) + " (an index without cell geometry cannot be read)");
    out.n_cells = j.at("cells").get<int>();
    for (const auto& b : j.at("blocks"))
      out.blocks.push_back({b.at("name").get<std::string>(), b.at("component").get<int>(), b.at("first_cell").get<int>(),
                            b.at("ni").get<int>(), b.at("nj").get<int>()});
    for (const auto& c : j.at("components"))
      out.components.push_back({c.at("name").get<std::string>(), c.at("priority").get<int>()});
    const auto n = std::size_t(out.n_cells);
    const std::vector<double> cells = read_table(dir / j.at("cells_file").at("file").get<std::string>(), n, 2);
    out.area_m2.resize(n);
    out.component.resize(n);
    for (std::size_t c = 0; c < n; ++c) {
      out.area_m2[c] = cells[2 * c];
      out.component[c] = int(cells[2 * c + 1]);
    }
    for (const auto& e : j.at("snapshots")) {
      SnapshotEntry s;
      s.step = e.at("step").get<long>();
      s.time_s = e.at("time_s").get<double>();
      s.file = e.at("file").get<std::string>();
      const std::string geometry = e.at("geometry").get<std::string>();
      for (const auto& X : e.at("poses"))
        s.poses.push_back({{X.at("x_m").get<double>(), X.at("y_m").get<double>()}, X.at("angle_rad").get<double>()});
      if (s.poses.size() != out.components.size())
        throw fail("snapshot at step " + std::to_string(s.step) + " has " + std::to_string(s.poses.size()) +
                   " poses: expected one per component (" + std::to_string(out.components.size()) + ")");
      if (out.geometries.empty() || out.geometries.back().file != geometry) {
        const std::vector<double> g = read_table(dir / geometry, n, 3);
        SnapshotGeometry sg;
        sg.file = geometry;
        sg.centre_m.resize(n);
        sg.type.resize(n);
        for (std::size_t c = 0; c < n; ++c) {
          sg.centre_m[c] = {g[3 * c], g[3 * c + 1]};
          const double t = g[3 * c + 2];
          if (!(t == 0 || t == 1 || t == 2))
            throw InputError(geometry + " cell_type[" + std::to_string(c) + "]", std::to_string(t), "expected 0, 1 or 2");
          sg.type[c] = CellType(int(t));
        }
        out.geometries.push_back(std::move(sg));
      }
      s.geometry = int(out.geometries.size()) - 1;
      out.snapshots.push_back(std::move(s));
    }
  } catch (const Json::exception& e) {
    throw fail(std::string("unexpected content: ") + e.what());
  }
  return out;
}

SnapshotFields read_snapshot(const SnapshotIndex& index, std::size_t k) {
  PANTO_CHECK(k < index.snapshots.size(), "snapshot index out of range");
  const auto n = std::size_t(index.n_cells);
  const std::vector<double> d = read_table(index.dir / index.snapshots[k].file, n, 3);
  SnapshotFields f;
  f.u_mps.resize(n);
  f.v_mps.resize(n);
  f.p_m2ps2.resize(n);
  for (std::size_t c = 0; c < n; ++c) {
    f.u_mps[c] = d[3 * c];
    f.v_mps[c] = d[3 * c + 1];
    f.p_m2ps2[c] = d[3 * c + 2];
  }
  return f;
}

}  // namespace panto::hifi
