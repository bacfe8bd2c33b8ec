#include "app/run_case.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <mutex>
#include <sstream>
#include <thread>

#include "app/compare.h"
#include "app/run_hifi.h"
#include "hifi/hifi_case.h"
#include "core/config.h"
#include "core/csv.h"
#include "core/error.h"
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

std::vector<SweepParameter> read_sweep(ConfigSection s, std::string& mode) {
  mode = s.string("mode", "grid", {"grid", "zip"});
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

std::string pass_fail(bool ok) { return ok ? "pass" : "FAIL"; }

/// The terminal table of one pcs run.
std::string pcs_table(const Json& j) {
  std::ostringstream s;
  const auto& r = j["contact_force"];
  const auto& f = j["contact_force_filtered"];
  auto row = [&](const char* label, const char* key) {
    s << "  " << std::left << std::setw(26) << label << std::right << std::setw(10)
      << fmt(r[key].get<double>()) << std::setw(12) << fmt(f[key].get<double>()) << "\n";
  };
  s << "  contact force               raw (N)  0-" << fmt(f["lowpass_Hz"].get<double>(), 0)
    << " Hz (N)\n";
  row("mean", "mean_N");
  row("standard deviation", "std_N");
  row("max", "max_N");
  row("min", "min_N");
  row("statistical max (Fm+3s)", "stat_max_N");
  row("statistical min (Fm-3s)", "stat_min_N");
  row("loss of contact (%)", "loss_of_contact_percent");
  row("longest loss (ms)", "longest_loss_ms");
  const auto& en = j["en50367"];
  const double target = en["target_mean_N"].get<double>();
  s << "  EN 50367: mean " << fmt(r["mean_N"].get<double>()) << " N vs target " << fmt(target)
    << " N " << pass_fail(en["mean_ok"].get<bool>()) << "; sigma < 0.3 Fm "
    << pass_fail(en["std_ok"].get<bool>()) << "; Fmax < 350 N " << pass_fail(en["max_ok"].get<bool>())
    << "; amplitude " << fmt(j["contact_point"]["amplitude_mm"].get<double>()) << " mm < 80 mm "
    << pass_fail(en["amplitude_ok"].get<bool>()) << " => " << (en["pass"].get<bool>() ? "PASS" : "FAIL")
    << "\n";
  s << "  dominant frequency: contact force " << fmt(j["frequencies"]["contact_force_Hz"].get<double>(), 3)
    << " Hz, contact point " << fmt(j["frequencies"]["contact_point_Hz"].get<double>(), 3) << " Hz\n";
  return s.str();
}

/// The case kind ("pcs" or "hifi") of a case document.
std::string case_kind(Config& config) {
  Config probe = config.clone();
  return probe.root().section("case").string("kind", "pcs", {"pcs", "hifi"});
}

/// Reads every section of the case's kind into `config` and checks for unknown keys,
/// without running (sections read before, like [sweep], count as known).
void validate_case_in_place(Config& config) {
  ConfigSection root = config.root();
  if (root.section("case").string("kind", "pcs", {"pcs", "hifi"}) == "hifi")
    hifi::HifiCase::from_config(root, config);
  else
    pcs::PcsCase::from_config(root, config);
  config.check_all_keys_used();
}

void validate_case(const Config& config) {
  Config probe = config.clone();
  validate_case_in_place(probe);
}

/// One full pcs run into `dir`. The config must already hold the point's values.
Json run_single(Config& config, const fs::path& dir, bool quiet, const Json& parameters,
                Log& log) {
  if (case_kind(config) == "hifi") return run_hifi(config, dir, quiet, parameters, log);
  fs::create_directories(dir / "timeseries");
  ConfigSection root = config.root();
  const pcs::PcsCase c = pcs::PcsCase::from_config(root, config);
  root.section("case").string("kind", "pcs", {"pcs", "hifi"});
  config.check_all_keys_used();
  write_text_atomic(dir / "case.resolved.toml", config.resolved_toml() + "\n");

  auto table_aero = c.aero.make(c.pantograph.dof());
  auto frame_aero = c.make_frame_aero(*table_aero);
  pcs::AeroLoad* aero = frame_aero ? frame_aero.get() : table_aero.get();
  log.detail("case " + c.name + ": " + std::to_string(c.pantograph.dof()) + " masses, " +
             fmt(c.speed_kmh, 1) + " km/h, dt " + format_value(c.time_step_s) + " s, " +
             fmt(c.duration_s(), 3) + " s simulated, aero " + aero->describe());
  Progress progress("pcs " + c.name, c.duration_s(), quiet);
  const pcs::PcsResult r =
      pcs::run_pcs(c, *aero, [&](double t, double) { progress.update(t); });
  progress.finish();
  r.write_timeseries(dir / "timeseries" / "pcs.csv", c.output_stride);
  if (!r.failure.empty()) {
    // Keep what the run had: its histories up to the failure and a summary that says why.
    Json j = {{"kind", "pcs"}, {"case", c.name}, {"status", "diverged"}, {"error", r.failure},
              {"parameters", parameters},
              {"timing", {{"wall_s", r.wall_s}, {"simulated_s", r.time_s.empty() ? 0.0 : r.time_s.back()},
                          {"steps", r.steps}}}};
    write_json_atomic(dir / "summary.json", j);
    log.detail("error: " + r.failure);
    throw std::runtime_error("pcs " + c.name + ": " + r.failure + "; kept " + dir.string());
  }
  Json j = r.summary(c);
  j["status"] = "ok";
  j["parameters"] = parameters;
  j["timing"]["us_per_step"] = 1e6 * r.wall_s / double(std::max(1L, r.steps));
  write_json_atomic(dir / "summary.json", j);
  log.detail(pcs_table(j));
  return j;
}

std::string point_dir_name(std::size_t i) {
  char b[16];
  std::snprintf(b, sizeof b, "%03zu", i);
  return b;
}

}  // namespace

Json run_case_file(const fs::path& case_file, const fs::path& out_dir, const RunOptions& opt) {
  Config base = Config::from_file(case_file);
  for (const auto& o : opt.overrides) base.apply_override(o);
  fs::create_directories(out_dir);
  // A fresh log per run: what the terminal showed.
  std::error_code ec;
  fs::remove(out_dir / "log.txt", ec);
  Log log(out_dir / "log.txt");
  log.set_quiet(opt.quiet);
  log.info("panto run " + case_file.string() + " -> " + out_dir.string());

  const Config pristine = base.clone();  // before any default is written into `base`
  ConfigSection root = base.root();
  const std::optional<CompareSpec> spec = read_compare_spec(root, base);
  if (!root.has("sweep")) {
    const Json j = run_single(base, out_dir, opt.quiet, Json::object(), log);
    if (j["kind"] == "pcs") log.info(pcs_table(j));
    log.info("wrote " + (out_dir / "summary.json").string() + " (" +
             fmt(j["timing"]["wall_s"].get<double>(), 3) + " s wall for " +
             fmt(j["timing"]["simulated_s"].get<double>(), 2) + " s simulated)");
    if (spec) {
      const Json cmp = compare_with_reference(*spec, out_dir, {Json::object()}, {j}, log);
      Json with = j;
      with["comparison"] = cmp;
      write_json_atomic(out_dir / "summary.json", with);
      return with;
    }
    return j;
  }

  // ---- a sweep: validate every point before running any
  std::string mode;
  const std::vector<SweepParameter> params = read_sweep(root.section("sweep"), mode);
  const std::vector<SweepPoint> points = expand(params, mode);
  validate_case_in_place(base);  // with [sweep] and [compare] read above
  write_text_atomic(out_dir / "case.resolved.toml", base.resolved_toml() + "\n");

  std::vector<Config> configs;
  std::vector<Json> parameters;
  for (const auto& p : points) {
    Config c = pristine.clone();
    c.erase("sweep");
    c.erase("compare");
    Json pj = Json::object();
    for (const auto& [sp, v] : p.values) {
      c.set(sp->key, format_value(v));
      pj[sp->name] = v;
    }
    validate_case(c);  // a bad point stops the sweep before any run
    configs.push_back(std::move(c));
    parameters.push_back(pj);
  }

  const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = std::max(1, std::min(opt.jobs > 0 ? opt.jobs : hw, int(points.size())));
  log.info("sweep: " + std::to_string(points.size()) + " points on " + std::to_string(jobs) +
           " threads, into " + (out_dir / "points").string());
  std::vector<Json> results(points.size());
  std::vector<std::string> errors(points.size());
  std::atomic<std::size_t> next{0}, done{0};
  Progress progress("sweep", double(points.size()), opt.quiet);
  std::mutex progress_mutex;
  auto worker = [&] {
    for (std::size_t i; (i = next++) < points.size();) {
      const fs::path dir = out_dir / "points" / point_dir_name(i);
      try {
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

  // ---- sweep.csv and the sweep summary
  const std::vector<std::string> stat_keys = {
      "contact_force.mean_N", "contact_force.std_N", "contact_force.max_N", "contact_force.min_N",
      "contact_force.range_N", "contact_force.stat_max_N", "contact_force.stat_min_N",
      "contact_force.loss_of_contact_percent", "contact_force.longest_loss_ms",
      "contact_force_filtered.mean_N", "contact_force_filtered.std_N", "contact_force_filtered.max_N",
      "contact_force_filtered.min_N", "uplift.max_mm", "contact_point.amplitude_mm",
      "frequencies.contact_force_Hz", "frequencies.contact_point_Hz"};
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
  for (std::size_t i = 0; i < points.size(); ++i)
    en_pass.push_back(errors[i].empty() && results[i]["en50367"]["pass"].get<bool>() ? 1.0 : 0.0);
  sweep.add_column("en50367.pass", en_pass);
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

void validate_case_file(const fs::path& case_file, const std::vector<std::string>& overrides) {
  Config base = Config::from_file(case_file);
  for (const auto& o : overrides) base.apply_override(o);
  const Config pristine = base.clone();
  ConfigSection root = base.root();
  read_compare_spec(root, base);
  if (!root.has("sweep")) {
    validate_case_in_place(base);
    return;
  }
  std::string mode;
  const std::vector<SweepParameter> params = read_sweep(root.section("sweep"), mode);
  validate_case_in_place(base);
  for (const auto& p : expand(params, mode)) {
    Config c = pristine.clone();
    c.erase("sweep");
    c.erase("compare");
    for (const auto& [sp, v] : p.values) c.set(sp->key, format_value(v));
    validate_case(c);
  }
}

}  // namespace panto::app
