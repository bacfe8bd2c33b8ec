#include "app/run_hifi.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "core/csv.h"
#include "core/error.h"
#include "core/npy.h"
#include "core/progress.h"
#include "core/signal.h"
#include "core/units.h"
#include "core/vtk.h"
#include "hifi/coupling.h"
#include "hifi/flow_solver.h"
#include "hifi/forces.h"
#include "hifi/grid_gen.h"
#include "hifi/hifi_case.h"
#include "hifi/sst.h"

namespace panto::app {
namespace fs = std::filesystem;
using Vec = Eigen::Vector2d;

namespace {

// "pan2": the flow state carries the fringe mass correction's responses; "pan1" did not
constexpr std::uint32_t kCheckpointMagic = 0x70616e32;
constexpr std::uint32_t kCheckpointMagicV1 = 0x70616e31;
// A pressure solve that misses its tolerance step after step means a diverging run.
constexpr int kMaxUnconvergedSteps = 5;

std::string step_name(long step) {
  char b[32];
  std::snprintf(b, sizeof b, "%08ld", step);
  return b;
}

/// Vorticity ω_z = ∂v/∂x − ∂u/∂y and Q = ½(|Ω|² − |S|²) per cell.
void derived_fields(const std::vector<Eigen::Matrix2d>& G, std::vector<double>& vort, std::vector<double>& Q) {
  vort.resize(G.size());
  Q.resize(G.size());
  for (std::size_t c = 0; c < G.size(); ++c) {
    const Eigen::Matrix2d S = 0.5 * (G[c] + G[c].transpose());
    const Eigen::Matrix2d W = 0.5 * (G[c] - G[c].transpose());
    vort[c] = G[c](1, 0) - G[c](0, 1);
    Q[c] = 0.5 * ((W.array() * W.array()).sum() - (S.array() * S.array()).sum());
  }
}

struct Outputs {
  std::vector<std::tuple<double, std::string, int>> pvd;
  Json snapshot_index = Json::array();
};

void write_fields(const fs::path& dir, const hifi::Mesh& mesh, const hifi::FlowSolver& flow,
                  const hifi::SstModel* sst, long step, Outputs& out, const hifi::OversetAssembly* overset = nullptr) {
  std::vector<double> vort, Q;
  derived_fields(flow.velocity_gradient(), vort, Q);
  for (std::size_t b = 0; b < mesh.blocks.size(); ++b) {
    const auto& blk = mesh.blocks[b];
    const std::size_t off = std::size_t(mesh.block_offset[b]), n = std::size_t(blk.cells());
    auto part = [&](const std::vector<double>& v) { return std::vector<double>(v.begin() + long(off), v.begin() + long(off + n)); };
    std::vector<double> U(2 * n);
    for (std::size_t c = 0; c < n; ++c) {
      U[2 * c] = flow.u()[off + c];
      U[2 * c + 1] = flow.v()[off + c];
    }
    std::vector<VtsField> fields = {{"U", 2, U}, {"p", 1, part(flow.p())}, {"vorticity", 1, part(vort)}, {"Q", 1, part(Q)}};
    if (sst) {
      fields.push_back({"k", 1, part(sst->k())});
      fields.push_back({"omega", 1, part(sst->omega())});
      fields.push_back({"nut", 1, part(sst->nu_t())});
    }
    // 0 hole, 1 field (calculated), 2 fringe (interpolated): hifi/overset.h
    std::vector<double> type(n, 1.0);
    if (overset)
      for (std::size_t c = 0; c < n; ++c) type[c] = double(int(overset->type[off + c]));
    fields.push_back({"cellType", 1, type});
    const std::string file = "fields_" + step_name(step) + (mesh.blocks.size() > 1 ? "_" + blk.name : "") + ".vts";
    write_vts(dir / "fields" / file, blk.ni, blk.nj, blk.nodes, fields);
    out.pvd.emplace_back(flow.time_s(), file, int(b));
  }
  write_pvd(dir / "fields" / "fields.pvd", out.pvd);
}

void write_snapshot(const fs::path& dir, const hifi::FlowSolver& flow, long step, Outputs& out) {
  const std::size_t n = flow.u().size();
  std::vector<double> data(3 * n);
  for (std::size_t c = 0; c < n; ++c) {
    data[3 * c] = flow.u()[c];
    data[3 * c + 1] = flow.v()[c];
    data[3 * c + 2] = flow.p()[c];
  }
  const std::string file = "snapshot_" + step_name(step) + ".npy";
  write_npy(dir / "snapshots" / file, data, n, 3);
  out.snapshot_index.push_back({{"step", step}, {"time_s", flow.time_s()}, {"file", file}});
  write_json_atomic(dir / "snapshots" / "index.json",
                    Json{{"columns", {"u_mps", "v_mps", "p_m2ps2"}}, {"rows", "cells, block 0, i fastest"},
                         {"snapshots", out.snapshot_index}});
}

/// A checkpoint: "pan2", the step, the flow's and the turbulence model's states, then (since
/// overset runs can restart) the run's own state: the structure's and the coupling's bytes and a
/// JSON record of what the summary and the field index need from before the checkpoint. Files
/// without that tail still restart single-grid runs.
void write_checkpoint(const fs::path& dir, const hifi::FlowSolver& flow, const hifi::SstModel* sst, long step,
                      int keep, const std::string& structure_state, const Json& run_state) {
  fs::create_directories(dir / "checkpoint");
  const fs::path path = dir / "checkpoint" / ("state_" + step_name(step) + ".bin");
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream o(tmp, std::ios::binary);
    o.write(reinterpret_cast<const char*>(&kCheckpointMagic), sizeof kCheckpointMagic);
    const std::int64_t s = step;
    o.write(reinterpret_cast<const char*>(&s), sizeof s);
    flow.save(o);
    if (sst) sst->save(o);
    for (const std::string& bytes : {structure_state, run_state.dump()}) {
      const std::int64_t n = std::int64_t(bytes.size());
      o.write(reinterpret_cast<const char*>(&n), sizeof n);
      o.write(bytes.data(), std::streamsize(n));
    }
    if (!o) throw IoError("cannot write checkpoint '" + tmp.string() + "'");
  }
  fs::rename(tmp, path);
  std::vector<fs::path> all;
  for (const auto& e : fs::directory_iterator(dir / "checkpoint"))
    if (e.path().extension() == ".bin") all.push_back(e.path());
  std::sort(all.begin(), all.end());
  while (int(all.size()) > keep) {
    fs::remove(all.front());
    all.erase(all.begin());
  }
}

fs::path latest_checkpoint(const fs::path& dir) {
  std::vector<fs::path> all;
  if (fs::exists(dir / "checkpoint"))
    for (const auto& e : fs::directory_iterator(dir / "checkpoint"))
      if (e.path().extension() == ".bin") all.push_back(e.path());
  if (all.empty()) throw InputError("output.restart", "\"latest\"", "no checkpoint in " + (dir / "checkpoint").string());
  std::sort(all.begin(), all.end());
  return all.back();
}

struct RestartState {
  long step = 0;
  std::string structure;  ///< the structure's and the coupling's bytes ("" in older files)
  Json run;               ///< field and snapshot index, surface-pressure sums (null in older files)
};

RestartState read_checkpoint(const fs::path& path, hifi::FlowSolver& flow, hifi::SstModel* sst) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("output.restart", "\"" + path.string() + "\"", "cannot open this checkpoint");
  std::uint32_t magic = 0;
  in.read(reinterpret_cast<char*>(&magic), sizeof magic);
  if (magic == kCheckpointMagicV1)
    throw InputError("output.restart", "\"" + path.string() + "\"",
                     "a checkpoint of the current format (this one is of an earlier version: run the case from the start)");
  if (magic != kCheckpointMagic) throw InputError("output.restart", "\"" + path.string() + "\"", "not a panto checkpoint");
  std::int64_t step = 0;
  in.read(reinterpret_cast<char*>(&step), sizeof step);
  flow.load(in);
  if (sst) sst->load(in);
  RestartState r;
  r.step = long(step);
  std::string run;
  for (std::string* part : {&r.structure, &run}) {
    std::int64_t n = 0;
    if (!in.read(reinterpret_cast<char*>(&n), sizeof n)) break;  // an older file ends here
    if (n < 0 || n > (std::int64_t(1) << 32)) throw InputError("output.restart", "\"" + path.string() + "\"", "a checkpoint that is not damaged");
    part->resize(std::size_t(n));
    if (!in.read(part->data(), std::streamsize(n)))
      throw InputError("output.restart", "\"" + path.string() + "\"", "a complete checkpoint (this one is truncated)");
  }
  if (!run.empty()) r.run = Json::parse(run);
  return r;
}

/// The rows of a time series that a restarted run keeps: those up to the checkpoint's time.
/// Read before the writer opens (and truncates) the file; empty for a run from the start.
CsvTable earlier_rows(const fs::path& path, long step0, const std::vector<std::string>& names) {
  CsvTable t;
  if (step0 == 0 || !fs::exists(path)) return t;
  t = read_csv(path);
  if (t.names != names)
    throw InputError("output.restart", "\"" + path.string() + "\"",
                     "a time series with the columns this case writes (this one has other columns: a run of another case?)");
  return t;
}

/// Writes the rows of `t` up to `t_max` (+½Δt); returns how many.
std::size_t copy_rows(const CsvTable& t, CsvWriter& w, double t_max) {
  std::size_t r = 0;
  for (; r < t.rows(); ++r) {
    if (t.columns[0][r] > t_max) break;
    std::vector<double> row;
    for (const auto& col : t.columns) row.push_back(col[r]);
    w.row(row);
  }
  return r;
}

}  // namespace

Json run_hifi(Config& config, const fs::path& dir, bool quiet, const Json& parameters, Log& log) {
  ConfigSection root = config.root();
  const hifi::HifiCase c = hifi::HifiCase::from_config(root, config);
  root.section("case").string("kind", "hifi", {"pcs", "hifi"});
  config.check_all_keys_used();
  fs::create_directories(dir / "timeseries");
  write_text_atomic(dir / "case.resolved.toml", config.resolved_toml() + "\n");

  // ---- grid
  std::vector<hifi::StructuredBlock> blocks = c.blocks;
  double growth = 0;
  char line[256];
  std::vector<int> block_component;
  // overset: the background blocks are component 0, body grid k is component k + 1
  if (c.grid_type == "overset") block_component.assign(blocks.size(), 0);
  if (c.grid_type == "o_grid") blocks.clear();
  std::vector<double> body_growth;
  for (std::size_t k = 0; k < c.bodies.size() && c.grid_type != "blocks"; ++k) {
    const hifi::BodyGrid& b = c.bodies[k];
    hifi::OGridOptions opt;
    opt.name = c.grid_type == "overset" ? b.name : "o_grid";
    opt.wall_patch = b.name;
    if (c.grid_type == "overset") opt.farfield_patch = "overset";
    const hifi::OGrid og = hifi::o_grid(b.polygon, b.cells_around, b.cells_radial, b.first_cell_height_m, b.outer_radius_m, opt);
    body_growth.push_back(og.growth_ratio_max);
    growth = std::max(growth, og.growth_ratio_max);
    blocks.push_back(og.block);
    if (c.grid_type == "overset") block_component.push_back(int(k) + 1);
  }
  hifi::BlockQuality q;
  for (const auto& b : blocks) {
    const hifi::BlockQuality qb = hifi::quality(b);
    q.max_skew_deg = std::max(q.max_skew_deg, qb.max_skew_deg);
    q.max_aspect_ratio = std::max(q.max_aspect_ratio, qb.max_aspect_ratio);
    growth = std::max(growth, qb.max_growth_ratio);
  }
  const hifi::Mesh reference_mesh = hifi::assemble_mesh(blocks);
  hifi::Mesh mesh = reference_mesh;  // moved in place when the body grid moves
  for (std::size_t k = 0; k < c.bodies.size() && c.grid_type != "blocks"; ++k) {
    const hifi::BodyGrid& b = c.bodies[k];
    std::snprintf(line, sizeof line,
                  "grid: O-grid %d x %d = %d cells around the %s '%s', first cell %.3g m, outer radius %.3g m, growth %.3f, "
                  "max skew %.1f deg",
                  b.cells_around, b.cells_radial, b.cells_around * b.cells_radial, b.shape.c_str(), b.name.c_str(),
                  b.first_cell_height_m, b.outer_radius_m, body_growth[k], q.max_skew_deg);
    log.info(line);
  }
  if (c.grid_type != "o_grid") {
    std::snprintf(line, sizeof line, "grid: %zu Cartesian blocks%s, %d cells in all, %zu patches, growth %.3f",
                  blocks.size() - (c.grid_type == "overset" ? c.bodies.size() : 0), c.grid_type == "overset" ? " under them" : "",
                  mesh.n_cells, mesh.patches.size(), growth);
    log.info(line);
  }
  for (const auto& p : mesh.patches)
    if (!c.boundaries.count(p.name))
      throw InputError("boundary." + p.name, "(missing)", "patch '" + p.name + "' needs a boundary condition");
  std::vector<std::string> walls;
  for (const auto& p : mesh.patches)
    if (c.boundaries.at(p.name).kind == hifi::FlowBoundary::Kind::kWall) walls.push_back(p.name);
  std::snprintf(line, sizeof line, "flow: U = %.4g m/s, Re = %.4g, %s, dt = %.3g s, %d steps", c.speed_mps,
                c.reynolds_number(), c.sst ? "SST k-omega" : "laminar", c.flow.dt_s, c.steps());
  log.info(line);

  // ---- solver
  std::map<std::string, hifi::FlowBoundary> bcs;
  for (const auto& p : mesh.patches) bcs[p.name] = c.boundaries.at(p.name);
  hifi::set_solver_threads(c.threads);
  hifi::FlowSolver flow(mesh, c.flow, bcs);
  std::unique_ptr<hifi::SstModel> sst;
  if (c.sst) {
    hifi::SstInlet inlet{c.turbulence_intensity, c.turbulence_length_scale_m, c.speed_mps};
    sst = std::make_unique<hifi::SstModel>(mesh, c.nu_m2ps, walls, inlet);
  }
  flow.initialise([&](const Vec&) { return Vec(c.speed_mps, c.start_cross_flow * c.speed_mps); },
                  [](const Vec&) { return 0.0; });
  if (sst) {
    sst->initialise();
    flow.set_eddy_viscosity(sst->nu_t());
  }
  RestartState restart;
  if (!c.restart.empty()) {
    if (c.motion == "pantograph")
      throw InputError("output.restart", "\"" + c.restart + "\"",
                       "a run without motion.type = \"pantograph\" (the pcs model's state is not checkpointed: run "
                       "the pantograph-coupled case from the start)");
    const fs::path cp = c.restart == "latest" ? latest_checkpoint(dir) : config.resolve_path(c.restart);
    restart = read_checkpoint(cp, flow, sst.get());
    if (c.grid_type == "overset" && c.motion != "fixed" && restart.structure.empty())
      throw InputError("output.restart", "\"" + cp.string() + "\"",
                       "a checkpoint with the structure's state (this one has none: it was written before overset "
                       "runs could restart; run the case from the start)");
    log.info("restart from " + cp.string() + " at step " + std::to_string(restart.step) + ", t = " +
             format_value(flow.time_s()) + " s");
  }
  const long step0 = restart.step;

  // ---- time loop
  const double qdyn = 0.5 * c.density_kg_per_m3 * c.speed_mps * c.speed_mps * c.reference_length_m;
  // A continued run keeps the rows of its time series up to its checkpoint and appends to them.
  const double t_restart = flow.time_s() + 0.5 * c.flow.dt_s;
  // several walls: each one's force after the totals
  std::vector<std::string> force_columns = {"time_s", "Fx_N_per_m", "Fy_N_per_m", "Cd", "Cl", "max_courant",
                                            "continuity_error_m2ps", "pressure_iterations"};
  if (walls.size() > 1)
    for (const auto& w : walls) {
      force_columns.push_back("Fx_" + w + "_N_per_m");
      force_columns.push_back("Fy_" + w + "_N_per_m");
    }
  const CsvTable earlier_forces = earlier_rows(dir / "timeseries" / "forces.csv", step0, force_columns);
  std::string body_names;
  for (const auto& b : c.bodies) body_names += (body_names.empty() ? "" : ", ") + b.name + " (" + b.shape + ")";
  CsvWriter forces(dir / "timeseries" / "forces.csv", force_columns,
                   {{"body", c.bodies.size() == 1 ? c.bodies.front().shape : body_names}, {"reference_length_m", format_value(c.reference_length_m)},
                    {"dynamic_pressure_times_length_N_per_m", format_value(qdyn)}},
                   100);
  const std::size_t earlier_force_rows = copy_rows(earlier_forces, forces, t_restart);
  // ---- overset assembly and the motion of the body grid
  std::unique_ptr<hifi::OversetAssembler> assembler;
  hifi::OversetAssembly assembly;
  std::unique_ptr<hifi::StructureModel> structure;
  std::unique_ptr<hifi::AitkenRelaxation> aitken;
  double assembly_s = 0;
  long assemblies = 0;
  std::string failure;
  // The components the structure moves (1 + their index in c.bodies), in the order of its
  // motion and force vectors: [motion] body, or the strip and the pan head of a pantograph.
  // The other body grids stay.
  std::vector<int> moving;
  for (const std::string& name : c.motion == "pantograph" ? c.pantograph_bodies : std::vector<std::string>{c.moving_body})
    for (std::size_t k = 0; k < c.bodies.size(); ++k)
      if (c.bodies[k].name == name) moving.push_back(int(k) + 1);
  auto place_bodies = [&](const hifi::Motions& ms) {
    std::vector<Eigen::Isometry2d> X(c.bodies.size() + 1, Eigen::Isometry2d::Identity());
    for (std::size_t i = 0; i < moving.size(); ++i) {
      X[std::size_t(moving[i])].translation() = ms[i].displacement_m;
      hifi::move_component(reference_mesh, block_component, moving[i], X[std::size_t(moving[i])], mesh);
    }
    if (sst) sst->update_wall_distance();  // the background's distance to the moved walls
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::vector<hifi::Polygon>> walls_now(c.bodies.size() + 1);
    for (std::size_t k = 0; k < c.bodies.size(); ++k) walls_now[k + 1] = {hifi::transformed(c.bodies[k].polygon, X[k + 1])};
    assembly = assembler->assemble(mesh, walls_now, assembly.type.empty() ? nullptr : &assembly);
    assembly_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++assemblies;
    if (!assembly.orphans.empty()) {
      std::snprintf(line, sizeof line, "overset assembly: %zu orphan cells (no donor), the first at (%.4g, %.4g) m: "
                    "enlarge the overlap of the body grid and the background", assembly.orphans.size(),
                    assembly.orphans[0].x_m.x(), assembly.orphans[0].x_m.y());
      failure = line;
    }
    std::vector<Vec> Ug(std::size_t(mesh.n_cells), Vec::Zero());
    for (int k = 0; k < mesh.n_cells; ++k)
      for (std::size_t i = 0; i < moving.size(); ++i)
        if (assembler->component_of_cell(k) == moving[i]) Ug[std::size_t(k)] = ms[i].velocity_mps;
    flow.set_overset(&assembly);
    flow.set_grid_velocity(std::move(Ug));
    if (sst) sst->set_overset(&assembly);
  };
  if (c.grid_type == "overset") {
    std::vector<hifi::OversetComponent> components = {{"background", 0}};
    for (const auto& b : c.bodies) components.push_back({b.name, b.priority});
    assembler = std::make_unique<hifi::OversetAssembler>(mesh, block_component, components);
    if (c.motion == "harmonic") {
      hifi::HarmonicMotionConfig hm;
      hm.amplitude_m = c.motion_amplitude_m;
      hm.frequency_Hz = c.motion_frequency_Hz;
      hm.time_step_s = c.flow.dt_s;
      structure = std::make_unique<hifi::HarmonicMotion>(hm);
    } else if (c.motion == "table") {
      structure = std::make_unique<hifi::TableMotion>(c.motion_table);
    } else if (c.motion == "constant_velocity") {
      structure = std::make_unique<hifi::ConstantVelocityMotion>(c.moving_body, c.motion_velocity_mps, c.flow.dt_s);
    } else if (c.motion == "spring") {
      structure = std::make_unique<hifi::SpringMassDamper>(c.structure, Vec::Zero());
      aitken = std::make_unique<hifi::AitkenRelaxation>(c.coupling);
    }
    if (structure && step0 > 0) {
      std::istringstream in(restart.structure);
      try {
        structure->load(in);
        if (aitken) aitken->load(in);
      } catch (const std::runtime_error& e) {
        throw InputError("output.restart", "\"" + c.restart + "\"", std::string("a checkpoint of this case: ") + e.what());
      }
    }
    place_bodies(structure ? structure->motion() : hifi::Motions(moving.size()));
    if (!failure.empty()) throw InputError("grid", "overset", failure);
    std::snprintf(line, sizeof line, "overset: %d field, %d fringe, %d hole cells; motion %s", assembly.stats.n_field,
                  assembly.stats.n_fringe, assembly.stats.n_hole, c.motion.c_str());
    log.info(line);
  }
  // motion.csv: per moving component (names suffixed when there are several), then the coupling
  std::vector<std::string> motion_columns{"time_s"}, moving_names;
  for (int id : moving) moving_names.push_back(c.bodies[std::size_t(id - 1)].name);
  for (const auto& name : moving_names)
    for (const char* q : {"x_m", "y_m", "u_mps", "v_mps", "Fx_N_per_m", "Fy_N_per_m"}) {
      std::string col = q;
      if (moving.size() > 1) col.insert(col.find('_'), "_" + name);
      motion_columns.push_back(col);
    }
  motion_columns.push_back("coupling_iterations");
  motion_columns.push_back("interface_residual_m");
  std::string moving_list;
  for (const auto& name : moving_names) moving_list += (moving_list.empty() ? "" : ", ") + name;
  const CsvTable earlier_motion = earlier_rows(dir / "timeseries" / "motion.csv", step0, motion_columns);
  CsvWriter motion_csv(dir / "timeseries" / "motion.csv", motion_columns, {{"component", moving_list}}, 100);
  const std::size_t earlier_motion_rows = copy_rows(earlier_motion, motion_csv, t_restart);
  auto motion_row = [&](const hifi::Motions& m, const hifi::SectionForces& F, int iterations, double residual) {
    std::vector<double> row{flow.time_s()};
    for (std::size_t i = 0; i < m.size(); ++i)
      for (double v : {m[i].displacement_m.x(), m[i].displacement_m.y(), m[i].velocity_mps.x(), m[i].velocity_mps.y(),
                       F[i].x(), F[i].y()})
        row.push_back(v);
    row.push_back(double(iterations));
    row.push_back(residual);
    motion_csv.row(row);
  };
  // per step: the cells that changed type and the fringe mass defect of each component grid
  std::unique_ptr<CsvWriter> overset_csv;
  if (assembler) {
    std::vector<std::string> cols{"time_s", "cells_changed_type"};
    for (const auto& comp : assembler->components())
      for (const char* q : {"mass_defect_", "fringe_flux_"})
        cols.push_back(q + comp.name + "_m2ps");
    for (const auto& comp : assembler->components()) cols.push_back("fringe_pressure_offset_" + comp.name + "_m2ps2");
    const CsvTable earlier_overset = earlier_rows(dir / "timeseries" / "overset.csv", step0, cols);
    overset_csv = std::make_unique<CsvWriter>(
        dir / "timeseries" / "overset.csv", cols,
        std::vector<std::pair<std::string, std::string>>{
            {"mass_defect", "net flux out of a component's field cells into its receptors and holes after the last "
                            "corrector, m^2/s per unit span"},
            {"fringe_flux", "sum of |flux| over those faces, m^2/s per unit span"},
            {"fringe_pressure_offset", "the kinematic pressure offset of the component's receptors that removed "
                                       "its defect, m^2/s^2 (0: not corrected)"}},
        100);
    copy_rows(earlier_overset, *overset_csv, t_restart);
  }
  std::vector<double> y_hist;
  long coupling_iterations = 0, coupled_steps = 0;  // over the coupled steps (not the hold before motion.start_s)
  // the sectional forces on the moving components, N/m
  auto moving_forces = [&] {
    hifi::SectionForces F;
    for (const auto& name : moving_names)
      F.push_back(hifi::body_force(flow, name, c.density_kg_per_m3, c.nu_m2ps, sst ? sst->nu_t() : std::vector<double>{})
                      .total());
    return F;
  };
  // one flow step with the bodies at `m` (motion of tⁿ⁺¹); returns their forces per span
  auto flow_step = [&](const hifi::Motions* m, hifi::StepReport& r) {
    if (m) place_bodies(*m);
    r = flow.step();
    if (sst) sst->step(flow);
    return moving_forces();
  };
  // pantograph: held until motion.start_s, then driven by the pcs model from the mean forces
  // of the second half of the hold; the grids move by the masses' displacements from where
  // they stood when the coupling started
  hifi::PantographStructure* pantograph = nullptr;
  hifi::Motions pantograph_origin;
  hifi::SectionForces hold_force_sum(moving.size(), Vec::Zero());
  long hold_samples = 0;
  std::unique_ptr<CsvWriter> pantograph_csv;
  std::vector<double> pc_force, pc_gap, pc_strip_lift, pc_head_lift, pc_strip_y;
  long pc_loss = 0;
  std::string state_buffer;  // storage of the sub-iterations' snapshot, kept from step to step
  auto from_origin = [&](hifi::Motions m) {
    for (std::size_t i = 0; i < m.size() && i < pantograph_origin.size(); ++i)
      m[i].displacement_m -= pantograph_origin[i].displacement_m;
    return m;
  };

  Outputs out;
  const long total = c.steps();
  Progress progress("hifi " + c.name, double(total), quiet, double(step0));
  std::vector<double> t_hist, cd_hist, cl_hist, fx_hist, fy_hist;
  std::vector<std::vector<double>> patch_fx(walls.size()), patch_fy(walls.size());
  std::vector<double> p_sum;
  long p_samples = 0;
  // a restarted run's statistics cover the whole run: the rows kept from before the
  // checkpoint feed them again, and the checkpoint carries the rest
  for (std::size_t r = 0; r < earlier_force_rows; ++r) {
    const double t = earlier_forces.columns[0][r];
    if (t < c.spin_up_s - 1e-12) continue;
    t_hist.push_back(t);
    fx_hist.push_back(earlier_forces.column("Fx_N_per_m")[r]);
    fy_hist.push_back(earlier_forces.column("Fy_N_per_m")[r]);
    cd_hist.push_back(earlier_forces.column("Cd")[r]);
    cl_hist.push_back(earlier_forces.column("Cl")[r]);
    for (std::size_t w = 0; w < walls.size(); ++w) {
      patch_fx[w].push_back(earlier_forces.column(walls.size() > 1 ? "Fx_" + walls[w] + "_N_per_m" : "Fx_N_per_m")[r]);
      patch_fy[w].push_back(earlier_forces.column(walls.size() > 1 ? "Fy_" + walls[w] + "_N_per_m" : "Fy_N_per_m")[r]);
    }
  }
  for (std::size_t r = 0; r < earlier_motion_rows; ++r) {
    if (c.motion == "spring") {
      coupling_iterations += long(earlier_motion.column("coupling_iterations")[r]);
      ++coupled_steps;
    }
    if (earlier_motion.columns[0][r] >= c.spin_up_s - 1e-12) y_hist.push_back(earlier_motion.columns[2][r]);  // y of the first
  }
  if (restart.run.is_object()) {
    for (const auto& e : restart.run.at("fields"))
      out.pvd.emplace_back(e.at(0).get<double>(), e.at(1).get<std::string>(), e.at(2).get<int>());
    out.snapshot_index = restart.run.at("snapshots");
    p_sum = restart.run.at("surface_cp_sum").get<std::vector<double>>();
    p_samples = restart.run.at("surface_cp_samples").get<long>();
  }
  // what a checkpoint keeps besides the flow: the structure, the coupling, the run's indexes
  auto checkpoint = [&](long at_step) {
    std::ostringstream so;
    if (structure && c.motion != "pantograph") {
      structure->save(so);
      if (aitken) aitken->save(so);
    }
    Json fields = Json::array();
    for (const auto& [t, file, block] : out.pvd) fields.push_back({t, file, block});
    const Json run{{"fields", fields}, {"snapshots", out.snapshot_index}, {"surface_cp_sum", p_sum},
                   {"surface_cp_samples", p_samples}};
    write_checkpoint(dir, flow, sst.get(), at_step, c.keep_checkpoints, so.str(), run);
  };
  const auto wall0 = std::chrono::steady_clock::now();
  double solve_s = 0;
  long pressure_iterations = 0;
  int unconverged = 0;
  long step = step0;
  for (; step < total;) {
    const auto ts = std::chrono::steady_clock::now();
    hifi::StepReport r;
    if (c.motion == "pantograph" && !structure && flow.time_s() >= c.coupling_start_s - 0.5 * c.flow.dt_s) {
      hifi::SectionForces f0(moving.size(), Vec::Zero());
      for (std::size_t i = 0; i < f0.size() && hold_samples > 0; ++i) f0[i] = hold_force_sum[i] / double(hold_samples);
      auto ps = std::make_unique<hifi::PantographStructure>(*c.pcs, c.pantograph_coupling, f0);
      pantograph = ps.get();
      pantograph_origin = ps->motion();
      structure = std::move(ps);
      aitken = std::make_unique<hifi::AitkenRelaxation>(c.coupling);
      std::snprintf(line, sizeof line, "pantograph coupled from t = %.4g s: uplift %.4g N, sectional lift %.4g / %.4g N/m",
                    flow.time_s(), pantograph->simulator().uplift_N(), f0[0].y(), f0[1].y());
      log.info(line);
      std::vector<std::string> cols{"time_s", "contact_force_N", "in_contact", "position_m", "wire_height_m",
                                    "y_" + moving_names[0] + "_m", "y_" + moving_names[1] + "_m", "gap_m",
                                    "lift_" + moving_names[0] + "_N", "lift_" + moving_names[1] + "_N",
                                    "lower_arm_angle_rad", "upper_frame_angle_rad"};
      pantograph_csv = std::make_unique<CsvWriter>(
          dir / "timeseries" / "pantograph.csv", cols,
          std::vector<std::pair<std::string, std::string>>{
              {"y", "displacement of the grid from where it stood when the coupling started, m"},
              {"gap", "y of the contact strip minus y of the pan head: the strip-pan-head spring's stretch, m"},
              {"lift", "sectional lift times the span length (pantograph_coupling), N"}},
          100);
    }
    const bool held = structure && c.motion == "spring" && flow.time_s() < c.coupling_start_s - 0.5 * c.flow.dt_s;
    if (!structure || held) {
      r = flow.step();
      if (sst) sst->step(flow);
      if (c.motion == "pantograph" && flow.time_s() >= 0.5 * c.coupling_start_s) {
        const hifi::SectionForces F = moving_forces();
        for (std::size_t i = 0; i < F.size(); ++i) hold_force_sum[i] += F[i];
        ++hold_samples;
      }
    } else if (c.motion == "harmonic" || c.motion == "table" || c.motion == "constant_velocity") {
      structure->advance({Vec::Zero()});
      const hifi::Motions m = structure->trial_motion();
      const hifi::SectionForces F = flow_step(&m, r);
      structure->commit();
      motion_row(m, F, 1, 0);
      if (flow.time_s() >= c.spin_up_s - 1e-12) y_hist.push_back(m[0].displacement_m.y());
    } else {
      // coupled: sub-iterations restart the flow step from the state at tⁿ
      // (the turbulence model's time levels too: stepping k and ω once per sub-iteration
      // without restoring them shifted their history every time and wrecked the run)
      // (the pressure hierarchy is not restored: it goes from trial to trial, and a
      // checkpoint, written after the step, holds the one the next step starts with)
      std::stringstream state(std::move(state_buffer));  // last step's storage, overwritten
      if (aitken->config().max_iterations > 1) {
        flow.save(state, /*with_preconditioner=*/false);
        if (sst) sst->save(state);
      }
      const hifi::FlowStep fs_step = [&](const hifi::Motions& m, int k) {
        if (k > 0) {
          state.clear();
          state.seekg(0);
          flow.load(state);
          if (sst) sst->load(state);
        }
        const hifi::Motions mk = from_origin(m);
        return flow_step(&mk, r);
      };
      const hifi::CouplingStepSummary cs = hifi::coupled_step(*structure, fs_step, *aitken);
      state_buffer = std::move(state).str();
      coupling_iterations += cs.iterations;
      ++coupled_steps;
      const hifi::Motions m = from_origin(structure->motion());
      const hifi::SectionForces& F = structure->committed_forces_N_per_m();
      motion_row(m, F, cs.iterations, cs.final_residual_m());
      if (flow.time_s() >= c.spin_up_s - 1e-12) y_hist.push_back(m[0].displacement_m.y());
      if (pantograph) {
        const pcs::PcsSimulator& ps = pantograph->simulator();
        const hifi::FramePose& pose = pantograph->frame_pose();
        const double gap = m[0].displacement_m.y() - m[1].displacement_m.y();
        const double Ls = c.pantograph_coupling.contact_strip_span_m * F[0].y();
        const double Lh = c.pantograph_coupling.pan_head_span_m * F[1].y();
        pantograph_csv->row({flow.time_s(), ps.contact_force_N(), ps.in_contact() ? 1.0 : 0.0, ps.position_m(),
                             ps.wire_height_m(), m[0].displacement_m.y(), m[1].displacement_m.y(), gap, Ls, Lh,
                             pose.lower_arm_angle_rad, pose.upper_frame_angle_rad});
        if (flow.time_s() >= c.spin_up_s - 1e-12) {
          pc_force.push_back(ps.contact_force_N());
          pc_gap.push_back(gap);
          pc_strip_lift.push_back(Ls);
          pc_head_lift.push_back(Lh);
          pc_strip_y.push_back(m[0].displacement_m.y());
          pc_loss += ps.in_contact() ? 0 : 1;
        }
      }
    }
    solve_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
    ++step;
    pressure_iterations += r.pressure_iterations;
    unconverged = r.pressure_converged ? 0 : unconverged + 1;
    if (!r.finite) failure = "non-finite velocity or pressure";
    else if (unconverged >= kMaxUnconvergedSteps)
      failure = "the pressure solve has not converged for " + std::to_string(unconverged) +
                " steps (last relative residual " + format_value(r.pressure_residual) + ")";
    else if (r.max_courant > c.max_courant)
      failure = "Courant number " + format_value(r.max_courant) + " above solver.max_courant = " + format_value(c.max_courant);
    if (!failure.empty()) break;
    Vec Ft = Vec::Zero();
    std::vector<double> per_wall;
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const Vec Fw = hifi::body_force(flow, walls[w], c.density_kg_per_m3, c.nu_m2ps,
                                      sst ? sst->nu_t() : std::vector<double>{})
                         .total();
      Ft += Fw;
      if (walls.size() > 1) {
        per_wall.push_back(Fw.x());
        per_wall.push_back(Fw.y());
      }
      if (flow.time_s() >= c.spin_up_s - 1e-12) {
        patch_fx[w].push_back(Fw.x());
        patch_fy[w].push_back(Fw.y());
      }
    }
    if (overset_csv) {
      std::vector<double> row{flow.time_s(), double(r.cells_changed_type)};
      const std::size_t nc = assembler->components().size();
      auto at = [](const std::vector<double>& v, std::size_t k, double otherwise) {
        return k < v.size() ? v[k] : otherwise;
      };
      for (std::size_t k = 0; k < nc; ++k) {
        const double d = r.fringe_mass_defect_m2ps.at(k);
        row.push_back(d);
        row.push_back(r.fringe_flux_m2ps.at(k));
      }
      for (std::size_t k = 0; k < nc; ++k) row.push_back(at(r.fringe_pressure_offset_m2ps2, k, 0.0));
      overset_csv->row(row);
    }
    std::vector<double> row = {flow.time_s(), Ft.x(), Ft.y(), Ft.x() / qdyn, Ft.y() / qdyn, r.max_courant,
                               r.continuity_error, double(r.pressure_iterations)};
    row.insert(row.end(), per_wall.begin(), per_wall.end());
    forces.row(row);
    if (flow.time_s() >= c.spin_up_s - 1e-12) {
      t_hist.push_back(flow.time_s());
      fx_hist.push_back(Ft.x());
      fy_hist.push_back(Ft.y());
      cd_hist.push_back(Ft.x() / qdyn);
      cl_hist.push_back(Ft.y() / qdyn);
      if (!walls.empty()) {
        const hifi::SurfacePressure sp = hifi::surface_pressure(flow, walls.front(), 0.0, c.speed_mps);
        if (p_sum.empty()) p_sum.assign(sp.cp.size(), 0.0);
        for (std::size_t k = 0; k < sp.cp.size(); ++k) p_sum[k] += sp.cp[k];
        ++p_samples;
      }
    }
    if (c.fields_every > 0 && step % c.fields_every == 0) write_fields(dir, mesh, flow, sst.get(), step, out, assembler ? &assembly : nullptr);
    if (c.snapshots_every > 0 && step % c.snapshots_every == 0) write_snapshot(dir, flow, step, out);
    if (c.checkpoint_every > 0 && step % c.checkpoint_every == 0) checkpoint(step);
    progress.update(double(step));
  }
  progress.finish();
  forces.flush();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const long steps_done = step - step0;

  Json j;
  j["kind"] = "hifi";
  j["case"] = c.name;
  j["parameters"] = parameters;
  j["timing"] = {{"wall_s", wall_s},
                 {"simulated_s", flow.time_s()},
                 {"steps", steps_done},
                 {"cells", mesh.n_cells},
                 {"us_per_cell_step", 1e6 * solve_s / std::max(1.0, double(steps_done) * mesh.n_cells)},
                 {"pressure_iterations_per_step", double(pressure_iterations) / std::max(1L, steps_done)}};
  j["grid"] = {{"type", c.grid_type}, {"blocks", blocks.size()}, {"cells", mesh.n_cells}, {"max_growth_ratio", growth},
               {"max_skew_deg", q.max_skew_deg}, {"max_aspect_ratio", q.max_aspect_ratio}};
  if (c.grid_type == "overset") {
    j["grid"]["components"] = Json::array();
    for (const auto& b : c.bodies)
      j["grid"]["components"].push_back({{"name", b.name}, {"body", b.shape}, {"cells", b.cells_around * b.cells_radial},
                                         {"first_cell_height_m", b.first_cell_height_m}, {"priority", b.priority}});
  }
  if (c.grid_type == "o_grid") {
    j["grid"]["cells_around"] = c.bodies.front().cells_around;
    j["grid"]["cells_radial"] = c.bodies.front().cells_radial;
    j["grid"]["first_cell_height_m"] = c.bodies.front().first_cell_height_m;
  }
  j["flow"] = {{"reynolds_number", c.reynolds_number()}, {"speed_mps", c.speed_mps}, {"viscosity_m2ps", c.nu_m2ps},
               {"turbulence", c.sst ? "sst" : "laminar"}};
  if (assembler)
    j["overset"] = {{"field_cells", assembly.stats.n_field},
                    {"fringe_cells", assembly.stats.n_fringe},
                    {"hole_cells", assembly.stats.n_hole},
                    {"assemblies", assemblies},
                    {"pressure_hierarchy_setups", flow.overset_hierarchy_setups()},
                    {"assembly_ms_per_step", 1e3 * assembly_s / std::max(1L, assemblies)},
                    {"motion", c.motion}};
  motion_csv.flush();
  if (overset_csv) overset_csv->flush();
  if (pantograph_csv) pantograph_csv->flush();
  if (pc_force.size() > 16) {
    const double fs = 1.0 / c.flow.dt_s, f_lo = 2.0 / (double(pc_force.size()) / fs);
    auto minmax = [](const std::vector<double>& v) { return std::minmax_element(v.begin(), v.end()); };
    j["pantograph"] = {
        {"samples", pc_force.size()},
        {"coupling_start_s", c.coupling_start_s},
        {"contact_force_mean_N", mean(pc_force)},
        {"contact_force_std_N", std_dev(pc_force)},
        {"contact_force_min_N", *minmax(pc_force).first},
        {"contact_force_max_N", *minmax(pc_force).second},
        {"loss_of_contact_fraction", double(pc_loss) / double(pc_force.size())},
        {"contact_force_frequency_Hz", dominant_frequency_Hz(pc_force, fs, f_lo, 0.5 * fs)},
        {"strip_lift_mean_N", mean(pc_strip_lift)},
        {"strip_lift_std_N", std_dev(pc_strip_lift)},
        {"strip_lift_frequency_Hz", dominant_frequency_Hz(pc_strip_lift, fs, f_lo, 0.5 * fs)},
        {"pan_head_lift_mean_N", mean(pc_head_lift)},
        {"pan_head_lift_std_N", std_dev(pc_head_lift)},
        {"strip_displacement_std_m", std_dev(pc_strip_y)},
        {"gap_mean_m", mean(pc_gap)},
        {"gap_min_m", *minmax(pc_gap).first},
        {"gap_max_m", *minmax(pc_gap).second},
        {"contact_strip_span_m", c.pantograph_coupling.contact_strip_span_m},
        {"pan_head_span_m", c.pantograph_coupling.pan_head_span_m}};
    if (pantograph && pantograph->frame_lifts_at_rest_N()) {
      const Eigen::Vector2d f = *pantograph->frame_lifts_at_rest_N();
      j["pantograph"]["lower_arm_lift_at_rest_N"] = f(0);
      j["pantograph"]["upper_frame_lift_at_rest_N"] = f(1);
    }
  }
  if (y_hist.size() > 16) {
    // response of the body: amplitude √2·σ of y over D, dominant frequency of y
    const double D = c.reference_length_m;
    const double fs = 1.0 / c.flow.dt_s;
    const double f_y = dominant_frequency_Hz(y_hist, fs, 2.0 / (double(y_hist.size()) / fs), 0.5 * fs);
    j["response"] = {{"amplitude_m", std::sqrt(2.0) * std_dev(y_hist)},
                     {"amplitude_ratio", std::sqrt(2.0) * std_dev(y_hist) / D},
                     {"frequency_Hz", f_y}};
    if (c.motion == "spring") {
      const double m_a = c.added_mass_coefficient * c.density_kg_per_m3 * kPi * D * D / 4;
      const double fn = c.structure.natural_frequency_Hz(1, m_a);
      j["response"]["natural_frequency_Hz"] = fn;
      j["response"]["frequency_ratio"] = f_y / fn;
      j["response"]["coupling_iterations_per_step"] = double(coupling_iterations) / double(std::max(1L, coupled_steps));
    }
    if (c.motion == "harmonic" && c.motion_amplitude_m.y() != 0 && cl_hist.size() > 16) {
      // forced transverse motion y = A sin(2πft): the lift's first harmonic at f, its phase
      // relative to y, and the energy the fluid gives the body per period over ½ρU²D²,
      // C_E = π (A/D) C_L1 sin φ (positive: the flow would feed a free oscillation)
      const Harmonic h = first_harmonic(cl_hist, t_hist.front(), c.flow.dt_s, c.motion_frequency_Hz);
      const double A = c.motion_amplitude_m.y();
      double phase = h.phase_rad + (A < 0 ? kPi : 0.0);
      if (phase > kPi) phase -= 2 * kPi;
      j["response"]["lift_amplitude"] = h.amplitude;
      j["response"]["lift_phase_deg"] = phase * 180.0 / kPi;
      j["response"]["energy_coefficient"] = kPi * std::abs(A) / D * h.amplitude * std::sin(phase);
      j["response"]["periods"] = h.periods;
    }
  }
  if (!failure.empty()) {
    j["status"] = "diverged";
    j["error"] = "step " + std::to_string(step) + ", t = " + format_value(flow.time_s()) + " s: " + failure;
    write_json_atomic(dir / "summary.json", j);
    log.info("error: " + j["error"].get<std::string>());
    throw std::runtime_error("hifi " + c.name + " diverged at " + j["error"].get<std::string>() +
                             "; kept " + dir.string() + " (forces, fields and checkpoints written so far)");
  }
  write_fields(dir, mesh, flow, sst.get(), step, out, assembler ? &assembly : nullptr);
  checkpoint(step);

  // ---- statistics after spin-up
  const double fs_Hz = 1.0 / c.flow.dt_s;
  const double f_shed = t_hist.size() > 16 ? dominant_frequency_Hz(cl_hist, fs_Hz, 2.0 / (t_hist.back() - t_hist.front() + c.flow.dt_s), 0.5 * fs_Hz) : 0.0;
  const double cl_mean = mean(cl_hist);
  double cl_rms = 0;
  for (double v : cl_hist) cl_rms += (v - cl_mean) * (v - cl_mean);
  cl_rms = cl_hist.empty() ? 0 : std::sqrt(cl_rms / double(cl_hist.size()));
  // per wall patch: drag and lift statistics; the shedding frequency is the total's
  j["forces"] = Json::object();
  for (std::size_t w = 0; w < walls.size(); ++w) {
    std::vector<double> cl_w(patch_fy[w].size());
    for (std::size_t k = 0; k < cl_w.size(); ++k) cl_w[k] = patch_fy[w][k] / qdyn;
    const double clm = mean(cl_w);
    double clr = 0;
    for (double v : cl_w) clr += (v - clm) * (v - clm);
    clr = cl_w.empty() ? 0 : std::sqrt(clr / double(cl_w.size()));
    j["forces"][walls[w]] = {{"mean_N", mean(patch_fx[w])},
                             {"std_N", std_dev(patch_fx[w])},
                             {"lift_mean_N", mean(patch_fy[w])},
                             {"lift_std_N", std_dev(patch_fy[w])},
                             {"cd_mean", mean(patch_fx[w]) / qdyn},
                             {"cl_mean", clm},
                             {"cl_rms", clr},
                             {"strouhal", f_shed * c.reference_length_m / c.speed_mps},
                             {"shedding_frequency_Hz", f_shed},
                             {"samples", cl_w.size()}};
  }
  j["forces_total"] = {{"mean_N", mean(fx_hist)},
                         {"std_N", std_dev(fx_hist)},
                         {"lift_mean_N", mean(fy_hist)},
                         {"lift_std_N", std_dev(fy_hist)},
                         {"cd_mean", mean(cd_hist)},
                         {"cl_mean", cl_mean},
                         {"cl_rms", cl_rms},
                         {"strouhal", f_shed * c.reference_length_m / c.speed_mps},
                         {"shedding_frequency_Hz", f_shed},
                         {"samples", cd_hist.size()}};
  j["status"] = "ok";
  if (p_samples > 0) {
    const hifi::SurfacePressure sp = hifi::surface_pressure(flow, walls.front(), 0.0, c.speed_mps);
    CsvTable t;
    t.metadata = {{"averaged_from_s", format_value(c.spin_up_s)}, {"samples", std::to_string(p_samples)}};
    t.add_column("arclength_m", sp.arclength_m);
    t.add_column("x_m", sp.x_m);
    t.add_column("y_m", sp.y_m);
    std::vector<double> cp(p_sum.size());
    for (std::size_t k = 0; k < cp.size(); ++k) cp[k] = p_sum[k] / double(p_samples);
    t.add_column("cp_mean", cp);
    write_csv(dir / "timeseries" / "surface_cp.csv", t);
  }
  write_json_atomic(dir / "summary.json", j);
  std::snprintf(line, sizeof line, "forces after %.3g s: Cd %.4f, Cl mean %.4f, Cl rms %.4f, St %.4f; %.3g us per cell-step",
                c.spin_up_s, mean(cd_hist), cl_mean, cl_rms, f_shed * c.reference_length_m / c.speed_mps,
                j["timing"]["us_per_cell_step"].get<double>());
  log.info(line);
  return j;
}

}  // namespace panto::app
