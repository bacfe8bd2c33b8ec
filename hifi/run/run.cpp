#include "hifi/run/run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/progress.h"
#include "core/signal.h"
#include "hifi/run/case_grid.h"
#include "hifi/run/checkpoint.h"
#include "hifi/run/flow_system.h"
#include "hifi/run/motion_driver.h"
#include "hifi/run/recorder.h"

namespace panto::hifi {
namespace fs = std::filesystem;

namespace {

// A pressure solve that misses its tolerance step after step means a diverging run.
constexpr int kMaxUnconvergedSteps = 5;

double rms_about_mean(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return v.empty() ? 0 : std::sqrt(s / double(v.size()));
}

/// forces.<wall>.* and forces_total.* after spin-up from the forces series; returns the
/// Strouhal number of the total lift's dominant frequency.
double force_statistics(const HifiCase& c, const TimeSeries& forces, const std::vector<std::string>& walls,
                        double qdyn, Json& j) {
  const double fs_Hz = 1.0 / c.flow.dt_s, t0 = c.spin_up_s;
  const std::vector<double> t_hist = forces.column_from("time_s", t0), cd = forces.column_from("Cd", t0),
                            cl = forces.column_from("Cl", t0), fx = forces.column_from("Fx_N_per_m", t0),
                            fy = forces.column_from("Fy_N_per_m", t0);
  const double f_shed = t_hist.size() > 16
                            ? dominant_frequency_Hz(cl, fs_Hz, 2.0 / (t_hist.back() - t_hist.front() + c.flow.dt_s), 0.5 * fs_Hz)
                            : 0.0;
  const double strouhal = f_shed * c.reference_length_m / c.speed_mps;
  // per wall patch: drag and lift statistics; the shedding frequency is the total's
  j["forces"] = Json::object();
  for (const auto& w : walls) {
    const std::vector<double> wx = forces.column_from(walls.size() > 1 ? "Fx_" + w + "_N_per_m" : "Fx_N_per_m", t0);
    const std::vector<double> wy = forces.column_from(walls.size() > 1 ? "Fy_" + w + "_N_per_m" : "Fy_N_per_m", t0);
    std::vector<double> cl_w(wy.size());
    for (std::size_t k = 0; k < cl_w.size(); ++k) cl_w[k] = wy[k] / qdyn;
    j["forces"][w] = {{"mean_N", mean(wx)},          {"std_N", std_dev(wx)},
                      {"lift_mean_N", mean(wy)},     {"lift_std_N", std_dev(wy)},
                      {"cd_mean", mean(wx) / qdyn},  {"cl_mean", mean(cl_w)},
                      {"cl_rms", rms_about_mean(cl_w)}, {"strouhal", strouhal},
                      {"shedding_frequency_Hz", f_shed}, {"samples", cl_w.size()}};
  }
  j["forces_total"] = {{"mean_N", mean(fx)},         {"std_N", std_dev(fx)},
                       {"lift_mean_N", mean(fy)},    {"lift_std_N", std_dev(fy)},
                       {"cd_mean", mean(cd)},        {"cl_mean", mean(cl)},
                       {"cl_rms", rms_about_mean(cl)}, {"strouhal", strouhal},
                       {"shedding_frequency_Hz", f_shed}, {"samples", cd.size()}};
  return strouhal;
}

/// summary.json's grid, flow and overset blocks.
void describe_run(const HifiCase& c, const FlowSystem& system, const std::string& motion_kind, Json& j) {
  const Mesh& mesh = system.mesh();
  const BlockQuality& q = system.grid().quality;
  j["grid"] = {{"type", to_string(c.grid_type)}, {"blocks", system.grid().blocks.size()}, {"cells", mesh.n_cells},
               {"max_growth_ratio", q.max_growth_ratio}, {"max_skew_deg", q.max_skew_deg},
               {"max_aspect_ratio", q.max_aspect_ratio}};
  if (c.grid_type == GridType::kOverset) {
    j["grid"]["components"] = Json::array();
    for (const auto& b : c.bodies)
      j["grid"]["components"].push_back({{"name", b.name}, {"body", to_string(b.shape)}, {"cells", b.cells_around * b.cells_radial},
                                         {"first_cell_height_m", b.first_cell_height_m}, {"priority", b.priority}});
  }
  if (c.grid_type == GridType::kOGrid) {
    j["grid"]["cells_around"] = c.bodies.front().cells_around;
    j["grid"]["cells_radial"] = c.bodies.front().cells_radial;
    j["grid"]["first_cell_height_m"] = c.bodies.front().first_cell_height_m;
  }
  j["flow"] = {{"reynolds_number", c.reynolds_number()}, {"speed_mps", c.speed_mps}, {"viscosity_m2ps", c.nu_m2ps},
               {"turbulence", c.sst ? "sst" : "laminar"}};
  if (const OversetAssembly* a = system.assembly())
    j["overset"] = {{"field_cells", a->stats.n_field},
                    {"fringe_cells", a->stats.n_fringe},
                    {"hole_cells", a->stats.n_hole},
                    {"assemblies", system.assemblies()},
                    {"pressure_hierarchy_setups", system.flow().overset_hierarchy_setups()},
                    {"assembly_ms_per_step", 1e3 * system.assembly_s() / std::max(1L, system.assemblies())},
                    {"motion", motion_kind}};
}

/// The run's own time series: forces.csv, motion.csv (when a body moves), overset.csv.
struct RunSeries {
  TimeSeries* forces = nullptr;
  TimeSeries* motion = nullptr;   ///< nullptr: nothing moves
  TimeSeries* overset = nullptr;  ///< nullptr: a single grid
};

RunSeries open_run_series(const HifiCase& c, const FlowSystem& system, const std::vector<std::string>& moving,
                          double qdyn, Recorder& rec) {
  const std::vector<std::string>& walls = system.grid().walls;
  RunSeries out;
  // several walls: each one's force after the totals
  std::vector<std::string> force_columns = {"time_s", "Fx_N_per_m", "Fy_N_per_m", "Cd", "Cl", "max_courant",
                                            "continuity_error_m2ps", "pressure_iterations"};
  if (walls.size() > 1)
    for (const auto& w : walls) {
      force_columns.push_back("Fx_" + w + "_N_per_m");
      force_columns.push_back("Fy_" + w + "_N_per_m");
    }
  std::string body_names;
  for (const auto& b : c.bodies) body_names += (body_names.empty() ? "" : ", ") + b.name + " (" + to_string(b.shape) + ")";
  out.forces = &rec.open("forces", force_columns,
                                {{"body", c.bodies.size() == 1 ? to_string(c.bodies.front().shape) : body_names},
                                 {"reference_length_m", format_value(c.reference_length_m)},
                                 {"dynamic_pressure_times_length_N_per_m", format_value(qdyn)}});
  // motion.csv: per moving component (names suffixed when there are several), then the coupling
  if (!moving.empty()) {
    std::vector<std::string> cols{"time_s"};
    std::string list;
    for (const auto& name : moving) {
      list += (list.empty() ? "" : ", ") + name;
      for (const char* q : {"x_m", "y_m", "u_mps", "v_mps", "Fx_N_per_m", "Fy_N_per_m"}) {
        std::string col = q;
        if (moving.size() > 1) col.insert(col.find('_'), "_" + name);
        cols.push_back(col);
      }
    }
    cols.push_back("coupling_iterations");
    cols.push_back("interface_residual_m");
    out.motion = &rec.open("motion", cols, {{"component", list}});
  }
  // per step: the cells that changed type and the fringe mass defect of each component grid
  if (const OversetAssembler* as = system.assembler()) {
    std::vector<std::string> cols{"time_s", "cells_changed_type"};
    for (const auto& comp : as->components())
      for (const char* q : {"mass_defect_", "fringe_flux_"}) cols.push_back(q + comp.name + "_m2ps");
    for (const auto& comp : as->components()) cols.push_back("fringe_pressure_offset_" + comp.name + "_m2ps2");
    out.overset = &rec.open(
        "overset", cols,
        {{"mass_defect", "net flux out of a component's field cells into its receptors and holes after the last "
                         "corrector, m^2/s per unit span"},
         {"fringe_flux", "sum of |flux| over those faces, m^2/s per unit span"},
         {"fringe_pressure_offset", "the kinematic pressure offset of the component's receptors that removed "
                                    "its defect, m^2/s^2 (0: not corrected)"}});
  }
  return out;
}

/// The checkpoint a continued run starts from (none: a default one, step 0), the flow and the
/// motion's state read from it. "latest" with none yet, as of a run killed before its first,
/// starts from rest.
Checkpoint read_restart(const HifiCase& c, const fs::path& dir, FlowSystem& system, MotionDriver& driver, Log& log) {
  Checkpoint restart;
  const bool none_yet = c.restart == "latest" && [&] {
    std::error_code ec;
    if (!fs::is_directory(dir / "checkpoint", ec)) return true;
    for (const auto& e : fs::directory_iterator(dir / "checkpoint"))
      if (e.path().extension() == ".bin") return false;
    return true;
  }();
  if (none_yet) log.info("restart: no checkpoint in " + (dir / "checkpoint").string() + " yet: the run starts from rest");
  if (!c.restart.empty() && !none_yet) {
    const fs::path cp = c.restart == "latest" ? latest_checkpoint(dir) : fs::path(c.restart);
    restart = read_checkpoint(cp, system.flow(), system.sst());
    const std::string& state = restart.record("driver");
    if (state.empty() && driver.kind() != "fixed")
      throw InputError("output.restart", "\"" + cp.string() + "\"", "a checkpoint with the motion's state (this one has none)");
    std::istringstream in(state);
    try {
      driver.load(in);
    } catch (const std::runtime_error& e) {
      throw InputError("output.restart", "\"" + cp.string() + "\"", std::string("a checkpoint of this case: ") + e.what());
    }
    log.info("restart from " + cp.string() + " at step " + std::to_string(restart.step) + ", t = " +
             format_value(system.flow().time_s()) + " s");
  }
  return restart;
}

/// motion.csv's row of a step that moved the bodies: per body its displacement, velocity and
/// force, then the coupling's sub-iterations and interface residual.
void write_motion_row(TimeSeries& motion, double t, const DriverStep& d) {
  std::vector<double> row{t};
  for (std::size_t i = 0; i < d.motion.size(); ++i) {
    const ComponentMotion& m = d.motion[i];
    for (double v : {m.displacement_m.x(), m.displacement_m.y(), m.velocity_mps.x(), m.velocity_mps.y(),
                     d.forces[i].x(), d.forces[i].y()})
      row.push_back(v);
  }
  row.push_back(double(d.coupling_iterations));
  row.push_back(d.interface_residual_m);
  motion.row(row);
}

/// Why the run stops after step report `r` (empty: it goes on): the flow system's failure, or
/// a non-finite field, a pressure solve unconverged for too many steps, a Courant number above
/// the case's limit.
std::string step_failure(const HifiCase& c, const std::string& system_failure, const StepReport& r, int unconverged) {
  if (!r.finite) return "non-finite velocity or pressure";
  if (unconverged >= kMaxUnconvergedSteps)
    return "the pressure solve has not converged for " + std::to_string(unconverged) +
           " steps (last relative residual " + format_value(r.pressure_residual) + ")";
  if (r.max_courant > c.max_courant)
    return "Courant number " + format_value(r.max_courant) + " above solver.max_courant = " + format_value(c.max_courant);
  return system_failure;
}

/// overset.csv's row: the cells that changed type, per component its fringe mass defect and
/// fringe flux, then per component its receptor pressure offset.
void write_overset_row(TimeSeries& overset, double t, const StepReport& r, std::size_t components) {
  std::vector<double> row{t, double(r.cells_changed_type)};
  for (std::size_t k = 0; k < components; ++k) {
    row.push_back(r.fringe_mass_defect_m2ps.at(k));
    row.push_back(r.fringe_flux_m2ps.at(k));
  }
  for (std::size_t k = 0; k < components; ++k)
    row.push_back(k < r.fringe_pressure_offset_m2ps2.size() ? r.fringe_pressure_offset_m2ps2[k] : 0.0);
  overset.row(row);
}

/// forces.csv's row: the total force and its coefficients, the step's Courant number,
/// continuity error and pressure iterations, and with several walls each wall's force.
void write_forces_row(TimeSeries& forces, double t, const FlowSystem& system, const std::vector<std::string>& walls,
                      double qdyn, const StepReport& r) {
  Eigen::Vector2d Ft = Eigen::Vector2d::Zero();
  std::vector<double> per_wall;
  for (const auto& w : walls) {
    const Eigen::Vector2d Fw = system.force(w);
    Ft += Fw;
    if (walls.size() > 1) {
      per_wall.push_back(Fw.x());
      per_wall.push_back(Fw.y());
    }
  }
  std::vector<double> row = {t, Ft.x(), Ft.y(), Ft.x() / qdyn, Ft.y() / qdyn, r.max_courant, r.continuity_error,
                             double(r.pressure_iterations)};
  row.insert(row.end(), per_wall.begin(), per_wall.end());
  forces.row(row);
}

}  // namespace

std::string FlowRunSummary::brief() const {
  if (status == FlowRunStatus::kInterrupted) return "interrupted at " + message;
  if (!ok()) return "diverged at " + message;
  char b[160];
  std::snprintf(b, sizeof b, "ok: %ld steps to t = %.6g s in %.3g s", steps, simulated_s, wall_s);
  return b;
}

FlowRunSummary run_flow(const HifiCase& c, const fs::path& dir, const FlowRunOptions& opt) {
  Log terminal;
  Log& log = opt.log ? *opt.log : terminal;
  char line[256];

  // ---- grid and solvers
  CaseGrid grid = build_case_grid(c);
  for (const auto& l : grid.log_lines) log.info(l);
  std::snprintf(line, sizeof line, "flow: U = %.4g m/s, Re = %.4g, %s, dt = %.3g s, %d steps", c.speed_mps,
                c.reynolds_number(), c.sst ? "SST k-omega" : "laminar", c.flow.dt_s, c.steps());
  log.info(line);
  FlowSystem system(c, std::move(grid));
  const std::unique_ptr<MotionDriver> driver = make_motion_driver(c);
  const std::vector<std::string>& walls = system.grid().walls;

  // ---- a continued run
  const Checkpoint restart = read_restart(c, dir, system, *driver, log);
  const long step0 = restart.step;
  driver->start(system);
  if (!system.failure().empty()) throw InputError("grid", "overset", system.failure());
  if (const OversetAssembly* a = system.assembly()) {
    std::snprintf(line, sizeof line, "overset: %d field, %d fringe, %d hole cells; motion %s", a->stats.n_field,
                  a->stats.n_fringe, a->stats.n_hole, driver->kind().c_str());
    log.info(line);
  }

  // ---- time series
  Recorder rec(dir, step0, system.flow().time_s(), c.flow.dt_s);
  rec.load(restart.record("recorder"));
  const double qdyn = 0.5 * c.density_kg_per_m3 * c.speed_mps * c.speed_mps * c.reference_length_m;
  const RunSeries series = open_run_series(c, system, driver->moving(), qdyn, rec);
  TimeSeries& forces = *series.forces;
  TimeSeries* motion = series.motion;
  TimeSeries* overset = series.overset;
  driver->open_series(rec, log);

  auto checkpoint = [&](long at_step) {
    // the time series first: a kill after the checkpoint leaves every row up to it on disk
    // (perhaps more, and a torn last line, which a restart cuts back)
    rec.flush();
    std::ostringstream ds;
    driver->save(ds);
    write_checkpoint(dir, at_step, system.flow(), system.sst(), {{"driver", ds.str()}, {"recorder", rec.save()}},
                     c.keep_checkpoints);
  };

  // ---- time loop
  const long total = c.steps();
  Progress progress("hifi " + c.name, double(total), opt.quiet, double(step0));
  const auto wall0 = std::chrono::steady_clock::now();
  double solve_s = 0;
  long pressure_iterations = 0;
  int unconverged = 0;
  std::string failure;
  long step = step0;
  for (; step < total;) {
    const auto ts = std::chrono::steady_clock::now();
    const DriverStep d = driver->step(system, rec, log);
    const StepReport& r = d.flow;
    if (d.moved) write_motion_row(*motion, system.flow().time_s(), d);
    solve_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
    ++step;
    pressure_iterations += r.pressure_iterations;
    unconverged = r.pressure_converged ? 0 : unconverged + 1;
    failure = step_failure(c, system.failure(), r, unconverged);
    if (!failure.empty()) break;
    const double t = system.flow().time_s();
    const bool interrupted = interrupt_requested() != 0;
    if (overset) write_overset_row(*overset, t, r, system.assembler()->components().size());
    write_forces_row(forces, t, system, walls, qdyn, r);
    if (t >= c.spin_up_s - 1e-12 && !walls.empty()) rec.add_surface_pressure(system, walls.front());
    if (c.fields_every > 0 && step % c.fields_every == 0) rec.write_fields(system, step);
    if (c.snapshots_every > 0 && step % c.snapshots_every == 0) rec.write_snapshot(system, step);
    if (c.sampled_every > 0 && step % c.sampled_every == 0) rec.write_sampled(system, step);
    if (c.checkpoint_every > 0 && step % c.checkpoint_every == 0) checkpoint(step);
    fault_kill_after_step(step);
    progress.update(double(step));
    if (interrupted) break;  // after the step's rows: the checkpoint below continues from here
  }
  progress.finish();
  rec.flush();
  FlowRunSummary out;
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  out.steps = step - step0;
  out.last_step = step;
  out.simulated_s = system.flow().time_s();

  // ---- summary
  const Mesh& mesh = system.mesh();
  Json& j = out.json;
  j["kind"] = "hifi";
  j["case"] = c.name;
  j["parameters"] = opt.parameters;
  j["timing"] = {{"wall_s", out.wall_s},
                 {"simulated_s", out.simulated_s},
                 {"steps", out.steps},
                 {"cells", mesh.n_cells},
                 {"us_per_cell_step", 1e6 * solve_s / std::max(1.0, double(out.steps) * mesh.n_cells)},
                 {"pressure_iterations_per_step", double(pressure_iterations) / std::max(1L, out.steps)}};
  describe_run(c, system, driver->kind(), j);
  driver->summarise(system, rec, j);
  if (failure.empty() && step < total && interrupt_requested()) {
    rec.flush();
    checkpoint(step);
    out.status = FlowRunStatus::kInterrupted;
    out.signal = interrupt_requested();
    out.message = "step " + std::to_string(step) + ", t = " + format_value(system.flow().time_s()) +
                  " s: interrupted by signal " + std::to_string(out.signal) + "; checkpoint " + checkpoint_file_name(step) +
                  " written: continue with --set output.restart=latest";
    j["status"] = "interrupted";
    j["error"] = out.message;
    log.info("interrupted: " + out.message);
    return out;
  }
  if (!failure.empty()) {
    out.status = FlowRunStatus::kDiverged;
    out.message = "step " + std::to_string(step) + ", t = " + format_value(system.flow().time_s()) + " s: " + failure;
    j["status"] = "diverged";
    j["error"] = out.message;
    log.info("error: " + out.message);
    return out;
  }
  rec.write_fields(system, step);
  checkpoint(step);

  // ---- statistics after spin-up
  const double strouhal = force_statistics(c, forces, walls, qdyn, j);
  j["status"] = "ok";
  if (!walls.empty()) rec.write_surface_pressure(system, walls.front(), c.spin_up_s);
  std::snprintf(line, sizeof line, "forces after %.3g s: Cd %.4f, Cl mean %.4f, Cl rms %.4f, St %.4f; %.3g us per cell-step",
                c.spin_up_s, j["forces_total"]["cd_mean"].get<double>(), j["forces_total"]["cl_mean"].get<double>(),
                j["forces_total"]["cl_rms"].get<double>(), strouhal, j["timing"]["us_per_cell_step"].get<double>());
  log.info(line);
  return out;
}

}  // namespace panto::hifi
