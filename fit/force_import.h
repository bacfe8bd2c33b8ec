// Force histories computed elsewhere (OpenFOAM, Fluent, a CSV), read into one typed table
// and paired with the motion that produced them, so that a run made with another CFD code
// becomes a fit::TrainingRun at the model's sample time.
//
// Formats, by the layout each writer's source produces (tests/data/openfoam/README.md):
//  - OpenFOAM `forces` function object, postProcessing/<name>/<startTime>/
//      openfoam.com v1706–v2112  force.dat, moment.dat: `t (total) (pressure) (viscous) [(porous)]`
//      openfoam.com v2206+       force.dat, moment.dat: `t tx ty tz px py pz vx vy vz [..]`
//      OpenFOAM.org (≤ 13)       forces.dat: `t ((p) (v) [(porous)]) ((p) (v) [(porous)])`, force
//                                 then moment; no total column (the importer adds p + v [+ porous])
//    Columns: force_{total,pressure,viscous,porous}_{x,y,z} (N), moment_…_{x,y,z} (N*m), in the
//    function object's frame (CofR in the metadata). A directory holding force.dat and
//    moment.dat gives both in one table.
//  - OpenFOAM `forceCoeffs`: coefficient.dat (openfoam.com, all columns the header names) and
//    forceCoeffs.dat (OpenFOAM.org: Cm Cd Cl Cl(f) Cl(r)); columns as named, unit "1", with
//    the header's magUInf, lRef, Aref in the metadata (the header has no density).
//  - Fluent report files (.out): quoted title lines, a `("Time Step" "lift-rep" … "flow-time")`
//    line, numeric rows; time from "flow-time", or "Time Step" × a given step.
//  - CSV with one header row, units in the names (`Fy_N_per_m`, `lift [N]`, `y (m)`) and `#`
//    metadata lines (core/csv.h); motion columns may sit in the same file.
//
// Restarts: OpenFOAM writes one directory per start time; the directories are merged in
// time order and, where their times overlap, the later directory's rows replace the earlier
// ones (they are the continued run). After merging, time must increase strictly.
//
// Every failure on bad input is one InputError line naming the file and the line (for a
// cell, its column and value) and what was expected.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "fit/training_set.h"

namespace panto::fit {

/// A time series read from a force file: time, and named columns with their units.
struct ForceTable {
  std::string format;                           ///< the layout recognised, e.g. "OpenFOAM forces (openfoam.com v1706-v2112)"
  std::vector<std::filesystem::path> files;     ///< the files read, in merge order
  std::vector<std::pair<std::string, std::string>> metadata;  ///< header values (CofR, magUInf, lRef, Aref, title)
  std::vector<double> time_s;
  std::vector<Channel> channels;                ///< name and unit of each column ("" = the file does not say)
  std::vector<std::vector<double>> columns;     ///< columns[j][i]: column j at time_s[i]
  std::vector<int> row_file;                    ///< index into `files` of each row's origin
  std::vector<int> row_line;                    ///< 1-based line of each row in that file

  std::size_t rows() const { return time_s.size(); }
  bool has(const std::string& name) const;
  /// Index of the column; InputError naming the table's files and columns if absent.
  std::size_t index(const std::string& name) const;
  const std::vector<double>& column(const std::string& name) const { return columns[index(name)]; }
  const std::string& unit(const std::string& name) const { return channels[index(name)].unit; }
  /// The header value `key`; InputError naming the files if the header has none.
  const std::string& meta(const std::string& key) const;
  /// "file:line" of row i, for messages.
  std::string where(std::size_t row) const;
  /// Appends a column of rows() values (InternalError for another length or a name in use).
  void add_column(Channel channel, std::vector<double> values);
};

/// Options for Fluent report files, which name their columns but give no units.
struct FluentReportOptions {
  /// Unit of each report column, e.g. {{"lift-rep", "N"}}; others keep "" (unstated).
  std::map<std::string, std::string> units;
  /// For a file with "Time Step" and no "flow-time": t = step × time_step_s (0: refuse).
  double time_step_s = 0;
};

/// OpenFOAM function-object output: `path` is postProcessing/<name> (its start-time
/// directories merged) or one .dat file. Recognises the layout from the header.
ForceTable read_openfoam(const std::filesystem::path& path);

/// A Fluent report file. Rows that repeat the previous flow-time (a report written every
/// iteration of a transient run) are replaced by the last one, the converged iteration.
ForceTable read_fluent_report(const std::filesystem::path& path, const FluentReportOptions& options = {});

/// A comma-separated file with one header row: the time column is `time_s`, `time [s]`,
/// `time (s)` (or `t`/`flow-time` so written; ms converted to s); the units of the other
/// columns are read from their names: a bracketed unit (`lift [N]`, the name becomes `lift`)
/// or one of panto's suffixes (`_s _ms _m _mm _mps _mps2 _N _N_per_m _Nm _Nm_per_m _Pa _rad
/// _deg _Hz`, the name is kept whole: `Fy_N_per_m`); other names have unit "".
ForceTable read_force_csv(const std::filesystem::path& path);

/// Any of the above, by what the path is: a directory or a .dat file → OpenFOAM, a file whose
/// first line is a quoted title → Fluent, a .csv → CSV; anything else is an InputError.
ForceTable read_force_history(const std::filesystem::path& path, const FluentReportOptions& fluent = {});

/// The tables of successive restarts merged: where a later part's first time is at or before
/// the end of the rows so far, those rows from that time on are replaced by the later part's.
/// Parts must have the same columns and header values; InputError naming the file otherwise,
/// and for a time that does not increase strictly after the merge.
ForceTable merge_restarts(std::vector<ForceTable> parts);

/// ½ ρ U² A from the header's magUInf and Aref and the case's density (OpenFOAM's rhoInf),
/// in N: the force that a coefficient of 1 stands for.
double reference_force_N(const ForceTable& coefficients, double density_kg_per_m3);

/// The coefficient table with forces added: for each force coefficient C<x> (Cd, Cl, Cs and
/// their (f)/(r) parts) a column F<x> = C<x>·reference_force_N (N), for each moment
/// coefficient Cm<x> a column M<x> = Cm<x>·reference_force_N·reference_length_m (N*m).
ForceTable forces_from_coefficients(const ForceTable& coefficients, double reference_force_N,
                                    double reference_length_m);

/// The table with forces and moments per unit span: a 2D CFD case's forces act on its depth
/// (`span_m`, the mesh's thickness), the surrogate's outputs are N/m. Columns in N become
/// N/m, in N*m become N*m/m; others are kept.
ForceTable per_span(const ForceTable& table, double span_m);

/// The rows with t_min_s ≤ t ≤ t_max_s (e.g. to drop a CFD run's spin-up).
ForceTable between(const ForceTable& table, double t_min_s, double t_max_s);

/// The forces with the motion's columns (all but time, or those listed) interpolated linearly
/// onto the force times. A force time before the motion's first or after its last by more
/// than tolerance_s is an InputError naming the force file's line and the motion's range
/// (within the tolerance the end segment is extended). A column name in both is an error.
ForceTable pair_motion(const ForceTable& forces, const ForceTable& motion, double tolerance_s = 0,
                       const std::vector<std::string>& motion_columns = {});

/// The table on t_k = t_0 + k·sample_time_s, anti-aliased as fit::decimate does: rows spaced
/// uniformly (within 1e-6 of the mean step) at Ts/M, M whole, are low-passed and decimated;
/// otherwise they are first interpolated linearly onto a grid of step Ts/M, M = ⌈Ts/Δt_max⌉.
ForceTable resample(const ForceTable& table, double sample_time_s,
                    double cutoff_fraction_of_nyquist = kDefaultCutoffFractionOfNyquist);

/// A training run for `set`: the table resampled to the set's sample time, its columns
/// `input_columns[i]` as the set's input i and `output_columns[j]` as output j. Each column's
/// unit must be the channel's (InputError naming the column, both units and the file; a column
/// of unstated unit too: convert it first, e.g. with per_span).
TrainingRun to_training_run(const ForceTable& table, const TrainingSet& set,
                            const std::vector<std::string>& input_columns,
                            const std::vector<std::string>& output_columns, std::string run_name,
                            std::string case_hash = "",
                            double cutoff_fraction_of_nyquist = kDefaultCutoffFractionOfNyquist);

}  // namespace panto::fit
