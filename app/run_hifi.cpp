#include "app/run_hifi.h"

#include <stdexcept>

#include "app/case_kinds.h"
#include "core/interrupt.h"
#include "hifi/run/hifi_case.h"
#include "hifi/run/run.h"

namespace panto::app {
namespace fs = std::filesystem;

Json run_hifi(Config& config, const fs::path& dir, bool quiet, const Json& parameters, Log& log) {
  ConfigSection root = config.root();
  const hifi::HifiCase c = hifi::HifiCase::from_config(root, config);
  root.section("case").string("kind");
  config.check_all_keys_used();
  fs::create_directories(dir / "timeseries");
  write_text_atomic(dir / "case.resolved.toml", config.resolved_toml() + "\n");
  const hifi::FlowRunSummary s = hifi::run_flow(c, dir, {.quiet = quiet, .parameters = parameters, .log = &log});
  write_json_atomic(dir / "summary.json", s.json);
  if (s.json.contains("warnings"))
    for (const auto& w : s.json["warnings"]) log.warn(w.get<std::string>());
  if (s.status == hifi::FlowRunStatus::kInterrupted) throw Interrupted("hifi " + c.name + " " + s.message, s.signal);
  if (!s.ok())
    throw std::runtime_error("hifi " + c.name + " diverged at " + s.message + "; kept " + dir.string() +
                             " (forces, fields and checkpoints written so far)");
  return s.json;
}

}  // namespace panto::app
