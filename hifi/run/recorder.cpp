#include "hifi/run/recorder.h"

#include <cstdio>
#include <fstream>

#include "core/error.h"
#include "core/vtk.h"
#include "hifi/flow/derived_fields.h"
#include "hifi/run/flow_system.h"
#include "hifi/flow/forces.h"

namespace panto::hifi {
namespace fs = std::filesystem;

namespace {

std::string step_name(long step) {
  char b[32];
  std::snprintf(b, sizeof b, "%08ld", step);
  return b;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

TimeSeries::TimeSeries(const fs::path& path, const std::vector<std::string>& columns,
                       const std::vector<std::pair<std::string, std::string>>& metadata, const CsvTable& earlier)
    : writer_(path, columns, metadata, 100) {
  rows_.names = columns;
  rows_.columns.assign(columns.size(), {});
  for (std::size_t r = 0; r < earlier.rows(); ++r) {
    std::vector<double> row;
    for (const auto& col : earlier.columns) row.push_back(col[r]);
    this->row(row);
  }
  earlier_ = earlier.rows();
}

void TimeSeries::row(const std::vector<double>& values) {
  writer_.row(values);
  for (std::size_t k = 0; k < values.size() && k < rows_.columns.size(); ++k) rows_.columns[k].push_back(values[k]);
}

std::vector<double> TimeSeries::column_from(const std::string& name, double t0_s) const {
  const std::vector<double>& t = rows_.columns.front();
  const std::vector<double>& v = rows_.column(name);
  std::vector<double> out;
  for (std::size_t r = 0; r < t.size(); ++r)
    if (t[r] >= t0_s - 1e-12) out.push_back(v[r]);
  return out;
}

// ---------------------------------------------------------------------------------------------

Recorder::Recorder(fs::path run_dir, long step0, double time0_s, double dt_s)
    : dir_(std::move(run_dir)), step0_(step0), t_keep_s_(time0_s + 0.5 * dt_s) {
  fs::create_directories(dir_ / "timeseries");
  // A continued run keeps the snapshots listed up to its checkpoint (as its time series keep
  // their rows); the files are where the run that wrote them left them.
  const fs::path index = dir_ / "snapshots" / "index.json";
  if (step0_ > 0 && fs::exists(index)) {
    std::ifstream in(index);
    const Json j = Json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (j.is_object() && j.contains("snapshots") && j.at("snapshots").is_array())
      for (const auto& e : j.at("snapshots"))
        if (e.contains("step") && e.at("step").get<long>() <= step0_) snapshot_entries_.push_back(e);
  }
}

TimeSeries& Recorder::open(const std::string& name, const std::vector<std::string>& columns,
                           const std::vector<std::pair<std::string, std::string>>& metadata) {
  fs::path path = dir_ / "timeseries" / name;
  path += ".csv";
  // Read before the writer opens (and truncates) the file: the rows up to the checkpoint.
  CsvTable earlier;
  // A file without a whole header line was never flushed: it was opened after the checkpoint
  // (every checkpoint flushes the open series) and holds nothing the continued run keeps.
  const auto has_header = [](const fs::path& p) {
    std::ifstream in(p);
    std::string line;
    while (std::getline(in, line))
      if (!in.eof() && !line.empty() && line[0] != '#') return true;  // a complete non-comment line
    return false;
  };
  if (step0_ > 0 && fs::exists(path) && has_header(path)) {
    const CsvTable t = read_csv_whole_lines(path);  // a killed run may have left half a row
    if (t.names != columns)
      throw InputError("output.restart", std::string(1, '"').append(path.string()).append(1, '"'),
                       "a time series with the columns this case writes (this one has other columns: a run of another case?)");
    earlier.names = t.names;
    earlier.columns.assign(t.names.size(), {});
    for (std::size_t r = 0; r < t.rows() && t.columns[0][r] <= t_keep_s_; ++r)
      for (std::size_t k = 0; k < t.names.size(); ++k) earlier.columns[k].push_back(t.columns[k][r]);
  }
  auto s = std::make_unique<TimeSeries>(path, columns, metadata, earlier);
  TimeSeries& ref = *s;
  series_[name] = std::move(s);
  return ref;
}

TimeSeries& Recorder::series(const std::string& name) {
  PANTO_CHECK(series_.count(name), "a time series opened before use");
  return *series_.at(name);
}

const TimeSeries& Recorder::series(const std::string& name) const {
  PANTO_CHECK(series_.count(name), "a time series opened before use");
  return *series_.at(name);
}

void Recorder::flush() {
  for (auto& [name, s] : series_) s->flush();
}

void Recorder::write_fields(const FlowSystem& system, long step) {
  const Mesh& mesh = system.mesh();
  const FlowSolver& flow = system.flow();
  const SstModel* sst = system.sst();
  const OversetAssembly* overset = system.assembly();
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
    // 0 hole, 1 field (calculated), 2 fringe (interpolated): hifi/overset/overset.h
    std::vector<double> type(n, 1.0);
    if (overset)
      for (std::size_t c = 0; c < n; ++c) type[c] = double(int(overset->type[off + c]));
    fields.push_back({"cellType", 1, type});
    const std::string file = "fields_" + step_name(step) + (mesh.blocks.size() > 1 ? "_" + blk.name : "") + ".vts";
    write_vts(dir_ / "fields" / file, blk.ni, blk.nj, blk.nodes, fields);
    pvd_.emplace_back(flow.time_s(), file, int(b));
  }
  write_pvd(dir_ / "fields" / "fields.pvd", pvd_);
}

void Recorder::write_snapshot(const FlowSystem& system, long step) {
  const Mesh& mesh = system.mesh();
  const FlowSolver& flow = system.flow();
  std::vector<int> block_component = system.grid().block_component;
  std::vector<OversetComponent> components;
  if (const OversetAssembler* a = system.assembler()) {
    components = a->components();
  } else {
    block_component.assign(mesh.blocks.size(), 0);
    components = {{"grid", 0}};
  }
  if (!snapshots_)
    snapshots_ = std::make_unique<SnapshotWriter>(dir_ / "snapshots", mesh, block_component, components, snapshot_entries_);
  std::vector<ComponentPose> poses;
  for (std::size_t k = 0; k < components.size(); ++k) poses.push_back(ComponentPose::of(system.poses().at(k)));
  snapshots_->write(step, flow.time_s(), flow.u(), flow.v(), flow.p(), mesh, system.assembly(), poses);
  snapshot_entries_ = snapshots_->entries();
}

void Recorder::write_sampled(const FlowSystem& system, long step) {
  const HifiCase& c = system.config();
  const Mesh& mesh = system.mesh();
  if (!sampler_) {
    RasterSpec spec;
    spec.x0_m = c.sampled_window_m[0];
    spec.x1_m = c.sampled_window_m[1];
    spec.y0_m = c.sampled_window_m[2];
    spec.y1_m = c.sampled_window_m[3];
    spec.nx = c.sampled_points[0];
    spec.ny = c.sampled_points[1];
    spec.validate("output.sampled_window_m");
    if (system.assembler()) {
      sampler_ = std::make_unique<FieldSampler>(spec, *system.assembler());
    } else {
      // a single grid: one component, its walls the bodies'
      single_grid_ = std::make_unique<OversetAssembler>(mesh, std::vector<int>(mesh.blocks.size(), 0),
                                                        std::vector<OversetComponent>{{"grid", 0}});
      std::vector<std::vector<Polygon>> walls(1);
      for (const auto& b : c.bodies) walls[0].push_back(b.polygon);
      single_grid_assembly_ = single_grid_->assemble(mesh, walls);
      sampler_ = std::make_unique<FieldSampler>(spec, *single_grid_);
      sampler_->update(mesh, single_grid_assembly_, walls);
    }
  }
  if (system.assembler()) sampler_->update(mesh, *system.assembly(), system.walls_W());
  const SampledFrame frame = sample_flow(*sampler_, system.flow(), step);
  char name[48];
  std::snprintf(name, sizeof name, "sampled_%08ld.vti", step);
  write_sampled_frame(dir_ / "sampled" / name, frame);
  sampled_pvd_.emplace_back(frame.time_s, name, 0);
  write_pvd(dir_ / "sampled" / "sampled.pvd", sampled_pvd_);
}

void Recorder::add_surface_pressure(const FlowSystem& system, const std::string& wall) {
  const SurfacePressure sp = surface_pressure(system.flow(), wall, 0.0, system.config().speed_mps);
  if (cp_sum_.empty()) cp_sum_.assign(sp.cp.size(), 0.0);
  for (std::size_t k = 0; k < sp.cp.size(); ++k) cp_sum_[k] += sp.cp[k];
  ++cp_samples_;
}

void Recorder::write_surface_pressure(const FlowSystem& system, const std::string& wall, double from_s) const {
  if (cp_samples_ == 0) return;
  const SurfacePressure sp = surface_pressure(system.flow(), wall, 0.0, system.config().speed_mps);
  CsvTable t;
  t.metadata = {{"averaged_from_s", format_value(from_s)}, {"samples", std::to_string(cp_samples_)}};
  t.add_column("arclength_m", sp.arclength_m);
  t.add_column("x_m", sp.x_m);
  t.add_column("y_m", sp.y_m);
  std::vector<double> cp(cp_sum_.size());
  for (std::size_t k = 0; k < cp.size(); ++k) cp[k] = cp_sum_[k] / double(cp_samples_);
  t.add_column("cp_mean", cp);
  write_csv(dir_ / "timeseries" / "surface_cp.csv", t);
}

std::string Recorder::save() const {
  Json fields = Json::array();
  for (const auto& [t, file, block] : pvd_) fields.push_back({t, file, block});
  Json sampled = Json::array();
  for (const auto& [t, file, block] : sampled_pvd_) sampled.push_back({t, file});
  const Json run{{"fields", fields}, {"sampled", sampled},
                 {"surface_cp_sum", cp_sum_}, {"surface_cp_samples", cp_samples_}};
  return run.dump();
}

void Recorder::load(const std::string& state) {
  if (state.empty()) return;
  const Json run = Json::parse(state);
  pvd_.clear();
  for (const auto& e : run.at("fields")) pvd_.emplace_back(e.at(0).get<double>(), e.at(1).get<std::string>(), e.at(2).get<int>());
  sampled_pvd_.clear();
  for (const auto& e : run.at("sampled")) sampled_pvd_.emplace_back(e.at(0).get<double>(), e.at(1).get<std::string>(), 0);
  cp_sum_ = run.at("surface_cp_sum").get<std::vector<double>>();
  cp_samples_ = run.at("surface_cp_samples").get<long>();
}

}  // namespace panto::hifi
