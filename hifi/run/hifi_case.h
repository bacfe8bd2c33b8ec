// The typed configuration of a high-fidelity flow case (kind = "hifi"), read once from the
// case file: the body and its O-grid, the free stream and turbulence, the solver, output.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/config.h"
#include "hifi/run/case_keys.h"
#include "hifi/coupling/coupling.h"
#include "hifi/flow/flow_solver.h"
#include "hifi/grid/polygon.h"
#include "hifi/grid/structured_block.h"
#include "pcs/pcs_case.h"

namespace panto::hifi {

/// grid.type: one body-fitted O-grid to a far field, Cartesian blocks, or body O-grids (their
/// outer sides the "overset" patch) over a Cartesian [[grid.block]] background.
enum class GridType { kOGrid, kBlocks, kOverset };
constexpr std::array<std::string_view, 3> enum_names(GridType) { return {"o_grid", "blocks", "overset"}; }

/// A body's outline (grid.body, grid.component[].body).
enum class BodyShape { kSquare, kCircle, kRoundedRectangle, kPolygon };
constexpr std::array<std::string_view, 4> enum_names(BodyShape) {
  return {"square", "circle", "rounded_rectangle", "polygon"};
}

/// boundary.<patch>.type, the conditions a case gives a patch (FlowBoundary::Kind).
enum class BoundaryType { kInlet, kOutlet, kWall, kSlip, kFarfield };
constexpr std::array<std::string_view, 5> enum_names(BoundaryType) {
  return {"inlet", "outlet", "wall", "slip", "farfield"};
}

/// motion.type: the kinds of MotionCase, the one-body prescribed ones among them.
enum class MotionType { kFixed, kHarmonic, kConstantVelocity, kTable, kPrescribed, kSpring, kPantograph };
constexpr std::array<std::string_view, 7> enum_names(MotionType) {
  return {"fixed", "harmonic", "constant_velocity", "table", "prescribed", "spring", "pantograph"};
}

// The [flow] and [solver] options that set a flag or scheme of FlowSettings.
enum class TurbulenceModel { kSst, kLaminar };
constexpr std::array<std::string_view, 2> enum_names(TurbulenceModel) { return {"sst", "laminar"}; }
enum class ExplicitTerms { kExtrapolated, kLagged };
constexpr std::array<std::string_view, 2> enum_names(ExplicitTerms) { return {"extrapolated", "lagged"}; }
constexpr std::array<std::string_view, 3> enum_names(ConvectionScheme) { return {"upwind", "linear_upwind", "central"}; }
constexpr std::array<std::string_view, 1> enum_names(PressurePreconditioner) { return {"multigrid"}; }
enum class MultigridCycle { kK, kV };
constexpr std::array<std::string_view, 2> enum_names(MultigridCycle) { return {"k", "v"}; }
enum class MultigridAggregation { kCompact, kStrongest };
constexpr std::array<std::string_view, 2> enum_names(MultigridAggregation) { return {"compact", "strongest"}; }
enum class MultigridMatching { kDominant, kGreedy };
constexpr std::array<std::string_view, 2> enum_names(MultigridMatching) { return {"dominant", "greedy"}; }

using panto::to_string;

/// One body-fitted O-grid: the body outline and its grid. Its wall patch is named after the
/// body; its outer side is "farfield" (grid.type = o_grid) or "overset".
struct BodyGrid {
  std::string name = "body";
  BodyShape shape = BodyShape::kSquare;
  Polygon polygon;                   ///< where it stands at t = 0
  int cells_around = 160, cells_radial = 100;
  double first_cell_height_m = 1e-3;
  double outer_radius_m = 20;
  int priority = 1;                  ///< overset: the higher covers the lower where they overlap (background 0)
};

/// [motion] type = "fixed": every grid stays where it stands.
struct FixedMotion {};

/// One component's prescribed motion: a translation given as a function of time.
struct PrescribedComponentMotion {
  enum class Kind { kFixed, kHarmonic, kConstantVelocity, kTable };  ///< motion.component[].type
  std::string body;                  ///< the [[grid.component]] it moves
  Kind kind = Kind::kFixed;
  HarmonicMotionConfig harmonic;     ///< kHarmonic
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();  ///< kConstantVelocity
  TableMotionConfig table;           ///< kTable: the samples of its file
};

constexpr std::array<std::string_view, 4> enum_names(PrescribedComponentMotion::Kind) {
  return {"fixed", "harmonic", "constant_velocity", "table"};
}

/// [motion] type = "harmonic" | "constant_velocity" | "table" (one body, [motion] body), or
/// type = "prescribed" with a [[motion.component]] section per body, each on its own motion:
/// the forced-motion runs of surrogate training. Components not listed stay.
struct PrescribedMotionCase {
  std::string type = "prescribed";   ///< the [motion] type it was read from (summary, log)
  std::vector<PrescribedComponentMotion> components;  ///< the moving ones, in case order
};

/// [motion] type = "spring": one body on springs and dampers ([structure]), coupled with
/// sub-iterations ([coupling]); held until start_s, then released from its equilibrium.
struct SpringMotionCase {
  std::string body = "body";
  SpringMassDamperConfig structure;
  CouplingConfig coupling;
  double start_s = 0;
  /// The natural frequency that response.frequency_ratio divides by includes the added mass
  /// C_a ρ π D²/4 (C_a = 1: f_n in water, as Chang 2010 reports it; 0: in vacuum).
  double added_mass_coefficient = 1.0;
};

/// [motion] type = "pantograph": the pcs model of the case's [pantograph], [catenary], [run]
/// sections moves two body grids, [motion] bodies = [contact strip, pan head], by their
/// masses' displacements (PantographStructure); [pantograph_coupling] holds the span lengths.
/// The bodies are held until start_s (the flow's spin-up past the impulsive start); the
/// pantograph then starts from the mean sectional forces of the second half of that time.
struct PantographMotionCase {
  std::vector<std::string> bodies;   ///< the grid components of the strip and the pan head
  pcs::PcsCase pcs;
  PantographStructureConfig spans;
  CouplingConfig coupling;
  double start_s = 0;
};

using MotionCase = std::variant<FixedMotion, PrescribedMotionCase, SpringMotionCase, PantographMotionCase>;

/// The [motion] type a case's motion came from ("fixed", "harmonic", ..., "prescribed").
std::string motion_type(const MotionCase& m);

struct HifiCase {
  std::string name = "hifi";
  // free stream
  double speed_mps = 1.0;            ///< U∞ along +x
  double density_kg_per_m3 = 1.225;
  double nu_m2ps = 1.5e-5;
  double reference_length_m = 1.0;   ///< D: force coefficients, Strouhal and Reynolds numbers
  bool sst = true;                   ///< turbulence = "sst" (else laminar)
  double turbulence_intensity = 0.01;
  double turbulence_length_scale_m = 0.01;
  /// v = start_cross_flow · U∞ in the initial field (the stream is along +x): an asymmetric
  /// start, so that shedding from a symmetric body does not wait on round-off to set in.
  double start_cross_flow = 0;
  // grid: a body-fitted O-grid, or Cartesian blocks joined where their sides coincide
  GridType grid_type = GridType::kOGrid;
  std::vector<StructuredBlock> blocks;  ///< grid_type = blocks, or the background of overset
  /// Boundary condition per patch. O-grid defaults: "body" no-slip wall, "farfield" U∞.
  std::map<std::string, FlowBoundary> boundaries;
  /// The body grids (grid.type o_grid or overset): one named "body" from the [grid] keys, or
  /// with grid.type = overset any number from [[grid.component]] sections.
  std::vector<BodyGrid> bodies;
  /// How the body grids move (overset only): one of the kinds below, each its own struct.
  MotionCase motion = FixedMotion{};
  // solver
  FlowSettings flow;
  double end_time_s = 1.0;
  double spin_up_s = 0.0;            ///< statistics start here
  double max_courant = 50;           ///< a step above it is treated as diverging
  int threads = 1;                   ///< OpenMP threads of the solver (results do not depend on it)
  // output
  int fields_every = 0;              ///< steps between ParaView fields (0: only the last)
  int snapshots_every = 0;           ///< steps between POD snapshots (0: none)
  int checkpoint_every = 0;          ///< steps between checkpoints (0: only the last)
  /// Composite sampled fields (RUN/sampled/*.vti): the flow resampled from the grid the overset
  /// priority gives onto a fixed raster in the train frame, every `sampled_every` steps (0: none).
  int sampled_every = 0;
  std::array<double, 4> sampled_window_m{};  ///< x0, x1, y0, y1 (default: around the bodies)
  std::array<int, 2> sampled_points{400, 200};  ///< raster points along x and y
  int keep_checkpoints = 2;
  std::string restart;               ///< "" or a checkpoint file to continue from (resolved; "latest": newest in RUN)

  double reynolds_number() const { return speed_mps * reference_length_m / nu_m2ps; }
  int steps() const { return int(std::lround(end_time_s / flow.dt_s)); }
  /// The motion's kind, or nullptr: `c.motion_as<SpringMotionCase>()`.
  template <class M>
  const M* motion_as() const { return std::get_if<M>(&motion); }
  static HifiCase from_config(ConfigSection root, const Config& config);
};

}  // namespace panto::hifi
