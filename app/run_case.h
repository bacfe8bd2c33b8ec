// `panto run`: reads a case, runs it (a single run or a sweep of runs), and writes the run
// directory of DESIGN.md. Library code so that tests run studies in-process.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "app/case_keys.h"
#include "core/json.h"

namespace panto::app {

struct RunOptions {
  std::vector<std::string> overrides;  ///< --set a.b=value, in order
  int jobs = 0;                        ///< parallel sweep points; 0 = all cores
  bool quiet = false;                  ///< no terminal output (log.txt still written)
  bool force = false;                  ///< clear an earlier run in out_dir first (app/run_dir.h)
};

/// Runs the case file into `out_dir` and returns its summary.json. Throws InputError for bad
/// input, std::runtime_error for a run that fails (after writing what it had).
Json run_case_file(const std::filesystem::path& case_file, const std::filesystem::path& out_dir,
                   const RunOptions& options);

/// Reads a case file as `run_case_file` does before it runs anything ([compare], [sweep] and
/// every point of a sweep, each section of the case's kind) and checks for unknown keys;
/// runs nothing and writes nothing. Throws InputError for bad input.
void validate_case_file(const std::filesystem::path& case_file, const std::vector<std::string>& overrides = {});

/// The worked case of `panto run --help`: the EN 50318 two-mass pantograph on a catenary of
/// the EN 50318 geometry, the k(t) catenary's k0 from the mid-span string stiffness (the
/// default, docs/catenary.md). A test runs it.
const char* run_help_example_case();

}  // namespace panto::app
