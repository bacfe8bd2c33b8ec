// panto — the command line. Only this file (and tests) catch exceptions.
#include <iostream>

#include <CLI/CLI.hpp>

#include "app/run_case.h"
#include "core/error.h"
#include "render/run_products.h"

namespace {

constexpr const char* kDescription = R"(panto: flow-induced vibration of high-speed pantograph-catenary systems.

A case is a TOML file. `panto run CASE --out RUN` runs it and writes the run directory:
  RUN/case.resolved.toml   every value in effect, defaults included
  RUN/summary.json         headline results (keys documented in docs/summary_keys.md)
  RUN/log.txt              what the terminal showed
  RUN/timeseries/pcs.csv   time histories, units in the header
  RUN/points/NNN/, RUN/sweep.csv   one full run per point of a sweep
`panto render RUN` writes RUN/images/*.png; `panto report RUN` writes RUN/report.html.
Exit code 0 on success; otherwise one line saying why, and what was written is kept.)";

constexpr const char* kRunHelp = R"(Run a case file into a run directory.

Case file sections (every key has a default except where noted; unknown keys are errors):
  [case]        name = "my_case", kind = "pcs"
  [pantograph]  preset = "li2025_table1" | "pombo2012" | "en50318" | "custom"
                masses_kg, stiffness_N_per_m, damping_Ns_per_m = [...]  (bottom to top)
                pan_head_mass_kg, pan_head_stiffness_N_per_m             (override the head)
                uplift = "target" (mean contact force 0.00097 v^2 + 70 N) | "given" (uplift_N)
  [catenary]    k0_N_per_m = 82300, k_coefficients = [k1..k5] (paper Eq. 8),
                span_m, dropper_spacing_m or dropper_positions_m, stiffness_span_m (L),
                stiffness_dropper_spacing_m (L1), wire_density_kg_per_m, wire_tension_N
  [run]         speed_kmh, time_step_s = 1e-4, substeps, newmark_beta = 0.25,
                newmark_gamma = 0.5, window_unit = "period" | "span", run_in = 1,
                evaluation = 2, output_stride = 10
  [statistics]  lowpass_Hz = 20, contact_force_band_Hz = [0.5, 50], contact_point_band_Hz
  [aero]        model = "none" | "constant" (forces_N = [...]) |
                "table" (file = "forces.csv", time_column = "time_s",
                         columns = { pan_head = "lift_head_N" }, scale, repeat)
  [frame_aero]  model = "none" | "quasi_steady": lower-arm and upper-frame lift of tubes in
                cross-flow (lower_arm_diameter_m = 0.08, upper_frame_diameter_m = 0.06,
                normal_drag_coefficient = 1.2, density_kg_per_m3 = 1.225), added to [aero]
                and, in a CFD case with motion "pantograph", to the CFD loads
  [sweep]       mode = "grid" | "zip";  [[sweep.parameter]] key = "pantograph.pan_head_mass_kg",
                values = [6.5, 7.5] or start/stop/count; points run in parallel
  [compare]     reference_csv = "reference.csv"  (columns "<source>/<summary key>")

CFD cases (kind = "hifi"; the studies/*/case.toml files are worked examples):
  [flow]        speed_mps, density_kg_per_m3, reynolds_number or viscosity_m2ps,
                turbulence = "laminar" | "sst", turbulence_intensity, start_cross_flow
  [grid]        type = "o_grid" | "blocks" | "overset", body = "square" | "circle" |
                "rounded_rectangle" | "polygon" (polygon_csv),
                size_m, cells_around, cells_radial, first_cell_height_m, outer_radius_m;
                [[grid.block]] backgrounds, [[grid.component]] several bodies;
                [boundary.<patch>] type = "inlet" | "outlet" | "wall" | "slip" | "farfield"
  [motion]      (overset) type = "fixed" | "harmonic" (amplitude_m = [Ax, Ay], frequency_Hz)
                | "constant_velocity" (velocity_mps) | "table" (file = a CSV of time_s, y_m
                [, x_m, u_mps, v_mps], e.g. a run's timeseries/motion.csv)
                | "spring" ([structure], [coupling]) | "pantograph" ([pantograph_coupling]:
                contact_strip_span_m, pan_head_span_m; and the pcs sections above)
  [solver]      time_step_s, end_time_s, spin_up_s, correctors, outer_correctors,
                explicit_terms = "extrapolated" | "lagged", convection, max_courant,
                pressure_aggregation = "compact" (single grids' default) | "strongest"
                (overset grids' default), pressure_matching = "dominant" (default) |
                "greedy" (the multigrid's pairs; docs/PERFORMANCE.md)
  [output]      fields_every, checkpoint_every, restart = "latest" | path

Example (the Table 1 pantograph at 250 km/h):
  [case]
  name = "table1_250"
  [pantograph]
  preset = "li2025_table1"
  [catenary]
  k0_N_per_m = 8230
  span_m = 50
  dropper_spacing_m = 8
  [run]
  speed_kmh = 250

  panto run case.toml --out runs/table1_250 --set run.speed_kmh=300)";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "panto"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "panto 0.1.0");

  auto* run = app.add_subcommand("run", kRunHelp);
  std::string case_file, out_dir;
  panto::app::RunOptions opt;
  run->add_option("case", case_file, "case file (TOML)")->required()->check(CLI::ExistingFile);
  run->add_option("--out,-o", out_dir, "run directory to write (created)")->required();
  run->add_option("--set,-s", opt.overrides,
                  "override a case value, e.g. --set run.speed_kmh=350 (repeatable)");
  run->add_option("--jobs,-j", opt.jobs, "parallel sweep points (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--quiet,-q", opt.quiet, "no terminal output (log.txt is still written)");

  auto* render = app.add_subcommand(
      "render", "Write the images a run calls for into RUN/images/ (off-screen, no display needed).");
  std::string render_dir;
  render->add_option("run", render_dir, "run directory written by `panto run`")
      ->required()->check(CLI::ExistingDirectory);
  auto* report = app.add_subcommand(
      "report", "Write RUN/report.html: case, summary tables, EN checks, images; self-contained.");
  std::string report_dir;
  report->add_option("run", report_dir, "run directory written by `panto run`")
      ->required()->check(CLI::ExistingDirectory);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (*run) panto::app::run_case_file(case_file, out_dir, opt);
    if (*render)
      for (const auto& image : panto::render::render_run(render_dir)) std::cout << image.string() << "\n";
    if (*report) std::cout << panto::render::write_report(report_dir).string() << "\n";
    return 0;
  } catch (const panto::InputError& e) {
    std::cerr << "panto: error: " << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "panto: failed: " << e.what() << std::endl;
    return 1;
  }
}
