// Comparison of a run (or each point of a sweep) with published reference values, the
// table a study prints: ours, each reference source, and the deviations per statistic, per
// point and overall. Reference files are CSV:
//   # source: ...                           metadata
//   pan_head_mass_kg,sim/contact_force.max_N,lit/contact_force.max_N,...
// A column "<source>/<summary key>" holds that source's value of the summary key; the
// columns without a "/" match the sweep parameters of a point (by name and value).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/case_keys.h"
#include "core/config.h"
#include "core/csv.h"
#include "core/json.h"
#include "core/log.h"

namespace panto::app {

struct CompareSpec {
  std::filesystem::path reference_csv;
  CsvTable table;
  std::vector<std::string> sources;     ///< "sim", "lit", in column order
  std::vector<std::string> statistics;  ///< summary keys, in column order
  std::vector<std::string> match;       ///< parameter columns
  std::string title;
};

/// Reads [compare] (reference_csv = "..."); nullopt when the case has none.
std::optional<CompareSpec> read_compare_spec(ConfigSection root, const Config& config);

/// Value at a dotted path of a summary ("contact_force.max_N"); NaN if absent.
double json_number(const Json& j, const std::string& dotted);

/// Prints the table, writes RUN/comparison.csv, returns the summary's `comparison` object:
/// { "<source>": { mean_deviation_percent, max_deviation_percent, per_statistic: {...},
///   per_point: [...] } }. Deviation = |ours − reference| / |reference| · 100.
Json compare_with_reference(const CompareSpec& spec, const std::filesystem::path& out_dir,
                            const std::vector<Json>& point_parameters,
                            const std::vector<Json>& point_summaries, Log& log);

}  // namespace panto::app
