#include "app/case_kinds.h"

#include <iomanip>
#include <sstream>

#include "app/run_hifi.h"
#include "app/run_optimise.h"
#include "app/surrogate_load.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/log.h"
#include "hifi/run/hifi_case.h"
#include "pcs/pcs_case.h"
#include "pcs/plausibility.h"
#include "pcs/simulation.h"

namespace panto::app {
namespace fs = std::filesystem;

namespace {

std::string fmt(double v, int prec = 2) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v;
  return s.str();
}

std::string pass_fail(bool ok) { return ok ? "pass" : "FAIL"; }

/// The terminal table of a run's contact statistics (pcs/contact_summary.h): the filtered
/// (0-lowpass_Hz) statistics and the EN 50367 verdict on them, the raw ones beside them, the
/// limits with the mean's tolerance, over the evaluation window.
std::string contact_table(const Json& j) {
  std::ostringstream s;
  const auto& r = j["contact_force"];
  const auto& f = j["contact_force_filtered"];
  const auto& en = j["en50367"];
  const auto& en_raw = en["raw"];
  const std::string band = "0-" + fmt(f["lowpass_Hz"].get<double>(), 0) + " Hz";
  auto num = [](const Json& o, const char* key, int prec = 2) {
    return o.contains(key) && o[key].is_number() ? fmt(o[key].get<double>(), prec) : std::string("-");
  };
  auto verdict = [&](const char* key) -> std::string {
    if (!en.contains(key)) return "";
    return pass_fail(en[key].get<bool>()) + " / " + (en_raw.contains(key) ? pass_fail(en_raw[key].get<bool>()) : "-");
  };
  auto row = [&](const std::string& label, const char* key, const std::string& limit = "", const char* check = nullptr) {
    s << "  " << std::left << std::setw(28) << label << std::right << std::setw(10) << num(f, key) << std::setw(10)
      << num(r, key) << "   " << std::left << std::setw(30) << limit << (check ? verdict(check) : "") << "\n";
  };
  const double target = en["target_mean_N"].get<double>();
  const double tol = en.contains("mean_tolerance_N") ? en["mean_tolerance_N"].get<double>() : 0.1 * target;
  s << "  contact force (N)           " << std::right << std::setw(10) << band << std::setw(10) << "raw" << "   "
    << std::left << std::setw(30) << "EN 50367 limit" << band << " / raw\n";
  row("mean Fm", "mean_N", fmt(target) + " +- " + fmt(tol), "mean_ok");
  row("standard deviation", "std_N",
      "< 0.3 Fm = " + (en.contains("std_limit_N") ? fmt(en["std_limit_N"].get<double>()) : std::string("-")), "std_ok");
  row("max", "max_N", "< 350", "max_ok");
  row("min", "min_N");
  row("statistical max (Fm+3s)", "stat_max_N");
  row("statistical min (Fm-3s)", "stat_min_N", "> 0 (shown, not judged)");
  row("loss of contact (%)", "loss_of_contact_percent");
  row("longest loss (ms)", "longest_loss_ms");
  s << "  " << std::left << std::setw(28) << "contact-point amplitude (mm)" << std::right << std::setw(10)
    << fmt(j["contact_point"]["amplitude_mm"].get<double>()) << std::setw(10) << "" << "   " << std::left << std::setw(30)
    << "< 80"
    << pass_fail(en["amplitude_ok"].get<bool>()) << "\n";
  s << "  EN 50367 on the " << band << " force: " << (en["pass"].get<bool>() ? "PASS" : "FAIL")
    << " (raw force: " << (en_raw["pass"].get<bool>() ? "PASS" : "FAIL") << ")";
  if (j.contains("window") && j["window"].contains("spans"))
    s << "; over " << fmt(j["window"]["spans"].get<double>(), 1) << " spans of " << fmt(j["window"]["span_m"].get<double>(), 1)
      << " m (" << fmt(j["window"]["evaluation_m"].get<double>(), 0) << " m from " << fmt(j["window"]["start_position_m"].get<double>(), 0)
      << " m)";
  s << "\n";
  s << "  dominant frequency: contact force " << fmt(j["frequencies"]["contact_force_Hz"].get<double>(), 3)
    << " Hz, contact point " << fmt(j["frequencies"]["contact_point_Hz"].get<double>(), 3) << " Hz\n";
  return s.str();
}

/// Logs each warning and returns them as summary.json `warnings[]`.
Json log_warnings(const std::vector<pcs::Warning>& w, Log& log) {
  Json out = Json::array();
  for (const auto& x : w) {
    log.warn(x.text());
    out.push_back(x.text());
  }
  return out;
}

/// Reads the [case] kind key (its choices are the key table's, core/case_keys.cpp).
void read_kind(Config& config) { config.root().section("case").string("kind"); }

// ---- kind "pcs": the pantograph–catenary model alone (paper §3), any AeroLoad

void validate_pcs(Config& config) {
  ConfigSection root = config.root();
  pcs::PcsCase::from_config(root, config);
  read_kind(config);
}

Json run_pcs_point(Config& config, const RunPoint& point) {
  Log& log = *point.log;
  const fs::path& dir = point.dir;
  fs::create_directories(dir / "timeseries");
  ConfigSection root = config.root();
  const pcs::PcsCase c = pcs::PcsCase::from_config(root, config);
  read_kind(config);
  config.check_all_keys_used();
  write_text_atomic(dir / "case.resolved.toml", config.resolved_toml() + "\n");

  auto table_aero = c.aero.make(c);
  auto frame_aero = c.make_frame_aero(*table_aero);
  pcs::AeroLoad* aero = frame_aero ? frame_aero.get() : table_aero.get();
  log.detail("case " + c.name + ": " + std::to_string(c.pantograph.dof()) + " masses, " + fmt(c.speed_kmh, 1) +
             " km/h, dt " + format_value(c.time_step_s) + " s, " + fmt(c.duration_s(), 3) + " s simulated, aero " +
             aero->describe());
  log.detail("catenary: k0 " + fmt(c.stiffness.k0_N_per_m, 1) + " N/m (k " + fmt(c.stiffness.min_over_period(), 0) + "-" +
             fmt(c.stiffness.max_over_period(), 0) + " N/m), span " + format_value(c.wire.span_m) + " m, dropper passing " +
             fmt(pcs::dropper_passing_Hz(c), 2) + " Hz; output every " + std::to_string(c.output_stride) + " steps");
  Json warnings = log_warnings(pcs::case_warnings(c), log);
  Progress progress("pcs " + c.name, c.duration_s(), point.quiet);
  const pcs::PcsResult r = pcs::run_pcs(c, *aero, [&](double t, double) { progress.update(t); });
  progress.finish();
  r.write_timeseries(dir / "timeseries" / "pcs.csv", c.output_stride);
  if (!r.failure.empty()) {
    // Keep what the run had: its histories up to the failure and a summary that says why.
    Json j = {{"kind", "pcs"},
              {"case", c.name},
              {"status", "diverged"},
              {"error", r.failure},
              {"warnings", warnings},
              {"parameters", point.parameters},
              {"timing", {{"wall_s", r.wall_s}, {"simulated_s", r.time_s.empty() ? 0.0 : r.time_s.back()}, {"steps", r.steps}}}};
    write_json_atomic(dir / "summary.json", j);
    log.detail("error: " + r.failure);
    throw std::runtime_error("pcs " + c.name + ": " + r.failure + "; kept " + dir.string());
  }
  Json j = r.summary(c);
  for (const auto& w : log_warnings(pcs::result_warnings(c, r), log)) warnings.push_back(w);
  j["warnings"] = warnings;
  j["status"] = "ok";
  j["parameters"] = point.parameters;
  j["timing"]["us_per_step"] = 1e6 * r.wall_s / double(std::max(1L, r.steps));
  write_json_atomic(dir / "summary.json", j);
  log.detail(contact_table(j));
  return j;
}

// ---- kind "hifi": a flow case on body-fitted or overset grids, with any motion

void validate_hifi(Config& config) {
  ConfigSection root = config.root();
  hifi::HifiCase::from_config(root, config);
  read_kind(config);
}

Json run_hifi_point(Config& config, const RunPoint& point) {
  return run_hifi(config, point.dir, point.quiet, point.parameters, *point.log);
}

std::string hifi_report(const Json& j) { return j.contains("contact_force") ? contact_table(j) : ""; }

}  // namespace

CaseKinds::CaseKinds() {
  register_surrogate_load();  // [aero] model = "surrogate" in pcs cases
  kinds_.push_back({"pcs", "the pantograph-catenary model alone (paper §3): lumped pantograph, catenary, contact, aero loads",
                    validate_pcs, run_pcs_point, contact_table});
  kinds_.push_back({"hifi", "a flow case (URANS, overset grids), its bodies fixed, prescribed, on springs or on the pantograph",
                    validate_hifi, run_hifi_point, hifi_report});
  kinds_.push_back(optimise_case_kind());
}

CaseKinds& CaseKinds::instance() {
  static CaseKinds kinds;
  return kinds;
}

void CaseKinds::add(CaseKind kind) {
  PANTO_CHECK(!find(kind.name), "a case kind registered once");
  kinds_.push_back(std::move(kind));
}

const CaseKind* CaseKinds::find(const std::string& name) const {
  for (const auto& k : kinds_)
    if (k.name == name) return &k;
  return nullptr;
}

std::vector<std::string> CaseKinds::names() const {
  std::vector<std::string> out;
  for (const auto& k : kinds_) out.push_back(k.name);
  return out;
}

const CaseKind& CaseKinds::of(Config& config) const {
  Config probe = config.clone();
  const std::string name = probe.root().section("case").string("kind");
  const CaseKind* kind = find(name);
  if (!kind) throw InputError("case.kind", "\"" + name + "\"", "a kind a run can be made of (this build registers none of that name)");
  return *kind;
}

}  // namespace panto::app
