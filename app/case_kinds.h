// The kinds of case `panto run` knows ([case] kind), registered in the app layer: each says how
// to read and validate its sections and how to run one point into a run directory. The layers
// below stay apart: pcs never links hifi or the surrogate, and a new kind (the surrogate's
// training, a design optimisation) registers here instead of being compared as a string in
// the driver code.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/json.h"
#include "core/log.h"

namespace panto::app {

/// One point to run: its run directory (created, log.txt open) and what a sweep set.
struct RunPoint {
  std::filesystem::path dir;
  bool quiet = false;
  Json parameters = Json::object();
  Log* log = nullptr;
};

struct CaseKind {
  std::string name;         ///< the [case] kind value
  std::string description;  ///< one line for --help
  /// Reads every section of the kind from `config` (recording defaults) and checks all that
  /// can be checked before running; writes no file. Throws InputError naming the field.
  std::function<void(Config& config)> validate;
  /// Runs a point: `config` holds its values (validated). Writes case.resolved.toml,
  /// summary.json and the kind's files into point.dir and returns the summary; throws
  /// std::runtime_error after writing what it had when the run fails.
  std::function<Json(Config& config, const RunPoint& point)> run;
  /// The terminal table of a finished single run ("" for none).
  std::function<std::string(const Json& summary)> report;
};

/// The registry; the built-in kinds ("pcs", "hifi") are registered on first use. A kind's
/// name must also be a choice of the key table's `case.kind` (core/case_keys.cpp), which
/// validates the key before the registry is asked.
class CaseKinds {
 public:
  static CaseKinds& instance();
  void add(CaseKind kind);
  /// The kind of a case document ([case] kind, default "pcs"); InputError naming case.kind
  /// and the registered kinds for an unknown one.
  const CaseKind& of(Config& config) const;
  const CaseKind* find(const std::string& name) const;
  std::vector<std::string> names() const;

 private:
  CaseKinds();
  std::vector<CaseKind> kinds_;
};

}  // namespace panto::app
