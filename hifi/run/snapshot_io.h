// POD snapshots of a run on its own cells: every cell's (u, v, p) per snapshot, with what a
// reader needs to use them on moving overset grids — where each cell is, its area, its type
// and its component grid, and each component's pose.
//
// Files, in one directory (RUN/snapshots/), all .npy float64 C order (core/npy.h):
//   index.json           the rows, the columns, the blocks and components, one entry per snapshot
//   cells.npy            (cells, 2): area_m2, component           once per topology
//   geometry_<step>.npy  (cells, 3): x_m, y_m, cell_type         once per pose: written with a
//                        snapshot whose cell centres or cell types differ from the last written
//                        (grids at rest: one for the run); cell_type 0 hole, 1 field, 2 fringe
//   snapshot_<step>.npy  (cells, 3): u_mps, v_mps, p_m2ps2       per snapshot (p kinematic, p/ρ)
// Rows are the cells of the composite mesh in its order: block by block as index.json lists
// them (first_cell, ni, nj), i fastest in a block. The value of a hole cell is meaningless.
// Poses: per snapshot and component, X_WG, the rigid map of the component grid from the pose it
// was generated in: x_W = R(angle_rad) x_G + (x_m, y_m).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "core/json.h"
#include "hifi/grid/mesh.h"
#include "hifi/overset/overset.h"

namespace panto::hifi {

/// A component grid's rigid pose X_WG: translation and rotation about the world origin.
struct ComponentPose {
  Eigen::Vector2d translation_m = Eigen::Vector2d::Zero();
  double angle_rad = 0;
  static ComponentPose of(const Eigen::Isometry2d& X_WG);
  Eigen::Isometry2d X_WG() const;
};

struct SnapshotBlock {
  std::string name;
  int component = 0;
  int first_cell = 0;  ///< row of its cell (0, 0)
  int ni = 0, nj = 0;
};

/// Writes the snapshot files of one run (see the file comment).
class SnapshotWriter {
 public:
  /// Writes cells.npy and index.json (no snapshots yet, unless `earlier` holds the entries of
  /// a run this one continues: SnapshotWriter::entries() of that run). block_component: one
  /// component index per mesh block; components: names and priorities, one per index (a
  /// single grid: one component). Throws InputError for a block_component of the wrong size or
  /// with an index out of range.
  SnapshotWriter(std::filesystem::path dir, const Mesh& mesh, std::vector<int> block_component,
                 std::vector<OversetComponent> components, Json earlier = Json::array());

  /// Writes snapshot_<step>.npy from u, v, p (one value per cell), geometry_<step>.npy if the
  /// cell centres of `mesh` (at the current poses) or the cell types differ from the last
  /// geometry written (by this writer: the first snapshot of a continued run writes one), and
  /// index.json with the new entry. `assembly`: the cell types (nullptr: every cell is field,
  /// a single grid); poses: one per component.
  void write(long step, double time_s, const std::vector<double>& u_mps, const std::vector<double>& v_mps,
             const std::vector<double>& p_m2ps2, const Mesh& mesh, const OversetAssembly* assembly,
             const std::vector<ComponentPose>& poses);

  /// The index entries written so far (for a checkpoint; `earlier` of a continued run).
  const Json& entries() const { return entries_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  void write_index() const;
  std::filesystem::path dir_;
  int n_cells_ = 0;
  std::vector<SnapshotBlock> blocks_;
  std::vector<OversetComponent> components_;
  Json entries_;
  std::string geometry_file_;                  ///< the last geometry written by this writer
  std::vector<Eigen::Vector2d> geometry_centre_;
  std::vector<CellType> geometry_type_;
};

/// One geometry file: per cell, its centre at that pose and its type.
struct SnapshotGeometry {
  std::string file;
  std::vector<Eigen::Vector2d> centre_m;
  std::vector<CellType> type;
};

struct SnapshotEntry {
  long step = 0;
  double time_s = 0;
  std::string file;                  ///< snapshot_<step>.npy
  int geometry = -1;                 ///< index into SnapshotIndex::geometries
  std::vector<ComponentPose> poses;  ///< per component
};

/// All of a snapshot directory but the snapshots' values (read_snapshot).
struct SnapshotIndex {
  std::filesystem::path dir;
  int n_cells = 0;
  std::vector<SnapshotBlock> blocks;
  std::vector<OversetComponent> components;
  std::vector<double> area_m2;  ///< per cell
  std::vector<int> component;   ///< per cell
  std::vector<SnapshotGeometry> geometries;
  std::vector<SnapshotEntry> snapshots;
};

struct SnapshotFields {
  std::vector<double> u_mps, v_mps, p_m2ps2;  ///< per cell
};

/// Reads index.json, cells.npy and every geometry file of `dir`. Throws InputError naming the
/// file and what is wrong for a missing key, a file of the wrong shape or a truncated one.
SnapshotIndex read_snapshot_index(const std::filesystem::path& dir);
/// The values of snapshot k of the index.
SnapshotFields read_snapshot(const SnapshotIndex& index, std::size_t k);

}  // namespace panto::hifi
