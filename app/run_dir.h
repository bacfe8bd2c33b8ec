// A run directory is one run's: a run into a directory that holds an earlier run refuses
// unless it continues it (output.restart) or --force clears it first, and two runs into one
// directory never write together (RUN/.panto.lock holds the owner's pid; a lock whose process
// is gone is stale and taken over).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace panto::app {

/// The entries a run writes into its directory (cleared by --force; nothing else is touched).
const std::vector<std::string>& run_entries();

/// The run entries `dir` holds (empty: a fresh or absent directory).
std::vector<std::string> earlier_run_entries(const std::filesystem::path& dir);

/// Refuses (InputError naming --out) a directory holding an earlier run unless `continuing`
/// (a restart) or `force`; with force, removes the run entries first.
void prepare_run_directory(const std::filesystem::path& dir, bool continuing, bool force);

/// Holds RUN/.panto.lock for its lifetime. InputError when a live process holds it.
class RunLock {
 public:
  explicit RunLock(const std::filesystem::path& dir);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  std::filesystem::path file_;
};

}  // namespace panto::app
