#include "hifi/run/hifi_case.h"

#include <algorithm>
#include <map>
#include <cmath>
#include <filesystem>

#include "core/csv.h"
#include "core/error.h"
#include "core/units.h"
#include "hifi/grid/grid_gen.h"
#include "hifi/grid/structured_block.h"

namespace panto::hifi {

namespace {

// One body and its O-grid from `g` (the [grid] table or a [[grid.component]] section), centred
// at `centre` (a polygon from CSV stands where its points are).
BodyGrid read_body(ConfigSection g, const Config& config, const HifiCase& c, const std::string& name,
                   const Eigen::Vector2d& centre) {
  BodyGrid b;
  b.name = name;
  b.shape = g.choice<BodyShape>("body");
  const double D = g.number("size_m");
  const double angle = g.number("angle_deg") * kPi / 180;
  if (b.shape == BodyShape::kSquare) {
    b.polygon = Polygon::square(D, centre, angle);
  } else if (b.shape == BodyShape::kCircle) {
    b.polygon = Polygon::circle(0.5 * D, centre, int(g.integer("circle_points")));
  } else if (b.shape == BodyShape::kRoundedRectangle) {
    const double w = g.number("width_m", D), h = g.number("height_m", D);
    const double r = g.number("corner_radius_m", 0.1 * std::min(w, h));
    if (2 * r > std::min(w, h)) g.fail("corner_radius_m", "must be at most half the smaller of width_m and height_m");
    b.polygon = Polygon::rounded_rectangle(w, h, r, centre, int(g.integer("points_per_corner")));
  } else {
    b.polygon = Polygon::from_csv(config.resolve_path(g.string("polygon_csv")));
  }
  b.cells_around = int(g.integer("cells_around"));
  b.cells_radial = int(g.integer("cells_radial"));
  if (g.has("first_cell_yplus")) {
    if (g.has("first_cell_height_m"))
      g.fail("first_cell_height_m", "give either first_cell_height_m or first_cell_yplus, not both");
    b.first_cell_height_m = first_cell_height_for_yplus(g.number("first_cell_yplus"), c.speed_mps,
                                                        D, c.nu_m2ps);
  } else {
    b.first_cell_height_m = g.number("first_cell_height_m", 1e-3 * D);
  }
  b.outer_radius_m = g.number("outer_radius_m", 20 * D);
  if (b.outer_radius_m <= D) g.fail("outer_radius_m", "must exceed the body size size_m");
  return b;
}

void read_o_grid(ConfigSection g, const Config& config, HifiCase& c) {
  const std::vector<ConfigSection> comps =
      c.grid_type == GridType::kOverset ? g.sections("component") : std::vector<ConfigSection>{};
  if (comps.empty()) {
    c.bodies = {read_body(g, config, c, "body", Eigen::Vector2d::Zero())};
  } else {
    for (const char* k : {"body", "size_m", "cells_around", "cells_radial", "first_cell_height_m", "outer_radius_m"})
      if (g.has(k))
        g.fail(k, "with [[grid.component]] sections each body's grid is given in its own section, not in [grid]");
    for (std::size_t i = 0; i < comps.size(); ++i) {
      ConfigSection s = comps[i];
      const auto x = s.numbers("centre_m");
      BodyGrid b = read_body(s, config, c, s.string("name"), Eigen::Vector2d(x[0], x[1]));
      if (b.name.empty() || b.name == "overset" || b.name == "background")
        s.fail("name", "expected a patch name other than \"\", \"overset\" and \"background\"");
      for (const auto& o : c.bodies)
        if (o.name == b.name) s.fail("name", "another [[grid.component]] has the name \"" + b.name + "\"");
      b.priority = int(s.integer("priority", (long long)i + 1));
      c.bodies.push_back(std::move(b));
    }
  }
}

AxisSpacing read_spacing(ConfigSection b, const std::string& axis) {
  if (!b.has(axis + "_cluster_m")) return AxisSpacing::uniform();
  return AxisSpacing::clustered(b.number(axis + "_cluster_m"), b.number(axis + "_min_spacing_m"));
}

void read_blocks(ConfigSection g, HifiCase& c) {
  for (ConfigSection b : g.sections("block")) {
    const auto x = b.numbers("x_m"), y = b.numbers("y_m");
    if (!(x[1] > x[0])) b.fail("x_m", "expected [x0, x1] with x1 > x0");
    if (!(y[1] > y[0])) b.fail("y_m", "expected [y0, y1] with y1 > y0");
    const auto n = b.numbers("cells");
    const auto p = b.strings("patches");
    StructuredBlock blk = cartesian_block(x[0], x[1], y[0], y[1], int(n[0]), int(n[1]), read_spacing(b, "x"),
                                          read_spacing(b, "y"), {p[0], p[1], p[2], p[3]});
    blk.name = b.string("name", "block" + std::to_string(c.blocks.size()));
    c.blocks.push_back(blk);
  }
  if (c.blocks.empty()) g.fail("block", "type = \"blocks\" needs at least one [[grid.block]]");
}


bool has_body(const HifiCase& c, const std::string& name) {
  return std::any_of(c.bodies.begin(), c.bodies.end(), [&](const BodyGrid& b) { return b.name == name; });
}

// A table of one body's motion: time_s, y_m and optionally x_m, u_mps, v_mps; or, in the
// motion.csv of a run that moved several bodies, the columns suffixed with the body's name
// (y_<body>_m, ...).
TableMotionConfig read_motion_table(ConfigSection m, const Config& config, const std::string& body) {
  const std::string file = m.string("file");
  const auto path = config.resolve_path(file);
  if (!std::filesystem::is_regular_file(path))
    m.fail("file", "a CSV file of the motion (time_s, y_m, ...); there is none at " + path.string());
  const CsvTable t = read_csv(path);
  auto col = [&](const std::string& q) {  // "y_m" → "y_m" or "y_<body>_m"
    if (t.has(q)) return q;
    std::string named = q;
    named.insert(named.find('_'), "_" + body);
    return t.has(named) ? named : std::string();
  };
  if (!t.has("time_s") || col("y_m").empty())
    m.fail("file", "a CSV with columns time_s and y_m (or y_" + body + "_m); " + path.string() + " has neither");
  TableMotionConfig tm;
  tm.name = body;
  tm.source = m.key_path("file") + " " + file;
  tm.time_s = t.column("time_s");
  // the table's time at the run's t = 0: the run replays it from there
  const double offset = m.number("time_offset_s");
  if (offset != 0)
    for (double& ti : tm.time_s) ti -= offset;
  const std::size_t n = tm.time_s.size();
  const std::vector<double> zero(n, 0.0);
  const auto& x = col("x_m").empty() ? zero : t.column(col("x_m"));
  const auto& y = t.column(col("y_m"));
  for (std::size_t i = 0; i < n; ++i) tm.displacement_m.emplace_back(x[i], y[i]);
  if (!col("v_mps").empty()) {
    const auto& u = col("u_mps").empty() ? zero : t.column(col("u_mps"));
    const auto& v = t.column(col("v_mps"));
    for (std::size_t i = 0; i < n; ++i) tm.velocity_mps.emplace_back(u[i], v[i]);
  }
  return tm;
}

// One body's prescribed motion from a [motion] table or a [[motion.component]] section.
PrescribedComponentMotion read_prescribed(ConfigSection m, const Config& config, PrescribedComponentMotion::Kind kind,
                                          const std::string& body, double dt_s, double end_time_s,
                                          ConfigSection solver) {
  using Kind = PrescribedComponentMotion::Kind;
  PrescribedComponentMotion pc;
  pc.body = body;
  pc.kind = kind;
  if (kind == Kind::kFixed) return pc;
  if (kind == Kind::kHarmonic) {
    const auto A = m.numbers("amplitude_m");
    pc.harmonic.name = body;
    pc.harmonic.amplitude_m = Eigen::Vector2d(A[0], A[1]);
    pc.harmonic.frequency_Hz = m.number("frequency_Hz");
    if (m.has("phase_deg")) {
      const auto ph = m.numbers("phase_deg");
      pc.harmonic.phase_rad = Eigen::Vector2d(ph[0], ph[1]) * kPi / 180;
    }
    pc.harmonic.time_step_s = dt_s;
  } else if (kind == Kind::kConstantVelocity) {
    const auto U = m.numbers("velocity_mps");
    pc.velocity_mps = Eigen::Vector2d(U[0], U[1]);
  } else {
    pc.table = read_motion_table(m, config, body);
    pc.table.time_step_s = dt_s;
    // the run's last step is a whole number of steps, which may lie past end_time_s
    const double last_s = double(std::lround(end_time_s / dt_s)) * dt_s;
    if (last_s > pc.table.time_s.back() + 1e-9 * std::max(1.0, end_time_s))
      solver.fail("end_time_s", "expected a last step (" + format_value(last_s) + " s) at most at " +
                                    format_value(pc.table.time_s.back()) + " s, where the table of " + m.key_path("file") +
                                    " ends");
  }
  return pc;
}

MotionCase read_motion(ConfigSection root, const Config& config, const HifiCase& c) {
  ConfigSection m = root.section("motion");
  const MotionType type = m.choice<MotionType>("type");
  auto start_s = [&] {
    const double s = m.number("start_s");
    if (s >= c.end_time_s) m.fail("start_s", "must be below solver.end_time_s");
    return s;
  };
  if (type == MotionType::kPantograph) {
    PantographMotionCase p;
    p.bodies = m.strings("bodies");
    if (p.bodies[0] == p.bodies[1])
      m.fail("bodies", "expected two different [[grid.component]] names: [contact strip, pan head]");
    for (const auto& name : p.bodies)
      if (!has_body(c, name)) m.fail("bodies", "\"" + name + "\" is not the name of a [[grid.component]]");
    p.start_s = start_s();
    p.pcs = pcs::PcsCase::from_config(root, config);
    // one pcs coupling step (substeps Newmark steps) per flow step
    const double step = p.pcs.time_step_s * p.pcs.substeps;
    if (std::abs(step - c.flow.dt_s) > 1e-9 * c.flow.dt_s)
      root.section("run").fail("time_step_s", "expected solver.time_step_s / run.substeps = " +
                                                  format_value(c.flow.dt_s / p.pcs.substeps) +
                                                  " s: the pantograph takes one coupling step per flow step");
    if (std::abs(p.pcs.speed_mps() - c.speed_mps) > 1e-6 * c.speed_mps)
      root.section("run").fail("speed_kmh", "expected the flow's speed, " + format_value(3.6 * c.speed_mps) + " km/h");
    p.spans = PantographStructureConfig::from_config(root.section("pantograph_coupling"));
    p.spans.validate(p.pcs.pantograph);
    p.coupling = CouplingConfig::from_config(root.section("coupling"));
    return p;
  }
  if (type == MotionType::kPrescribed) {
    if (m.has("body")) m.fail("body", "with type = \"prescribed\" each body's motion is a [[motion.component]] section");
    PrescribedMotionCase p;
    const std::vector<ConfigSection> comps = m.sections("component");
    if (comps.empty()) m.fail("component", "type = \"prescribed\" needs a [[motion.component]] per moving body");
    for (ConfigSection s : comps) {
      const std::string body = s.string("body");
      if (!has_body(c, body)) s.fail("body", "expected the name of a [[grid.component]]");
      for (const auto& o : p.components)
        if (o.body == body) s.fail("body", "another [[motion.component]] moves \"" + body + "\"");
      const auto kind = s.choice<PrescribedComponentMotion::Kind>("type");
      PrescribedComponentMotion pc =
          read_prescribed(s, config, kind, body, c.flow.dt_s, c.end_time_s, root.section("solver"));
      if (pc.kind != PrescribedComponentMotion::Kind::kFixed) p.components.push_back(std::move(pc));
    }
    return p;
  }
  const std::string body = m.string("body", c.bodies.front().name);
  if (!has_body(c, body)) m.fail("body", "expected the name of a [[grid.component]]");
  using Kind = PrescribedComponentMotion::Kind;
  Kind kind = Kind::kFixed;
  switch (type) {
    case MotionType::kFixed: return FixedMotion{};
    case MotionType::kSpring: {
      SpringMotionCase sp;
      sp.body = body;
      sp.start_s = start_s();
      ConfigSection st = root.section("structure");
      sp.added_mass_coefficient = st.number("added_mass_coefficient");
      sp.structure = SpringMassDamperConfig::from_config(st, c.flow.dt_s);
      sp.coupling = CouplingConfig::from_config(root.section("coupling"));
      return sp;
    }
    case MotionType::kHarmonic: kind = Kind::kHarmonic; break;
    case MotionType::kConstantVelocity: kind = Kind::kConstantVelocity; break;
    case MotionType::kTable: kind = Kind::kTable; break;
    case MotionType::kPrescribed:
    case MotionType::kPantograph: PANTO_CHECK(false, "read above");
  }
  PrescribedMotionCase p;
  p.type = to_string(type);
  p.components.push_back(read_prescribed(m, config, kind, body, c.flow.dt_s, c.end_time_s, root.section("solver")));
  return p;
}

}  // namespace

std::string motion_type(const MotionCase& m) {
  if (std::holds_alternative<FixedMotion>(m)) return "fixed";
  if (const auto* p = std::get_if<PrescribedMotionCase>(&m)) return p->type;
  if (std::holds_alternative<SpringMotionCase>(m)) return "spring";
  return "pantograph";
}

HifiCase HifiCase::from_config(ConfigSection root, const Config& config) {
  HifiCase c;
  ConfigSection cs = root.section("case");
  c.name = cs.string("name", "hifi");

  ConfigSection f = root.section("flow");
  c.speed_mps = f.number("speed_mps");
  c.density_kg_per_m3 = f.number("density_kg_per_m3");
  ConfigSection g = root.section("grid");
  c.grid_type = g.choice<GridType>("type");
  // the body size sets the reference length, which sets ν from a Reynolds number, which
  // sets a first cell from a y⁺: read in that order
  const std::vector<ConfigSection> components =
      c.grid_type == GridType::kOverset ? g.sections("component") : std::vector<ConfigSection>{};
  const double D = c.grid_type == GridType::kBlocks ? 1.0
                   : components.empty()    ? g.number("size_m")
                                           : components.front().number("size_m");
  c.reference_length_m = f.number("reference_length_m", D);
  if (f.has("reynolds_number")) {
    if (f.has("viscosity_m2ps")) f.fail("viscosity_m2ps", "give either reynolds_number or viscosity_m2ps, not both");
    c.nu_m2ps = c.speed_mps * c.reference_length_m / f.number("reynolds_number");
  } else {
    c.nu_m2ps = f.number("viscosity_m2ps");
  }
  c.sst = f.choice<TurbulenceModel>("turbulence") == TurbulenceModel::kSst;
  c.turbulence_intensity = f.number("turbulence_intensity");
  c.turbulence_length_scale_m = f.number("turbulence_length_scale_m", 0.1 * c.reference_length_m);
  c.start_cross_flow = f.number("start_cross_flow");
  if (c.grid_type != GridType::kOGrid) read_blocks(g, c);
  if (c.grid_type != GridType::kBlocks) read_o_grid(g, config, c);


  // boundary conditions per patch
  if (c.grid_type == GridType::kOverset) {
    c.boundaries = {{"overset", FlowBoundary{FlowBoundary::Kind::kOverset, Eigen::Vector2d::Zero(), 0}}};
    for (const auto& b : c.bodies) c.boundaries[b.name] = FlowBoundary{};
  } else if (c.grid_type == GridType::kOGrid) {
    FlowBoundary far;
    far.kind = FlowBoundary::Kind::kFarfield;
    far.U_mps = Eigen::Vector2d(c.speed_mps, 0);
    c.boundaries = {{"body", FlowBoundary{}}, {"farfield", far}};
  }
  ConfigSection bs = root.section("boundary");
  // Every patch in effect is read through [boundary], the default ones too (an O-grid's body
  // and farfield, an overset grid's bodies), so that case.resolved.toml shows each condition
  // in use; the overset grids' outer sides are no boundary a case sets.
  std::vector<std::string> patches = bs.keys();
  std::map<std::string, BoundaryType> default_type;
  for (const auto& [name, fb] : c.boundaries) {
    if (fb.kind == FlowBoundary::Kind::kOverset) continue;
    default_type[name] = fb.kind == FlowBoundary::Kind::kFarfield ? BoundaryType::kFarfield : BoundaryType::kWall;
    if (std::find(patches.begin(), patches.end(), name) == patches.end()) patches.push_back(name);
  }
  for (const std::string& name : patches) {
    ConfigSection b = bs.section(name);
    FlowBoundary fb;
    const auto d = default_type.find(name);
    const BoundaryType type = b.choice<BoundaryType>("type", d == default_type.end() ? BoundaryType::kWall : d->second);
    switch (type) {
      case BoundaryType::kInlet: fb.kind = FlowBoundary::Kind::kVelocityInlet; break;
      case BoundaryType::kOutlet: fb.kind = FlowBoundary::Kind::kPressureOutlet; break;
      case BoundaryType::kWall: fb.kind = FlowBoundary::Kind::kWall; break;
      case BoundaryType::kSlip: fb.kind = FlowBoundary::Kind::kSlipWall; break;
      case BoundaryType::kFarfield: fb.kind = FlowBoundary::Kind::kFarfield; break;
    }
    const auto dflt =
        type == BoundaryType::kWall ? std::vector<double>{0.0, 0.0} : std::vector<double>{c.speed_mps, 0.0};
    if (type != BoundaryType::kOutlet && type != BoundaryType::kSlip) {
      const auto U = b.numbers("velocity_mps", dflt);
      fb.U_mps = Eigen::Vector2d(U[0], U[1]);
    }
    if (type == BoundaryType::kOutlet) fb.p_m2ps2 = b.number("pressure_m2ps2");
    c.boundaries[name] = fb;
  }
  std::vector<std::string> patch_names;
  if (c.grid_type != GridType::kOGrid) {
    for (const auto& blk : c.blocks)
      for (const auto& p : blk.side_patch)
        if (!p.empty() && p != "periodic" && !c.boundaries.count(p))
          bs.fail(p, "patch '" + p + "' of block '" + blk.name + "' needs a [boundary." + p + "] table with its type");
  }

  ConfigSection s = root.section("solver");
  c.flow.nu_m2ps = c.nu_m2ps;
  c.flow.dt_s = s.number("time_step_s");
  c.end_time_s = s.number("end_time_s");
  c.spin_up_s = s.number("spin_up_s");
  if (c.spin_up_s >= c.end_time_s) s.fail("spin_up_s", "must be below end_time_s (statistics need samples)");
  c.flow.correctors = int(s.integer("correctors"));
  c.flow.outer_correctors = int(s.integer("outer_correctors"));
  c.flow.momentum_predictor = s.boolean("momentum_predictor");
  c.flow.extrapolate_explicit = s.choice<ExplicitTerms>("explicit_terms") == ExplicitTerms::kExtrapolated;
  c.flow.convection = s.choice<ConvectionScheme>("convection");
  c.flow.pressure.tolerance = s.number("pressure_tolerance");
  c.flow.pressure_tolerance_nonfinal = s.number("pressure_tolerance_nonfinal");
  c.flow.pressure.preconditioner = s.choice<PressurePreconditioner>("pressure_preconditioner");
  c.flow.pressure.k_cycle = s.choice<MultigridCycle>("pressure_multigrid_cycle") == MultigridCycle::kK;
  // Compact aggregates take 10 % fewer pressure iterations and 3.5 % less time per step on the
  // single O-grid; on the overset grids 6 % fewer iterations but 5–8 % more time per step (the
  // cycle costs more per iteration there; with the dominant pairs below still 8 % more), so
  // those keep the strongest-coupling matching (docs/PERFORMANCE.md).
  const MultigridAggregation aggregation =
      c.grid_type == GridType::kOverset ? MultigridAggregation::kStrongest : MultigridAggregation::kCompact;
  c.flow.pressure.compact_aggregates =
      s.choice<MultigridAggregation>("pressure_aggregation", aggregation) == MultigridAggregation::kCompact;
  // Locally dominant pairs: regular coarse levels on stretched tensor-product grids, 7 % fewer
  // pressure iterations on the single O-grid, 4 % on the overset grids (docs/PERFORMANCE.md);
  // "greedy" is the earlier matching in index order.
  c.flow.pressure.dominant_matching =
      s.choice<MultigridMatching>("pressure_matching") == MultigridMatching::kDominant;
  c.flow.fringe_mass_correction = s.boolean("fringe_mass_correction");
  c.max_courant = s.number("max_courant");
  c.threads = int(s.integer("threads"));
  if (c.grid_type == GridType::kOverset) {
    c.motion = read_motion(root, config, c);
  } else if (root.has("motion")) {
    root.section("motion").fail("type", "motion needs grid.type = \"overset\" (the body grids move over a background)");
  }

  ConfigSection o = root.section("output");
  c.fields_every = int(o.integer("fields_every"));
  c.snapshots_every = int(o.integer("snapshots_every"));
  c.checkpoint_every = int(o.integer("checkpoint_every"));
  c.keep_checkpoints = int(o.integer("keep_checkpoints"));
  c.sampled_every = int(o.integer("sampled_every"));
  {
    // default window: the bodies' bounding box, one reference length upstream, above and below,
    // four downstream (the near wake)
    Eigen::AlignedBox2d box;
    for (const auto& b : c.bodies)
      for (const auto& p : b.polygon.points) box.extend(p);
    if (box.isEmpty()) box.extend(Eigen::Vector2d::Zero());
    const double L = c.reference_length_m;
    const std::vector<double> dflt = {box.min().x() - L, box.max().x() + 4 * L, box.min().y() - L, box.max().y() + L};
    const auto w = o.numbers("sampled_window_m", dflt);
    if (!(w[1] > w[0]) || !(w[3] > w[2]))
      o.fail("sampled_window_m", "expected [x0, x1, y0, y1] in m with x1 > x0 and y1 > y0");
    c.sampled_window_m = {w[0], w[1], w[2], w[3]};
    const double h = 0.1 * L;
    const auto n = o.numbers("sampled_points", std::vector<double>{std::max(2.0, std::ceil((w[1] - w[0]) / h - 1e-9)),
                                                                  std::max(2.0, std::ceil((w[3] - w[2]) / h - 1e-9))});
    if (n[0] != std::floor(n[0]) || n[1] != std::floor(n[1]))
      o.fail("sampled_points", "expected [nx, ny]: two whole numbers of raster points");
    c.sampled_points = {int(n[0]), int(n[1])};
  }
  c.restart = o.string("restart");
  if (!c.restart.empty() && c.restart != "latest") c.restart = config.resolve_path(c.restart).string();
  return c;
}

}  // namespace panto::hifi
