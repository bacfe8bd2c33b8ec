#include "app/run_case.h"

#include "app/run_dir.h"
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "app/case_kinds.h"
#include "app/compare.h"
#include "app/run_hifi.h"
#include "hifi/run/hifi_case.h"
#include "core/config.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/log.h"
#include "core/progress.h"
#include "pcs/pcs_case.h"
#include "pcs/simulation.h"

namespace panto::app {
namespace fs = std::filesystem;

namespace {

struct SweepParameter {
  std::string key;   ///< dotted config key it sets
  std::string name;  ///< column / parameters key
  std::vector<double> values;
};

struct SweepPoint {
  std::vector<std::pair<const SweepParameter*, double>> values;
};

std::vector<SweepParameter> read_sweep(ConfigSection s, std::string& mode, std::string* optimum = nullptr) {
  mode = s.string("mode", "grid", {"grid", "zip"});
  const std::string opt = s.string("optimum");
  if (optimum) *optimum = opt;
  std::vector<SweepParameter> out;
  for (ConfigSection p : s.sections("parameter")) {
    SweepParameter sp;
    sp.key = p.string("key");
    const auto dot = sp.key.find_last_of('.');
    sp.name = p.string("name", dot == std::string::npos ? sp.key : sp.key.substr(dot + 1));
    if (auto v = p.optional_numbers("values")) {
      sp.values = *v;
      for (const char* k : {"start", "stop", "count"})
        if (p.has(k)) p.fail(k, "give either values = [...] or start/stop/count, not both");
    } else {
      const double a = p.number("start"), b = p.number("stop");
      const long long n = p.integer("count", 5, 1, 100000);
      for (long long i = 0; i < n; ++i) sp.values.push_back(n == 1 ? a : a + (b - a) * double(i) / double(n - 1));
    }
    if (sp.values.empty()) p.fail("values", "expected at least one value");
    out.push_back(sp);
  }
  if (out.empty()) s.fail("parameter", "a [sweep] needs at least one [[sweep.parameter]] with key and values");
  if (mode == "zip")
    for (const auto& sp : out)
      if (sp.values.size() != out.front().values.size())
        s.fail("mode", "\"zip\" needs the same number of values for every parameter");
  return out;
}

std::vector<SweepPoint> expand(const std::vector<SweepParameter>& params, const std::string& mode) {
  std::vector<SweepPoint> pts;
  if (mode == "zip") {
    for (std::size_t i = 0; i < params.front().values.size(); ++i) {
      SweepPoint p;
      for (const auto& sp : params) p.values.emplace_back(&sp, sp.values[i]);
      pts.push_back(p);
    }
    return pts;
  }
  pts.push_back({});
  for (const auto& sp : params) {
    std::vector<SweepPoint> next;
    for (const auto& p : pts)
      for (double v : sp.values) {
        SweepPoint q = p;
        q.values.emplace_back(&sp, v);
        next.push_back(q);
      }
    pts = next;
  }
  return pts;
}

std::string fmt(double v, int prec = 2) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v;
  return s.str();
}

/// Reads every section of the case's kind into `config` and checks for unknown keys,
/// without running (sections read before, like [sweep], count as known).
void validate_case_in_place(Config& config) {
  CaseKinds::instance().of(config).validate(config);
  config.check_all_keys_used();
}

void validate_case(const Config& config) {
  Config probe = config.clone();
  validate_case_in_place(probe);
}

/// One full run of the case's kind into `dir`. The config must already hold the point's values.
Json run_single(Config& config, const fs::path& dir, bool quiet, const Json& parameters, Log& log) {
  return CaseKinds::instance().of(config).run(config, {.dir = dir, .quiet = quiet, .parameters = parameters, .log = &log});
}

std::string point_dir_name(std::size_t i) {
  char b[32];
  std::snprintf(b, sizeof b, "%03zu", i);
  return b;
}

/// A sweep's points, each one's config checked (a bad point stops the sweep before any run).
struct SweepPlan {
  std::string optimum;  ///< [sweep] optimum: the statistic to minimise over passing points, or "none"
  std::vector<SweepParameter> params;
  std::vector<SweepPoint> points;
  std::vector<Config> configs;
  std::vector<Json> parameters;
};

SweepPlan plan_sweep(Config& base, const Config& pristine) {
  SweepPlan plan;
  std::string mode;
  ConfigSection root = base.root();
  plan.params = read_sweep(root.section("sweep"), mode, &plan.optimum);
  plan.points = expand(plan.params, mode);
  validate_case_in_place(base);  // with [sweep] and [compare] read before
  for (const auto& p : plan.points) {
    Config c = pristine.clone();
    c.erase("sweep");
    c.erase("compare");
    Json pj = Json::object();
    for (const auto& [sp, v] : p.values) {
      c.set(sp->key, format_value(v));
      pj[sp->name] = v;
    }
    validate_case(c);
    plan.configs.push_back(std::move(c));
    plan.parameters.push_back(pj);
  }
  return plan;
}

Json run_sweep(const fs::path& case_file, const fs::path& out_dir, const RunOptions& opt, Config& base,
               SweepPlan& plan, const std::optional<CompareSpec>& spec, Log& log, bool resume);

// Test-only fault injection: PANTO_FAULT_KILL_BEFORE_POINT=K ends the process as a kill would
// when point K is about to start (the points before it finished).
void fault_kill_before_point(std::size_t i) {
  const char* v = std::getenv("PANTO_FAULT_KILL_BEFORE_POINT");
  if (v && std::atol(v) == long(i)) std::_Exit(137);
}

// The directory holds this very sweep (the same resolved case): run it again and only the
// points that did not finish run.
bool same_sweep(const fs::path& out_dir, const Config& base) {
  std::ifstream in(out_dir / "case.resolved.toml");
  if (!in || !fs::exists(out_dir / "points")) return false;
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  return text == base.resolved_toml() + "\n";
}

}  // namespace

namespace {

// A case file says what it is: its [case] table (name; kind "pcs", the default, or "hifi").
Config read_case_file(const fs::path& case_file) {
  Config c = Config::from_file(case_file);
  if (!c.root().has("case"))
    throw InputError("case file", "'" + case_file.string() + "'",
                     "a [case] table (name = \"...\", kind = \"pcs\" or \"hifi\"; pcs when kind is left out)");
  return c;
}

}  // namespace

Json run_case_file(const fs::path& case_file, const fs::path& out_dir, const RunOptions& opt) {
  Config base = read_case_file(case_file);
  for (const auto& o : opt.overrides) base.apply_override(o);
  const Config pristine = base.clone();  // before any default is written into `base`
  // Everything the case says is checked before any file is written: a bad case, or a bad
  // point of a sweep, leaves no run directory behind.
  ConfigSection root = base.root();
  const std::optional<CompareSpec> spec = read_compare_spec(root, base);
  const bool sweep = root.has("sweep");
  SweepPlan plan;
  if (sweep)
    plan = plan_sweep(base, pristine);
  else
    validate_case_in_place(base);
  // One run per directory: an earlier run is continued (a restart), cleared (--force) or refused.
  Config probe = pristine.clone();
  ConfigSection p = probe.root();
  const bool resume = sweep && !opt.force && same_sweep(out_dir, base);
  const bool continuing = resume || (p.has("output") && p.section("output").has("restart"));
  prepare_run_directory(out_dir, continuing, opt.force);
  const RunLock lock(out_dir);
  // A fresh log per run: what the terminal showed.
  std::error_code ec;
  fs::remove(out_dir / "log.txt", ec);
  Log log(out_dir / "log.txt");
  log.set_quiet(opt.quiet);
  log.info("panto run " + case_file.string() + " -> " + out_dir.string());
  if (sweep) return run_sweep(case_file, out_dir, opt, base, plan, spec, log, resume);

  const Json j = run_single(base, out_dir, opt.quiet, Json::object(), log);
  const std::string table = CaseKinds::instance().of(base).report(j);
  if (!table.empty()) log.info(table);
  log.info("wrote " + (out_dir / "summary.json").string() + " (" + fmt(j["timing"]["wall_s"].get<double>(), 3) +
           " s wall for " + fmt(j["timing"]["simulated_s"].get<double>(), 2) + " s simulated)");
  if (!spec) return j;
  Json with = j;
  with["comparison"] = compare_with_reference(*spec, out_dir, {Json::object()}, {j}, log);
  write_json_atomic(out_dir / "summary.json", with);
  return with;
}

namespace {

Json run_sweep(const fs::path& case_file, const fs::path& out_dir, const RunOptions& opt, Config& base,
               SweepPlan& plan, const std::optional<CompareSpec>& spec, Log& log, bool resume) {
  std::error_code ec;
  ConfigSection root = base.root();
  const std::vector<SweepParameter>& params = plan.params;
  const std::vector<SweepPoint>& points = plan.points;
  std::vector<Config>& configs = plan.configs;
  const std::vector<Json>& parameters = plan.parameters;
  write_text_atomic(out_dir / "case.resolved.toml", base.resolved_toml() + "\n");

  const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = std::max(1, std::min(opt.jobs > 0 ? opt.jobs : hw, int(points.size())));
  log.info("sweep: " + std::to_string(points.size()) + " points on " + std::to_string(jobs) +
           " threads, into " + (out_dir / "points").string());
  std::vector<Json> results(points.size());
  std::vector<std::string> errors(points.size());
  std::atomic<std::size_t> next{0}, done{0};
  Progress progress("sweep", double(points.size()), opt.quiet);
  std::mutex progress_mutex;
  // A resumed sweep keeps the points that finished (their summary.json says "ok").
  std::vector<bool> kept(points.size(), false);
  if (resume)
    for (std::size_t i = 0; i < points.size(); ++i) {
      const fs::path f = out_dir / "points" / point_dir_name(i) / "summary.json";
      if (!fs::exists(f)) continue;
      try {
        Json j = read_json(f);
        if (j.value("status", std::string()) == "ok") {
          results[i] = std::move(j);
          kept[i] = true;
        }
      } catch (const std::exception&) {
        // unreadable: the point runs again
      }
    }
  if (resume) {
    const long n = long(std::count(kept.begin(), kept.end(), true));
    log.info("sweep: resuming: " + std::to_string(n) + " of " + std::to_string(points.size()) +
             " points finished before, running the other " + std::to_string(long(points.size()) - n));
  }
  std::vector<bool> started(points.size(), false);
  auto worker = [&] {
    // SIGINT/SIGTERM: no new point starts; the running ones finish (a flow run checkpoints)
    for (std::size_t i; !interrupt_requested() && (i = next++) < points.size();) {
      started[i] = true;
      const fs::path dir = out_dir / "points" / point_dir_name(i);
      if (kept[i]) {
        std::lock_guard lock(progress_mutex);
        progress.update(double(++done));
        continue;
      }
      fault_kill_before_point(i);
      try {
        fs::remove_all(dir);  // what an unfinished point left
        fs::create_directories(dir);
        fs::remove(dir / "log.txt", ec);
        Log plog(dir / "log.txt");
        plog.set_quiet(true);
        results[i] = run_single(configs[i], dir, true, parameters[i], plog);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
      std::lock_guard lock(progress_mutex);
      progress.update(double(++done));
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < jobs; ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  progress.finish();
  if (const int signal = interrupt_requested()) {
    long finished = 0;
    for (std::size_t i = 0; i < points.size(); ++i) finished += kept[i] || (started[i] && errors[i].empty()) ? 1 : 0;
    Json j = {{"kind", "sweep"}, {"status", "interrupted"}, {"points_finished", finished}, {"points", long(points.size())}};
    write_json_atomic(out_dir / "summary.json", j);
    const std::string how = std::to_string(finished) + " of " + std::to_string(points.size()) +
                            " points finished; run the same command to run the others";
    log.warn("sweep interrupted: " + how);
    throw Interrupted("sweep interrupted: " + how, signal);
  }

  // ---- sweep.csv and the sweep summary
  const std::vector<std::string> stat_keys = {
      "contact_force.mean_N", "contact_force.std_N", "contact_force.max_N", "contact_force.min_N",
      "contact_force.range_N", "contact_force.stat_max_N", "contact_force.stat_min_N",
      "contact_force.loss_of_contact_percent", "contact_force.longest_loss_ms",
      "contact_force_filtered.mean_N", "contact_force_filtered.std_N", "contact_force_filtered.max_N",
      "contact_force_filtered.min_N", "contact_force_filtered.stat_max_N", "contact_force_filtered.stat_min_N",
      "contact_force_filtered.loss_of_contact_percent", "en50367.target_mean_N", "uplift.max_mm",
      "contact_point.amplitude_mm", "frequencies.contact_force_Hz", "frequencies.contact_point_Hz"};
  CsvTable sweep;
  sweep.metadata = {{"case", case_file.string()}, {"points", std::to_string(points.size())}};
  std::vector<double> idx;
  for (std::size_t i = 0; i < points.size(); ++i) idx.push_back(double(i));
  sweep.add_column("point", idx);
  for (const auto& sp : params) {
    std::vector<double> col;
    for (const auto& pj : parameters) col.push_back(pj[sp.name].get<double>());
    sweep.add_column(sp.name, col);
  }
  for (const auto& key : stat_keys) {
    std::vector<double> col;
    for (std::size_t i = 0; i < points.size(); ++i)
      col.push_back(errors[i].empty() ? json_number(results[i], key) : std::nan(""));
    sweep.add_column(key, col);
  }
  std::vector<double> en_pass;
  for (std::size_t i = 0; i < points.size(); ++i) {
    // a flow run's point has no EN 50367 verdict: NaN there
    const Json* pass = errors[i].empty() && results[i].contains("en50367") ? &results[i]["en50367"]["pass"] : nullptr;
    en_pass.push_back(pass && pass->is_boolean() ? (pass->get<bool>() ? 1.0 : 0.0) : (errors[i].empty() ? std::nan("") : 0.0));
  }
  sweep.add_column("en50367.pass", en_pass);
  // a point that failed: ok = 0, its statistics empty (NaN), its reason in the header
  std::vector<double> ok;
  for (std::size_t i = 0; i < points.size(); ++i) {
    ok.push_back(errors[i].empty() ? 1.0 : 0.0);
    if (!errors[i].empty()) {
      std::string reason = errors[i];
      std::replace(reason.begin(), reason.end(), '\n', ' ');
      sweep.metadata.emplace_back("point " + point_dir_name(i) + " failed", reason);
    }
  }
  sweep.add_column("ok", ok);
  write_csv(out_dir / "sweep.csv", sweep);

  Json summary;
  summary["kind"] = "sweep";
  summary["case"] = root.section("case").string("name", "pcs");
  summary["parameters"] = Json::object();
  for (const auto& sp : params) summary["parameters"][sp.name] = sp.values;
  summary["points"] = Json::array();
  double wall = 0, simulated = 0;
  long steps = 0;
  int failed = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    Json p = {{"dir", "points/" + point_dir_name(i)}, {"parameters", parameters[i]}};
    if (errors[i].empty()) {
      p["ok"] = true;
      if (results[i].contains("warnings") && !results[i]["warnings"].empty()) {
        p["warnings"] = results[i]["warnings"];
        for (const auto& w : results[i]["warnings"]) log.warn("point " + point_dir_name(i) + ": " + w.get<std::string>());
      }
      wall += results[i]["timing"]["wall_s"].get<double>();
      simulated += results[i]["timing"]["simulated_s"].get<double>();
      steps += results[i]["timing"]["steps"].get<long>();
    } else {
      p["ok"] = false;
      p["error"] = errors[i];
      ++failed;
      log.warn("point " + point_dir_name(i) + " failed: " + errors[i]);
    }
    summary["points"].push_back(p);
  }
  summary["timing"] = {{"wall_s", wall}, {"simulated_s", simulated}, {"steps", steps}};
  // The optimum, when the case asks for one: the smallest value of the statistic among the
  // points that pass EN 50367 (judged on the filtered force); none when no point passes.
  if (plan.optimum != "none") {
    const std::string& key = plan.optimum;
    std::optional<std::size_t> best;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!errors[i].empty() || en_pass[i] != 1.0) continue;
      const double v = json_number(results[i], key);
      if (std::isfinite(v) && (!best || v < json_number(results[*best], key))) best = i;
    }
    Json o = {{"of", key}, {"among", "points that pass EN 50367"}};
    if (best) {
      o["point"] = long(*best);
      o["dir"] = "points/" + point_dir_name(*best);
      o["parameters"] = parameters[*best];
      o["value"] = json_number(results[*best], key);
      log.info("sweep optimum: smallest " + key + " among the points that pass EN 50367: point " + point_dir_name(*best) +
               " (" + parameters[*best].dump() + "), " + format_value(o["value"].get<double>()));
    } else {
      o["point"] = nullptr;
      log.warn("sweep optimum: no point passes EN 50367, so none is named");
    }
    summary["optimum"] = o;
  }
  if (spec && failed == 0)
    summary["comparison"] = compare_with_reference(*spec, out_dir, parameters, results, log);
  write_json_atomic(out_dir / "summary.json", summary);
  log.info("wrote " + (out_dir / "sweep.csv").string() + " and " +
           (out_dir / "summary.json").string());
  if (failed)
    throw std::runtime_error(std::to_string(failed) + " of " + std::to_string(points.size()) +
                             " sweep points failed; see " + (out_dir / "summary.json").string());
  return summary;
}

}  // namespace

const char* run_help_example_case() {
  return R"([case]
name = "en50318_300"
[pantograph]
preset = "en50318"            # EN 50318 two-mass model: frame 15 kg, head 7.2 kg
uplift = "target"             # static uplift set for the mean force 0.00097 v^2 + 70
[catenary]                    # k(t) of paper Eq. 8, k0 from the mid-span string stiffness
span_m = 60                   # EN 50318 reference catenary: 60 m spans,
dropper_positions_m = [5, 10.5, 17, 23.5, 30, 36.5, 43, 49.5, 55]   # nine droppers,
wire_density_kg_per_m = 1.35  # contact wire 1.35 kg/m at
wire_tension_N = 20000        # 20 kN, messenger 16 kN
messenger_tension_N = 16000
[run]
speed_kmh = 300
window_unit = "span"          # statistics over whole spans:
run_in = 2                    # 2 spans discarded,
evaluation = 8                # 8 evaluated
)";
}

void validate_case_file(const fs::path& case_file, const std::vector<std::string>& overrides) {
  Config base = read_case_file(case_file);
  for (const auto& o : overrides) base.apply_override(o);
  const Config pristine = base.clone();
  ConfigSection root = base.root();
  read_compare_spec(root, base);
  if (root.has("sweep"))
    plan_sweep(base, pristine);
  else
    validate_case_in_place(base);
}

}  // namespace panto::app
