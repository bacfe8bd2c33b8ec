#include "app/run_dir.h"

#include <csignal>
#include <fcntl.h>
#include <fstream>
#include <sys/types.h>
#include <unistd.h>

#include "core/error.h"

namespace panto::app {
namespace fs = std::filesystem;

const std::vector<std::string>& run_entries() {
  static const std::vector<std::string> entries = {
      "summary.json", "log.txt",    "case.resolved.toml", "timeseries", "fields",     "sampled",   "snapshots",
      "checkpoint",   "points",     "sweep.csv",          "images",     "report.html", "comparison.csv"};
  return entries;
}

std::vector<std::string> earlier_run_entries(const fs::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return found;
  for (const auto& e : run_entries())
    if (fs::exists(dir / e, ec)) found.push_back(e);
  return found;
}

void prepare_run_directory(const fs::path& dir, bool continuing, bool force) {
  const std::vector<std::string> found = earlier_run_entries(dir);
  if (found.empty() || continuing) return;
  if (!force) {
    std::string list;
    for (std::size_t i = 0; i < found.size() && i < 4; ++i) list += (i ? ", " : "") + found[i];
    throw InputError("--out", "\"" + dir.string() + "\"",
                     "a new directory: it holds an earlier run (" + list +
                         (found.size() > 4 ? ", ..." : "") +
                         "); give --force to clear it, or --set output.restart=latest to continue a hifi run");
  }
  for (const auto& e : found) fs::remove_all(dir / e);
}

namespace {

bool alive(long pid) { return pid > 0 && (::kill(pid_t(pid), 0) == 0 || errno == EPERM); }

}  // namespace

RunLock::RunLock(const fs::path& dir) : file_(dir / ".panto.lock") {
  fs::create_directories(dir);
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd >= 0) {
      const std::string pid = std::to_string(::getpid()) + "\n";
      const ssize_t written = ::write(fd, pid.data(), pid.size());
      ::close(fd);
      if (written != ssize_t(pid.size())) throw IoError("cannot write " + file_.string());
      return;
    }
    long owner = 0;
    std::ifstream(file_) >> owner;
    if (alive(owner) && owner != long(::getpid()))
      throw InputError("--out", "\"" + dir.string() + "\"",
                       "a directory no other run is writing (panto pid " + std::to_string(owner) + " holds " +
                           file_.string() + ")");
    std::error_code ec;
    fs::remove(file_, ec);  // stale: its process is gone
  }
  throw IoError("cannot take " + file_.string());
}

RunLock::~RunLock() {
  std::error_code ec;
  fs::remove(file_, ec);
}

}  // namespace panto::app
