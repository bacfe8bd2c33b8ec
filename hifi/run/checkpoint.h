// The restart state of a flow run, one versioned format (RUN/checkpoint/state_NNNNNNNN.bin):
//
//   "pan3"                 u32 magic (format 3: named records)
//   step                   i64
//   flow                   FlowSolver::save (the fields, their old time levels, the pressure
//                          hierarchy's aggregates), then SstModel::save when the run is turbulent
//   records, to the end    each: i64 name length, name, i64 byte count, bytes
//
// The records are the run's own state besides the flow: "driver" (the motion driver's:
// structure, coupling relaxation, hold averages) and "recorder" (JSON: the field and snapshot
// indexes, the surface-pressure sums). A file is written beside its final name and renamed,
// so a run stopped mid-write keeps its last complete checkpoint.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <map>
#include <string>

namespace panto::hifi {

class FlowSolver;
class SstModel;

struct Checkpoint {
  long step = 0;
  std::map<std::string, std::string> records;  ///< name → bytes
  /// The record `name`, or "" when the file has none.
  const std::string& record(const std::string& name) const;
};

/// "state_00000120.bin"
std::string checkpoint_file_name(long step);

/// Test-only fault injection from the environment: PANTO_FAULT_KILL_AFTER_STEP=K ends the
/// process as a kill would (no flush) after step K; PANTO_FAULT_KILL_IN_CHECKPOINT=K ends it
/// midway through writing the checkpoint of step K. Unset: nothing.
void fault_kill_after_step(long step);
void fault_kill_in_checkpoint_write(std::ostream& o, long step);

/// Writes RUN/checkpoint/state_<step>.bin atomically and keeps the newest `keep` files.
void write_checkpoint(const std::filesystem::path& run_dir, long step, const FlowSolver& flow, const SstModel* sst,
                      const std::map<std::string, std::string>& records, int keep);

/// The newest checkpoint of a run directory; InputError on `output.restart` when there is none.
std::filesystem::path latest_checkpoint(const std::filesystem::path& run_dir);

/// Loads the flow (and turbulence) state into solvers built from the same case and returns
/// the step and the records. InputError on `output.restart` for a file that is missing, of
/// another format or version, truncated, or of another grid.
Checkpoint read_checkpoint(const std::filesystem::path& file, FlowSolver& flow, SstModel* sst);

}  // namespace panto::hifi
