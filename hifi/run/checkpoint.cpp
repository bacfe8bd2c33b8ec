#include "hifi/run/checkpoint.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <vector>

#include "core/error.h"
#include "hifi/flow/flow_solver.h"
#include "hifi/flow/sst.h"

namespace panto::hifi {
namespace fs = std::filesystem;

namespace {

constexpr std::uint32_t kMagic = 0x70616e33;       // "pan3": named records
constexpr std::uint32_t kMagicPan2 = 0x70616e32;   // structure bytes and a JSON tail
constexpr std::uint32_t kMagicPan1 = 0x70616e31;   // no fringe mass correction state
constexpr std::int64_t kMaxRecord = std::int64_t(1) << 32;

std::vector<fs::path> checkpoints_in(const fs::path& run_dir) {
  std::vector<fs::path> all;
  if (fs::exists(run_dir / "checkpoint"))
    for (const auto& e : fs::directory_iterator(run_dir / "checkpoint"))
      if (e.path().extension() == ".bin") all.push_back(e.path());
  std::sort(all.begin(), all.end());
  return all;
}

void write_bytes(std::ostream& o, const std::string& s) {
  const std::int64_t n = std::int64_t(s.size());
  o.write(reinterpret_cast<const char*>(&n), sizeof n);
  o.write(s.data(), std::streamsize(n));
}

}  // namespace

const std::string& Checkpoint::record(const std::string& name) const {
  static const std::string none;
  const auto it = records.find(name);
  return it == records.end() ? none : it->second;
}

std::string checkpoint_file_name(long step) {
  char b[40];
  std::snprintf(b, sizeof b, "state_%08ld.bin", step);
  return b;
}

namespace {

long fault_step(const char* variable) {
  const char* v = std::getenv(variable);  // read each time: a forked test child sets it late
  return v ? std::atol(v) : -1L;
}

}  // namespace

void fault_kill_after_step(long step) {
  if (step == fault_step("PANTO_FAULT_KILL_AFTER_STEP")) std::_Exit(137);  // as SIGKILL: nothing flushed, nothing closed
}

void fault_kill_in_checkpoint_write(std::ostream& o, long step) {
  if (step != fault_step("PANTO_FAULT_KILL_IN_CHECKPOINT")) return;
  o.flush();  // the first part of the file is on disk, the rest never comes
  std::_Exit(137);
}

void write_checkpoint(const fs::path& run_dir, long step, const FlowSolver& flow, const SstModel* sst,
                      const std::map<std::string, std::string>& records, int keep) {
  fs::create_directories(run_dir / "checkpoint");
  const fs::path path = run_dir / "checkpoint" / checkpoint_file_name(step);
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream o(tmp, std::ios::binary);
    o.write(reinterpret_cast<const char*>(&kMagic), sizeof kMagic);
    const std::int64_t s = step;
    o.write(reinterpret_cast<const char*>(&s), sizeof s);
    flow.save(o);
    fault_kill_in_checkpoint_write(o, step);
    if (sst) sst->save(o);
    for (const auto& [name, bytes] : records) {
      write_bytes(o, name);
      write_bytes(o, bytes);
    }
    o.close();
    if (!o) throw IoError("cannot write checkpoint '" + tmp.string() + "': " + std::strerror(errno));
  }
  fs::rename(tmp, path);
  std::vector<fs::path> all = checkpoints_in(run_dir);
  while (int(all.size()) > keep) {
    fs::remove(all.front());
    all.erase(all.begin());
  }
}

fs::path latest_checkpoint(const fs::path& run_dir) {
  const std::vector<fs::path> all = checkpoints_in(run_dir);
  if (all.empty()) throw InputError("output.restart", "\"latest\"", "no checkpoint in " + (run_dir / "checkpoint").string());
  return all.back();
}

Checkpoint read_checkpoint(const fs::path& path, FlowSolver& flow, SstModel* sst) {
  const std::string field = "output.restart", value = "\"" + path.string() + "\"";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(field, value, "cannot open this checkpoint");
  std::uint32_t magic = 0;
  in.read(reinterpret_cast<char*>(&magic), sizeof magic);
  if (magic == kMagicPan1 || magic == kMagicPan2)
    throw InputError(field, value,
                     "a checkpoint of the current format (this one is of an earlier version: run the case from the start)");
  if (magic != kMagic) throw InputError(field, value, "a panto checkpoint (this file is not one)");
  Checkpoint cp;
  std::int64_t step = 0;
  in.read(reinterpret_cast<char*>(&step), sizeof step);
  try {
    flow.load(in);
    if (sst) sst->load(in);
  } catch (const std::runtime_error& e) {
    throw InputError(field, value, std::string("a checkpoint of this case: ") + e.what());
  }
  cp.step = long(step);
  auto read_bytes = [&](std::string& s, bool at_record_start) {
    std::int64_t n = 0;
    if (!in.read(reinterpret_cast<char*>(&n), sizeof n)) {
      if (at_record_start && in.gcount() == 0) return false;  // the end of the file
      throw InputError(field, value, "a complete checkpoint (this one is truncated)");
    }
    if (n < 0 || n > kMaxRecord) throw InputError(field, value, "a checkpoint that is not damaged");
    s.resize(std::size_t(n));
    if (!in.read(s.data(), std::streamsize(n))) throw InputError(field, value, "a complete checkpoint (this one is truncated)");
    return true;
  };
  for (std::string name; read_bytes(name, true);) read_bytes(cp.records[name], false);
  return cp;
}

}  // namespace panto::hifi
