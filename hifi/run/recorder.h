// What a flow run writes while it runs (DESIGN.md "Files a run writes"): the time series
// (RUN/timeseries/*.csv, units in the header), ParaView fields (RUN/fields/*.vts + fields.pvd)
// and POD snapshots (RUN/snapshots/). A run continued from a checkpoint keeps the rows of its
// time series up to the checkpoint and appends to them, so that files and statistics cover the
// whole run; the field and snapshot indexes and the surface-pressure sums travel in the
// checkpoint (`save`/`load`).
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "core/csv.h"
#include "core/json.h"
#include "hifi/overset/overset.h"
#include "hifi/run/sampled_field.h"
#include "hifi/run/snapshot_io.h"

namespace panto::hifi {

class FlowSystem;

/// One CSV time series of a run: each row is written and kept, so the run's statistics read
/// the same numbers as the file (17 significant digits: a round trip is exact).
class TimeSeries {
 public:
  TimeSeries(const std::filesystem::path& path, const std::vector<std::string>& columns,
             const std::vector<std::pair<std::string, std::string>>& metadata, const CsvTable& earlier_rows);
  void row(const std::vector<double>& values);
  /// Every row of the run so far, those kept from before a restart included.
  const CsvTable& table() const { return rows_; }
  /// The column's values from time `t0_s` on (the statistics window after spin-up).
  std::vector<double> column_from(const std::string& name, double t0_s) const;
  std::size_t earlier_rows() const { return earlier_; }
  void flush() { writer_.flush(); }

 private:
  CsvWriter writer_;
  CsvTable rows_;
  std::size_t earlier_ = 0;
};

class Recorder {
 public:
  /// Writes into `run_dir`; `step0` > 0 continues a run whose checkpoint is at `time0_s`.
  Recorder(std::filesystem::path run_dir, long step0, double time0_s, double dt_s);

  /// Opens RUN/timeseries/<name>.csv. Continuing a run, the file's rows up to the checkpoint
  /// are kept; InputError on output.restart if it has other columns.
  TimeSeries& open(const std::string& name, const std::vector<std::string>& columns,
                   const std::vector<std::pair<std::string, std::string>>& metadata = {});
  TimeSeries& series(const std::string& name);
  const TimeSeries& series(const std::string& name) const;
  bool has(const std::string& name) const { return series_.count(name) > 0; }
  void flush();

  /// RUN/fields/fields_<step>[_<block>].vts for every block and the fields.pvd index.
  void write_fields(const FlowSystem& fs, long step);
  /// RUN/snapshots/snapshot_<step>.npy: (u, v, p) of every cell, with the cells' geometry,
  /// types and the components' poses (hifi/run/snapshot_io.h).
  void write_snapshot(const FlowSystem& fs, long step);
  /// RUN/sampled/sampled_<step>.vti: the composite raster of the flow (hifi/run/sampled_field.h)
  /// over the case's output.sampled_window_m, and sampled.pvd, their ParaView time series.
  void write_sampled(const FlowSystem& fs, long step);
  /// Adds the surface pressure coefficient of `wall` now to the running mean.
  void add_surface_pressure(const FlowSystem& fs, const std::string& wall);
  /// RUN/timeseries/surface_cp.csv, the mean since `from_s` (nothing without samples).
  void write_surface_pressure(const FlowSystem& fs, const std::string& wall, double from_s) const;

  /// The indexes and sums a checkpoint keeps (JSON text), and their restoration.
  std::string save() const;
  void load(const std::string& state);

  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  long step0_;
  double t_keep_s_;  ///< rows up to here are kept on a restart (the checkpoint's time + ½Δt)
  std::map<std::string, std::unique_ptr<TimeSeries>> series_;
  std::vector<std::tuple<double, std::string, int>> pvd_, sampled_pvd_;
  Json snapshot_entries_ = Json::array();
  std::unique_ptr<SnapshotWriter> snapshots_;
  // the raster's sampler, and for a single grid the one-component assembly it samples through
  std::unique_ptr<OversetAssembler> single_grid_;
  OversetAssembly single_grid_assembly_;
  std::unique_ptr<FieldSampler> sampler_;
  std::vector<double> cp_sum_;
  long cp_samples_ = 0;
};

}  // namespace panto::hifi
