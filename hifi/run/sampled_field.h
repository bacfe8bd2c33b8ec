// Composite sampled fields: the flow of an overset composite resampled onto one fixed raster
// in the world (train) frame, each point from the one component grid that has priority there.
// On moving overset grids the cells move and change type from step to step; a raster does
// not, so POD can be done on its frames and a renderer can draw one image per step.
//
// Model. The raster is the window [x0, x1] × [y0, y1] divided into nx × ny cells; its points
// are their centres, x_ij = (x0 + (i + ½) Δx, y0 + (j + ½) Δy), numbered i fastest. For each
// point, per update (after each move and assembly of the grids):
//   1. mask: body (1) if the point is inside a wall polygon at its current pose
//      (Polygon::contains: on the outline counts as inside);
//   2. owner: the highest-priority component with a cell that contains the point, is live
//      (not a hole, not an orphan) and gives an acceptable stencil — the order in which the
//      assembly tries donors for a receptor (equal priorities: the smaller containing cell);
//      no such component: mask "uncovered" (2);
//   3. stencil: the assembly's own (DonorSearch::stencil, overset.h): bilinear in a
//      quadrilateral of the owner's cell centres, else least squares over its cell
//      neighbourhood; both reproduce linear fields exactly and use the owner's cells alone.
// Unlike a receptor, a point accepts a stencil with fringe cells without looking for a
// lower-priority donor without them: after a solve the fringe holds the interpolated
// solution, and the point belongs to the grid with priority there.
// Sampling a cell field is then Σ w φ over each point's stencil; masked points hold 0 (not
// NaN: POD sums and norms over a frame stay finite, and the mask says which points are flow).
//
// Warm start. Each point keeps the cell it was found in per component; the next update walks
// from it (a few cells when the grids moved a little), else from the previous point of its
// row, else the component's bucket grid. A walk that leaves a component through an overset
// side whose line has the whole component on its inner side (an O-grid's outer circle) ends
// the search there: the point is outside. Rows are independent, so the result does not depend
// on the number of threads.
//
// Limits: 2D; the raster is axis-aligned in the world frame; the body mask is the wall
// polygons given, not the grids' discretised walls (a point between the two is sampled from
// whichever live cell covers it, or is uncovered).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "hifi/flow/flow_solver.h"
#include "hifi/grid/mesh.h"
#include "hifi/overset/overset.h"
#include "hifi/grid/polygon.h"

namespace panto::hifi {

/// The raster: a window in the world frame and its number of points along x and y.
struct RasterSpec {
  double x0_m = 0, x1_m = 1;  ///< window along x, world frame
  double y0_m = 0, y1_m = 1;  ///< window along y
  int nx = 1, ny = 1;         ///< points along x and y

  double dx_m() const { return (x1_m - x0_m) / nx; }
  double dy_m() const { return (y1_m - y0_m) / ny; }
  int size() const { return nx * ny; }
  int index(int i, int j) const { return i + nx * j; }
  /// Point (i, j): the centre of cell (i, j) of the window.
  Eigen::Vector2d point_m(int i, int j) const {
    return {x0_m + (i + 0.5) * dx_m(), y0_m + (j + 0.5) * dy_m()};
  }
  /// Throws InputError naming `what` (e.g. "output.raster") unless x0 < x1, y0 < y1 (finite)
  /// and 1 ≤ nx, ny ≤ 65536.
  void validate(const std::string& what) const;
  bool operator==(const RasterSpec&) const = default;
};

/// What a raster point is; the integer values are the codes written to output files.
enum class SampleMask : std::uint8_t {
  flow = 0,       ///< interpolated from its owner component
  body = 1,       ///< inside a wall polygon
  uncovered = 2,  ///< covered by no live cell of any component (a hole, or outside all grids)
};

/// A field on the raster: one value per point, i fastest; masked points hold 0.
struct SampledField {
  std::string name;
  std::vector<double> values;
};

/// Statistics of the last FieldSampler::update.
struct SamplerStats {
  int n_flow = 0, n_body = 0, n_uncovered = 0;
  int n_walks = 0;            ///< point locations done by walking (warm start)
  int n_bucket_searches = 0;  ///< point locations done with a bucket grid
  int max_walk_steps = 0;
  int n_least_squares = 0;    ///< flow points with least-squares (not bilinear) stencils
  double time_s = 0;          ///< wall time of the update
};

/// Resamples cell fields of an overset composite onto a RasterSpec (see the file comment).
/// Built once per raster and assembler; `update` after the grids moved and were reassembled,
/// then `sample` any number of cell fields.
class FieldSampler {
 public:
  /// Throws InputError from spec.validate("raster"). The assembler gives the cell → component
  /// map, the priorities and the point location; it must outlive the sampler.
  FieldSampler(RasterSpec spec, const OversetAssembler& assembler);

  /// Locates every raster point: `mesh` is the assembler's composite at the current poses
  /// (moved in place), `assembly` its assembly there, walls_W[k] the wall polygons of
  /// component k at its current pose (as for OversetAssembler::assemble; every component's
  /// walls mask points). Throws InputError if walls_W does not have one entry per component.
  void update(const Mesh& mesh, const OversetAssembly& assembly, const std::vector<std::vector<Polygon>>& walls_W);

  /// φ at every raster point from the cell values φ (one per mesh cell); 0 where masked.
  std::vector<double> sample(const std::vector<double>& cell_values) const;
  void sample(const std::vector<double>& cell_values, std::vector<double>& point_values) const;

  const RasterSpec& spec() const { return spec_; }
  /// Per point, from the last update.
  const std::vector<SampleMask>& mask() const { return mask_; }
  /// Per point: the owner component's index, −1 where masked.
  const std::vector<int>& owner() const { return owner_; }
  /// The stencil of point k: cells stencil_cell()[s] with weights stencil_weight()[s] for s in
  /// [stencil_offset()[k], stencil_offset()[k + 1]) (empty where masked).
  const std::vector<int>& stencil_offset() const { return offset_; }
  const std::vector<int>& stencil_cell() const { return cell_; }
  const std::vector<double>& stencil_weight() const { return weight_; }
  const SamplerStats& stats() const { return stats_; }

 private:
  RasterSpec spec_;
  const OversetAssembler& assembler_;
  std::vector<int> order_;          ///< components by descending priority
  std::vector<SampleMask> mask_;
  std::vector<int> owner_;
  std::vector<int> offset_, cell_;
  std::vector<double> weight_;
  std::vector<int> last_cell_;      ///< per point and component: the cell found there, −1 none
  std::vector<CellType> live_;      ///< the assembly's types, orphans as holes
  std::vector<char> trust_exit_;    ///< per component: a walk leaving through its overset side means outside
  std::vector<char> supporting_overset_sides(const Mesh& mesh) const;
  SamplerStats stats_;
};

/// One raster frame of the flow: the fields u_mps, v_mps, p_m2ps2 (kinematic pressure),
/// vorticity_1ps, Q_1ps2 and owner (the owner component, −1 where masked), and the mask.
struct SampledFrame {
  double time_s = 0;
  long step = 0;
  RasterSpec spec;
  std::vector<SampledField> fields;
  std::vector<SampleMask> mask;

  const SampledField* field(const std::string& name) const;
};

/// The frame of the flow at the sampler's last update: u, v and p of the cells, ω and Q from
/// their velocity gradients (derived_fields.h), per cell and then sampled.
SampledFrame sample_flow(const FieldSampler& sampler, double time_s, long step, const std::vector<double>& u_mps,
                         const std::vector<double>& v_mps, const std::vector<double>& p_m2ps2,
                         const std::vector<Eigen::Matrix2d>& grad_U_1ps);
SampledFrame sample_flow(const FieldSampler& sampler, const FlowSolver& flow, long step);

/// Writes the frame as a .vti (core/vtk.h): its fields as float32 point arrays (owner as
/// int8), the mask as uint8 "mask", and FieldData TimeValue (s), step and window_m
/// (x0, x1, y0, y1), so that read_sampled_frame gives back the spec exactly.
void write_sampled_frame(const std::filesystem::path& path, const SampledFrame& frame);
/// Reads a file write_sampled_frame wrote (values of float32 fields rounded to float32).
/// Throws InputError naming the path for any other file, or one whose raster disagrees with
/// its window_m.
SampledFrame read_sampled_frame(const std::filesystem::path& path);

}  // namespace panto::hifi
