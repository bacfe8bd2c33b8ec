// The hifi sections' keys (core/case_keys.h), in the order of the readers, hifi_case.cpp and
// the from_config functions of coupling.cpp.
#include "hifi/run/case_keys.h"

#include <initializer_list>
#include <string>

#include "hifi/run/hifi_case.h"

namespace panto::hifi {

namespace {

using K = KeySpec;

// Appends a section's keys in their order.
void append(std::vector<KeySpec>& keys, std::initializer_list<KeySpec> more) {
  keys.insert(keys.end(), more.begin(), more.end());
}

// One body and its O-grid: the keys of [grid] (a single body) and of each [[grid.component]].
void add_body_keys(std::vector<KeySpec>& keys, const std::string& at) {
  const BodyGrid b;
  keys.push_back(K::choice<BodyShape>(at + ".body")
                     .def(BodyShape::kSquare)
                     .doc("the body's outline (\"polygon\": polygon_csv)")
                     .source("convention"));
  keys.push_back(K::number(at + ".size_m", "m")
                     .def(1.0)
                     .in(Range::positive())
                     .doc("body size D: side of a square, diameter of a circle; scales the grid's defaults")
                     .source("convention (unit body)"));
  keys.push_back(K::number(at + ".angle_deg", "deg")
                     .def(0.0)
                     .in(Range::between(-180, 180))
                     .doc("rotation of a square or rounded rectangle")
                     .source("convention"));
  keys.push_back(K::integer(at + ".circle_points")
                     .def(256)
                     .in(16, 100000)
                     .doc("points of a circle's outline")
                     .source("numerical choice"));
  keys.push_back(K::number(at + ".width_m", "m")
                     .derived("size_m")
                     .in(Range::positive())
                     .doc("streamwise width of a rounded rectangle")
                     .source("the case"));
  keys.push_back(K::number(at + ".height_m", "m")
                     .derived("size_m")
                     .in(Range::positive())
                     .doc("height of a rounded rectangle")
                     .source("the case"));
  keys.push_back(K::number(at + ".corner_radius_m", "m")
                     .derived("0.1 × min(width_m, height_m)")
                     .in(Range::non_negative())
                     .doc("corner radius of a rounded rectangle, at most half the smaller side")
                     .source("assumed"));
  keys.push_back(K::integer(at + ".points_per_corner")
                     .def(8)
                     .in(2, 1000)
                     .doc("outline points on each rounded corner")
                     .source("numerical choice"));
  keys.push_back(K::string(at + ".polygon_csv", "path")
                     .required("with body = \"polygon\"")
                     .doc("CSV of the outline's points, relative to the case file")
                     .source("the case"));
  keys.push_back(K::integer(at + ".cells_around")
                     .def(b.cells_around)
                     .in(8, 100000)
                     .doc("O-grid cells around the body")
                     .source("numerical choice"));
  keys.push_back(K::integer(at + ".cells_radial")
                     .def(b.cells_radial)
                     .in(4, 100000)
                     .doc("O-grid cells from the wall outwards")
                     .source("numerical choice"));
  keys.push_back(K::number(at + ".first_cell_yplus")
                     .optional("first_cell_height_m sets the first cell")
                     .in(Range::positive())
                     .doc("the first cell's y+ estimated from a flat-plate skin friction; not with first_cell_height_m")
                     .source("turbulent flat plate, C_f = 0.026 Re^(-1/7) (White, Fluid Mechanics)"));
  keys.push_back(K::number(at + ".first_cell_height_m", "m")
                     .derived("1e-3 × size_m")
                     .in(Range::positive())
                     .doc("wall-normal height of the first cell")
                     .source("numerical choice"));
  keys.push_back(K::number(at + ".outer_radius_m", "m")
                     .derived("20 × size_m")
                     .in(Range::positive())
                     .doc("radius of the O-grid's outer side (> size_m)")
                     .source("numerical choice"));
}

// One body's prescribed motion: the keys of [motion] and of each [[motion.component]].
void add_prescribed_keys(std::vector<KeySpec>& keys, const std::string& at) {
  keys.push_back(K::numbers(at + ".amplitude_m", "m", 2, "expected [A_x, A_y] in m")
                     .def(std::vector<double>{0.0, 0.0})
                     .doc("type = \"harmonic\": x = A sin(2 pi f t + phase)")
                     .source("the case"));
  keys.push_back(K::number(at + ".frequency_Hz", "Hz")
                     .required("with type = \"harmonic\"")
                     .in(Range::positive())
                     .doc("type = \"harmonic\": the frequency f")
                     .source("the case"));
  keys.push_back(K::numbers(at + ".phase_deg", "deg", 2, "expected [phase_x, phase_y] in degrees")
                     .derived("[0, 0]")
                     .doc("type = \"harmonic\": the phases of x and y")
                     .source("the case"));
  keys.push_back(K::numbers(at + ".velocity_mps", "m/s", 2, "expected [u, v] in m/s")
                     .required("with type = \"constant_velocity\"")
                     .doc("type = \"constant_velocity\": the body's velocity")
                     .source("the case"));
  keys.push_back(K::number(at + ".time_offset_s", "s")
                     .def(0.0)
                     .doc("type = \"table\": the table's time at the run's t = 0 (> 0 replays a later part of it; < 0 "
                          "starts it later, its first row held until then)")
                     .source("the case"));
  keys.push_back(K::string(at + ".file", "path")
                     .required("with type = \"table\"")
                     .doc("type = \"table\": CSV of time_s, y_m [, x_m, u_mps, v_mps] (or y_<body>_m, ...), e.g. a "
                          "run's timeseries/motion.csv; relative to the case file")
                     .source("the case"));
}

// [flow]: the free stream, the fluid and the turbulence model.
void add_flow_keys(std::vector<KeySpec>& keys, const HifiCase& hc) {
  append(keys, {
      K::table("flow").doc("The free stream along +x, the fluid and the turbulence model."),
      K::number("flow.speed_mps", "m/s").def(hc.speed_mps).in(Range::positive()).doc("free-stream speed U").source(
          "convention (unit speed)"),
      K::number("flow.density_kg_per_m3", "kg/m^3")
          .def(hc.density_kg_per_m3)
          .in(Range::positive())
          .doc("density rho (forces in N/m)")
          .source("ISA sea-level air"),
      K::number("flow.reference_length_m", "m")
          .derived("the body's size_m (the first [[grid.component]]'s; 1 with grid.type = \"blocks\")")
          .in(Range::positive())
          .doc("D of the force coefficients and of the Reynolds and Strouhal numbers")
          .source("convention"),
      K::number("flow.reynolds_number")
          .optional("viscosity_m2ps sets nu")
          .in(Range::positive())
          .doc("Re = U D / nu, which sets nu; not with viscosity_m2ps")
          .source("the case"),
      K::number("flow.viscosity_m2ps", "m^2/s")
          .def(1.5e-5)
          .in(Range::positive())
          .doc("kinematic viscosity nu (without reynolds_number)")
          .source("air at 15 °C"),
      K::choice<TurbulenceModel>("flow.turbulence")
          .def(TurbulenceModel::kSst)
          .doc("\"sst\": URANS with Menter's SST k-omega; \"laminar\": no turbulence model")
          .source("Menter 1994"),
      K::number("flow.turbulence_intensity")
          .def(hc.turbulence_intensity)
          .in(Range::positive())
          .doc("inflow turbulence intensity (SST)")
          .source("assumed (a low-turbulence free stream)"),
      K::number("flow.turbulence_length_scale_m", "m")
          .derived("0.1 × reference_length_m")
          .in(Range::positive())
          .doc("inflow turbulence length scale (SST)")
          .source("assumed"),
      K::number("flow.start_cross_flow")
          .def(hc.start_cross_flow)
          .in(Range::between(-0.5, 0.5))
          .doc("v = start_cross_flow × U in the initial field: an asymmetric start, so that shedding sets in early")
          .source("numerical choice"),
  });
}

// [grid]: the body's O-grid, the overset body grids ([[grid.component]]) and the Cartesian blocks.
void add_grid_keys(std::vector<KeySpec>& keys) {
  append(keys, {
      K::table("grid").doc("The grid: one body-fitted O-grid, Cartesian blocks, or body O-grids over a Cartesian "
                           "background (overset)."),
      K::choice<GridType>("grid.type")
          .def(GridType::kOGrid)
          .doc("\"o_grid\": the [grid] body's O-grid to a far field; \"blocks\": the [[grid.block]]s; \"overset\": "
               "the body grids ([grid] or [[grid.component]]) over the [[grid.block]] background")
          .source("convention"),
  });
  add_body_keys(keys, "grid");
  keys.push_back(K::tables("grid.component").doc("grid.type = \"overset\": one body grid per table, its wall patch "
                                                  "named after it; the body keys as in [grid]"));
  keys.push_back(K::string("grid.component[].name").required().doc(
      "the body's name: its wall patch, its forces, [motion] body").source("the case"));
  keys.push_back(K::numbers("grid.component[].centre_m", "m", 2, "expected [x, y] in m")
                     .def(std::vector<double>{0.0, 0.0})
                     .doc("where the body stands at t = 0")
                     .source("the case"));
  keys.push_back(K::integer("grid.component[].priority")
                     .derived("its place in the list, 1, 2, ...")
                     .in(1, 1000)
                     .doc("where body grids overlap, the higher covers the lower (the background is 0)")
                     .source("convention"));
  add_body_keys(keys, "grid.component[]");
  append(keys, {
      K::tables("grid.block").doc("a Cartesian block (grid.type \"blocks\", or the background of \"overset\")"),
      K::numbers("grid.block[].x_m", "m", 2, "expected [x0, x1] with x1 > x0").required().doc("x extent").source(
          "the case"),
      K::numbers("grid.block[].y_m", "m", 2, "expected [y0, y1] with y1 > y0").required().doc("y extent").source(
          "the case"),
      K::numbers("grid.block[].cells", "", 2, "expected [ni, nj]")
          .required()
          .in(Range::at_least(1))
          .doc("cells along x and y")
          .source("numerical choice"),
      K::strings("grid.block[].patches", 4,
                 "expected 4 names: i-min, i-max, j-min, j-max (\"\" joins a coincident block side)")
          .def(std::vector<std::string>{"inlet", "outlet", "slip", "slip"})
          .doc("patch names of the sides i-min, i-max, j-min, j-max; \"\" joins a coincident block side")
          .source("convention"),
      K::string("grid.block[].name").derived("block0, block1, ...").doc("the block's name").source("convention"),
      K::number("grid.block[].x_cluster_m", "m")
          .optional("uniform spacing in x")
          .doc("x where the x spacing is finest")
          .source("the case"),
      K::number("grid.block[].x_min_spacing_m", "m")
          .required("with x_cluster_m")
          .in(Range::positive())
          .doc("the finest x spacing, at x_cluster_m")
          .source("numerical choice"),
      K::number("grid.block[].y_cluster_m", "m")
          .optional("uniform spacing in y")
          .doc("y where the y spacing is finest")
          .source("the case"),
      K::number("grid.block[].y_min_spacing_m", "m")
          .required("with y_cluster_m")
          .in(Range::positive())
          .doc("the finest y spacing, at y_cluster_m")
          .source("numerical choice"),
  });
}

// [boundary]: the condition of each patch.
void add_boundary_keys(std::vector<KeySpec>& keys) {
  append(keys, {
      K::table("boundary").doc("Boundary conditions per patch. Defaults: an O-grid's body is a wall and its "
                               "farfield a far field; an overset body a wall (the component grids' outer sides "
                               "take the background's flow). case.resolved.toml lists every patch in effect."),
      K::table("boundary.<patch>").doc("the condition of the patch of that name"),
      K::choice<BoundaryType>("boundary.<patch>.type")
          .derived("\"wall\"; \"farfield\" for an O-grid's farfield patch")
          .doc("\"inlet\": U fixed; \"outlet\": p fixed; \"wall\": no slip; \"slip\": U.n = 0; \"farfield\": inflow "
               "faces as an inlet, outflow faces as an outlet")
          .source("convention"),
      K::numbers("boundary.<patch>.velocity_mps", "m/s", 2, "expected [u, v] in m/s")
          .derived("[0, 0] for a wall, [flow.speed_mps, 0] for an inlet or far field")
          .doc("the velocity of an inlet, wall or far field")
          .source("convention"),
      K::number("boundary.<patch>.pressure_m2ps2", "m^2/s^2")
          .def(0.0)
          .doc("kinematic pressure p/rho of an outlet")
          .source("convention"),
  });
}

// [motion]: how the body grids move, one body's motion or one per [[motion.component]].
void add_motion_keys(std::vector<KeySpec>& keys) {
  append(keys, {
      K::table("motion").doc("How the body grids move (grid.type = \"overset\" only)."),
      K::choice<MotionType>("motion.type")
          .def(MotionType::kFixed)
          .doc("one body: \"harmonic\", \"constant_velocity\", \"table\" or \"spring\" ([structure], [coupling]); "
               "\"prescribed\": a [[motion.component]] per body; \"pantograph\": the pcs pantograph moves two bodies")
          .source("convention"),
      K::string("motion.body")
          .derived("the first body grid's name")
          .doc("the body that moves (one-body types)")
          .source("the case"),
      K::number("motion.start_s", "s")
          .def(0.0)
          .in(Range::non_negative())
          .doc("\"spring\", \"pantograph\": bodies held until then (the flow's spin-up); below solver.end_time_s")
          .source("numerical choice"),
      K::strings("motion.bodies", 2, "expected two different [[grid.component]] names: [contact strip, pan head]")
          .def(std::vector<std::string>{"contact_strip", "pan_head"})
          .doc("\"pantograph\": the grid components of the contact strip and the pan head")
          .source("convention"),
  });
  add_prescribed_keys(keys, "motion");
  keys.push_back(K::tables("motion.component")
                     .doc("type = \"prescribed\": one body's motion per table; bodies not listed stay"));
  keys.push_back(K::string("motion.component[].body").required().doc("the [[grid.component]] it moves").source(
      "the case"));
  keys.push_back(K::choice<PrescribedComponentMotion::Kind>("motion.component[].type")
                     .def(PrescribedComponentMotion::Kind::kFixed)
                     .doc("the body's motion, with the keys of [motion] for that type")
                     .source("convention"));
  add_prescribed_keys(keys, "motion.component[]");
}

// [structure]: the body on springs and dampers of motion "spring".
void add_structure_keys(std::vector<KeySpec>& keys) {
  append(keys, {
      K::table("structure").doc("motion \"spring\": the body on springs and dampers per unit span (Newmark, average "
                                "acceleration)."),
      K::number("structure.added_mass_coefficient")
          .def(1.0)
          .in(Range::non_negative())
          .doc("C_a of the added mass C_a rho pi D^2/4 in the natural frequency that the summary's "
               "response.frequency_ratio divides by")
          .source("potential flow, circular cylinder (C_a = 1; Chang 2010 reports f_n in water)"),
      K::string("structure.name").def(SpringMassDamperConfig{}.name).doc("the structure's name").source("convention"),
      K::strings("structure.dofs")
          .def(std::vector<std::string>{"y"})
          .doc("the free directions, \"x\" and/or \"y\"; the others are held")
          .source("convention"),
      K::number("structure.mass_kg_per_m", "kg/m")
          .required()
          .in(Range::positive())
          .doc("structural mass per unit span")
          .source("the case"),
      K::numbers("structure.stiffness_N_per_m2", "N/m^2", 2, "expected two numbers (x, y)")
          .required()
          .in(Range::non_negative())
          .doc("k_x, k_y per unit span")
          .source("the case"),
      K::numbers("structure.damping_Ns_per_m2", "N s/m^2", 2, "expected two numbers (x, y)")
          .def(std::vector<double>{0.0, 0.0})
          .in(Range::non_negative())
          .doc("c_x, c_y per unit span")
          .source("the case"),
      K::numbers("structure.initial_displacement_m", "m", 2, "expected two numbers (x, y)")
          .def(std::vector<double>{0.0, 0.0})
          .doc("displacement at release")
          .source("convention"),
      K::numbers("structure.initial_velocity_mps", "m/s", 2, "expected two numbers (x, y)")
          .def(std::vector<double>{0.0, 0.0})
          .doc("velocity at release")
          .source("convention"),
  });
}

// [coupling]: the sub-iterations between flow and structure in each step.
void add_coupling_keys(std::vector<KeySpec>& keys, const CouplingConfig& coupling) {
  append(keys, {
      K::table("coupling").doc("motion \"spring\" or \"pantograph\": the sub-iterations between flow and structure "
                               "in each step (docs/coupling.md)."),
      K::integer("coupling.max_iterations")
          .def(coupling.max_iterations)
          .in(1, 1000)
          .doc("flow solves per step; 1 = explicit (staggered) coupling")
          .source("numerical choice"),
      K::number("coupling.tolerance_m", "m")
          .def(coupling.tolerance_m)
          .in(Range::non_negative())
          .doc("absolute part of the convergence test on the interface displacement residual")
          .source("numerical choice"),
      K::number("coupling.relative_tolerance")
          .def(coupling.relative_tolerance)
          .in(Range::non_negative())
          .doc("part relative to the step's displacement")
          .source("numerical choice"),
      K::number("coupling.acceleration_tolerance_mps2", "m/s^2")
          .def(coupling.acceleration_tolerance_mps2)
          .in(Range::non_negative())
          .doc("part that bounds the acceleration error, × dt^2/4 (hifi/coupling/coupling.h)")
          .source("numerical choice"),
      K::choice<CouplingRelaxation>("coupling.relaxation")
          .def(CouplingRelaxation::kAitken)
          .doc("\"aitken\": dynamic relaxation; \"constant\": under-relaxation with initial_omega")
          .source("Irons & Tuck 1969; Küttler & Wall 2008"),
      K::number("coupling.initial_omega")
          .def(coupling.initial_omega)
          .in({0, 2, true, false})
          .doc("omega of the first sub-iteration of the first step")
          .source("Küttler & Wall 2008"),
      K::number("coupling.max_first_omega")
          .def(coupling.max_first_omega)
          .in({0, 2, true, false})
          .doc("bound on |omega| of the first sub-iteration of later steps")
          .source("Küttler & Wall 2008 §4 (Kratos CoSimulation: 0.45)"),
      K::number("coupling.max_omega")
          .def(coupling.max_omega)
          .in({0, 10, true, false})
          .doc("bound on |omega| of every sub-iteration")
          .source("numerical choice"),
  });
}

// [pantograph_coupling]: the spans of motion "pantograph" that turn section forces into loads.
void add_pantograph_coupling_keys(std::vector<KeySpec>& keys, const PantographStructureConfig& spans) {
  append(keys, {
      K::table("pantograph_coupling").doc("motion \"pantograph\": the spans that turn the 2D section forces into the "
                                          "lumped masses' loads (hifi/coupling/coupling.h)."),
      K::number("pantograph_coupling.contact_strip_span_m", "m")
          .def(spans.contact_strip_span_m)
          .in(Range::positive())
          .doc("length of the contact strip: F_strip = f_y × span")
          .source("assumed: a carbon strip between the horns of a 1950 mm pan head"),
      K::number("pantograph_coupling.pan_head_span_m", "m")
          .def(spans.pan_head_span_m)
          .in(Range::positive())
          .doc("lateral width of the pan head")
          .source("paper §2.1 (envelope 1.94 m wide)"),
      K::string("pantograph_coupling.contact_strip_mass")
          .def(spans.contact_strip_mass)
          .doc("the lumped mass the strip's section follows")
          .source("paper Table 1 (mass names)"),
      K::string("pantograph_coupling.pan_head_mass")
          .def(spans.pan_head_mass)
          .doc("the lumped mass the pan head's section follows")
          .source("paper Table 1 (mass names)"),
      K::numbers("pantograph_coupling.other_forces_N", "N")
          .def(std::vector<double>{})
          .doc("constant loads per lumped mass added to the CFD ones, e.g. a 3D run's frame lift; [] for none")
          .source("the case"),
  });
}

// [solver]: the time stepping and the flow solver's settings.
void add_solver_keys(std::vector<KeySpec>& keys, const HifiCase& hc) {
  append(keys, {
      K::table("solver").doc("Time stepping (BDF2, PISO/PIMPLE), the pressure solver, and when to stop."),
      K::number("solver.time_step_s", "s").def(hc.flow.dt_s).in(Range::positive()).doc("flow time step").source(
          "numerical choice"),
      K::number("solver.end_time_s", "s").def(hc.end_time_s).in(Range::positive()).doc("simulated time").source(
          "the case"),
      K::number("solver.spin_up_s", "s")
          .def(hc.spin_up_s)
          .in(Range::non_negative())
          .doc("statistics start here; below end_time_s")
          .source("the case"),
      K::integer("solver.correctors")
          .def(hc.flow.correctors)
          .in(1, 20)
          .doc("PISO pressure correctors per outer iteration")
          .source("Issa 1986 (two correctors)"),
      K::integer("solver.outer_correctors")
          .def(hc.flow.outer_correctors)
          .in(1, 20)
          .doc("PIMPLE outer iterations per step (1: PISO)")
          .source("numerical choice"),
      K::boolean("solver.momentum_predictor")
          .def(hc.flow.momentum_predictor)
          .doc("solve the momentum equation before the pressure correctors")
          .source("numerical choice"),
      K::choice<ExplicitTerms>("solver.explicit_terms")
          .def(ExplicitTerms::kExtrapolated)
          .doc("the convecting flux and explicit terms: second-order extrapolated in time, or lagged a step")
          .source("numerical choice"),
      K::choice<ConvectionScheme>("solver.convection")
          .def(ConvectionScheme::kLinearUpwind)
          .doc("convection scheme")
          .source("numerical choice (second-order, bounded enough)"),
      K::number("solver.pressure_tolerance")
          .def(1e-6)
          .in({0, 1, true, true})
          .doc("relative residual of the final pressure solve of a step")
          .source("numerical choice"),
      K::number("solver.pressure_tolerance_nonfinal")
          .def(1e-2)
          .in({0, 1, true, true})
          .doc("relative residual of the other pressure solves")
          .source("numerical choice"),
      K::choice<PressurePreconditioner>("solver.pressure_preconditioner")
          .def(PressurePreconditioner::kAggregationMultigrid)
          .doc("the pressure solver's preconditioner: the aggregation multigrid (docs/overset.md)")
          .source("numerical choice"),
      K::choice<MultigridCycle>("solver.pressure_multigrid_cycle")
          .def(MultigridCycle::kK)
          .doc("the multigrid's cycle")
          .source("docs/PERFORMANCE.md"),
      K::choice<MultigridAggregation>("solver.pressure_aggregation")
          .derived("\"strongest\" with grid.type = \"overset\", else \"compact\"")
          .doc("the multigrid's aggregates")
          .source("docs/PERFORMANCE.md (measured per grid type)"),
      K::choice<MultigridMatching>("solver.pressure_matching")
          .def(MultigridMatching::kDominant)
          .doc("the multigrid's pairing: locally dominant pairs, or greedy in index order")
          .source("docs/PERFORMANCE.md (7 % fewer iterations)"),
      K::boolean("solver.fringe_mass_correction")
          .def(hc.flow.fringe_mass_correction)
          .doc("overset: correct the mass flux through the fringe")
          .source("numerical choice"),
      K::number("solver.max_courant")
          .def(hc.max_courant)
          .in(Range::positive())
          .doc("a step above this Courant number is treated as diverging")
          .source("numerical choice"),
      K::integer("solver.threads")
          .def(hc.threads)
          .in(1, 256)
          .doc("OpenMP threads (results do not depend on it)")
          .source("convention"),
  });
}

// [output]: what a run writes, and the checkpoint it continues from.
void add_output_keys(std::vector<KeySpec>& keys, const HifiCase& hc) {
  append(keys, {
      K::table("output").doc("What the run writes, and a restart."),
      K::integer("output.fields_every").def(hc.fields_every).in(0, 100000000).doc(
          "steps between ParaView fields (0: only the last)").source("convention"),
      K::integer("output.snapshots_every").def(hc.snapshots_every).in(0, 100000000).doc(
          "steps between POD snapshots (0: none)").source("convention"),
      K::integer("output.checkpoint_every").def(hc.checkpoint_every).in(0, 100000000).doc(
          "steps between checkpoints (0: only the last)").source("convention"),
      K::integer("output.keep_checkpoints").def(hc.keep_checkpoints).in(1, 1000).doc(
          "checkpoints kept, the newest").source("convention"),
      K::integer("output.sampled_every").def(hc.sampled_every).in(0, 100000000).doc(
          "steps between composite sampled fields on a fixed raster, RUN/sampled/*.vti (0: none)").source(
          "convention"),
      K::numbers("output.sampled_window_m", "m", 4, "expected [x0, x1, y0, y1] in m with x1 > x0 and y1 > y0")
          .derived("the bodies' bounding box, one reference length upstream, above and below, four downstream")
          .doc("the raster's window x0, x1, y0, y1 in the train frame")
          .source("convention (the near wake)"),
      K::numbers("output.sampled_points", "", 2, "expected [nx, ny]: two whole numbers of raster points")
          .derived("the window at a spacing of reference_length_m / 10")
          .in(Range::between(2, 100000))
          .doc("raster points along x and y (finer for images and movies; the default keeps a frame under a "
               "tenth of a cell snapshot of the studies' grids)")
          .source("convention"),
      K::string("output.restart", "path")
          .def("")
          .doc("a checkpoint to continue from, \"latest\" (the newest in RUN), or \"\" to start from rest")
          .source("the case"),
  });
}

// The sections in the order of the readers (the reference docs/case_reference.md keeps it).
std::vector<KeySpec> make_keys() {
  const CouplingConfig coupling;
  const PantographStructureConfig spans;
  const HifiCase hc;
  std::vector<KeySpec> keys;
  add_flow_keys(keys, hc);
  add_grid_keys(keys);
  add_boundary_keys(keys);
  add_motion_keys(keys);
  add_structure_keys(keys);
  add_coupling_keys(keys, coupling);
  add_pantograph_coupling_keys(keys, spans);
  add_solver_keys(keys, hc);
  add_output_keys(keys, hc);
  for (KeySpec& k : keys) k.case_kinds = kHifiCases;
  return keys;
}

}  // namespace

const std::vector<KeySpec>& case_keys() {
  static const std::vector<KeySpec> keys = make_keys();
  return keys;
}

}  // namespace panto::hifi
