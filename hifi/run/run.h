// The hifi run library: a flow case from its typed config to a run directory, without the
// command line, for the CLI, tests, the surrogate's training runs and the optimiser's
// verification. `run_flow` builds the grid, the solvers and the motion driver, continues from
// a checkpoint when asked, steps to the end time with the recorder writing the time series,
// fields, snapshots and checkpoints, and returns what happened as data (STYLE.md §6; in the
// manner of ceres::Solver::Summary): a diverging run returns status kDiverged with the reason,
// having kept everything it wrote.
#pragma once

#include <filesystem>
#include <string>

#include "core/json.h"
#include "core/log.h"
#include "hifi/run/hifi_case.h"

namespace panto::hifi {

struct FlowRunOptions {
  bool quiet = false;      ///< no progress line
  Json parameters = Json::object();  ///< the values a sweep or optimiser set (summary "parameters")
  Log* log = nullptr;      ///< where the run's lines go (none: the terminal)
};

enum class FlowRunStatus {
  kOk,        ///< ran to the end time
  kDiverged,  ///< stopped: non-finite fields, a pressure solve failing step after step, a
              ///< Courant number above solver.max_courant, or orphan cells
  kInterrupted,  ///< stopped by SIGINT/SIGTERM (core/interrupt.h) after a whole step, with a
                 ///< checkpoint there: continue with output.restart = "latest"
};

struct FlowRunSummary {
  FlowRunStatus status = FlowRunStatus::kOk;
  std::string message;     ///< why it stopped ("" when ok): "step N, t = T s: reason"
  int signal = 0;          ///< kInterrupted: the signal
  long steps = 0;          ///< steps run (this session: a restart counts from its checkpoint)
  long last_step = 0;      ///< the step the run ended at
  double simulated_s = 0;  ///< the flow time reached
  double wall_s = 0;
  /// summary.json: the stable keys of docs/summary_keys.md ("status" and "error" included).
  Json json;
  bool ok() const { return status == FlowRunStatus::kOk; }
  /// One line: "ok: 400 steps to t = 2 s in 12 s", or the reason it stopped.
  std::string brief() const;
};

/// Runs the case into `run_dir`. Throws InputError for input that is found bad only now (a
/// checkpoint of another case, orphan cells at the start); a failure while stepping is
/// returned, not thrown.
FlowRunSummary run_flow(const HifiCase& c, const std::filesystem::path& run_dir, const FlowRunOptions& options = {});

}  // namespace panto::hifi
