#include "app/coupled_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

#include <toml++/toml.h>

#include "core/config.h"
#include "core/csv.h"
#include "core/error.h"

namespace panto::app {
namespace fs = std::filesystem;
namespace {

struct History {
  std::string kind;  // "pcs" or "hifi"
  std::vector<double> t_s, force_N, strip_m;
};

// The run's clock at the release: a hifi run's motion.start_s, 0 for a pcs run.
double release_time(const fs::path& run) {
  const fs::path file = run / "case.resolved.toml";
  if (!fs::exists(file)) return 0;
  try {
    const toml::table t = toml::parse_file(file.string());
    return t["motion"]["start_s"].value_or(0.0);
  } catch (const toml::parse_error& e) {
    throw InputError(file.string() + ": " + std::string(e.description()));
  }
}

History load(const fs::path& run) {
  History h;
  fs::path file = run / "timeseries" / "pantograph.csv";
  h.kind = "hifi";
  if (!fs::exists(file)) {
    file = run / "timeseries" / "pcs.csv";
    h.kind = "pcs";
  }
  if (!fs::exists(file))
    throw InputError("run", "\"" + run.string() + "\"",
                     "a pantograph-coupled run directory (timeseries/pcs.csv or timeseries/pantograph.csv)");
  const CsvTable t = read_csv_whole_lines(file);
  for (const char* c : {"time_s", "contact_force_N", "x_contact_strip_m"})
    if (!t.has(c)) throw InputError(file.string(), "no column " + std::string(c), "the contact force and the strip's displacement");
  const double t0 = h.kind == "hifi" ? release_time(run) : 0.0;
  h.t_s = t.column("time_s");
  for (double& x : h.t_s) x -= t0;
  h.force_N = t.column("contact_force_N");
  h.strip_m = t.column("x_contact_strip_m");
  return h;
}

struct Moments {
  double mean = NAN, std = NAN;
};

Moments moments(const History& h, const std::vector<double>& x, double a, double b) {
  double s = 0, s2 = 0;
  long n = 0;
  for (std::size_t i = 0; i < h.t_s.size(); ++i)
    if (h.t_s[i] >= a && h.t_s[i] <= b) {
      s += x[i];
      ++n;
    }
  if (n < 2) throw InputError("window", "[" + format_value(a) + ", " + format_value(b) + "] s", "at least two samples of each run");
  const double mean = s / double(n);
  for (std::size_t i = 0; i < h.t_s.size(); ++i)
    if (h.t_s[i] >= a && h.t_s[i] <= b) s2 += (x[i] - mean) * (x[i] - mean);
  return {mean, std::sqrt(s2 / double(n))};
}

}  // namespace

Json compare_coupled_runs(const fs::path& reference, const fs::path& candidate, const CoupledCompareSettings& s) {
  const History r = load(reference), c = load(candidate);
  if (r.t_s.empty() || c.t_s.empty()) throw InputError("run", "an empty history", "a run with samples");
  const double a = std::max({s.from_s, r.t_s.front(), c.t_s.front()});
  const double b = std::min({s.to_s, r.t_s.back(), c.t_s.back()});
  if (!(b > a))
    throw InputError("--from/--to", "[" + format_value(s.from_s) + ", " + format_value(s.to_s) + "] s",
                     "a window both runs cover (reference " + format_value(r.t_s.front()) + "–" + format_value(r.t_s.back()) +
                         " s, candidate " + format_value(c.t_s.front()) + "–" + format_value(c.t_s.back()) + " s after the release)");
  const double mid = 0.5 * (a + b);
  Json j = {{"window_s", {a, b}},
            {"reference", {{"run", reference.string()}, {"kind", r.kind}}},
            {"candidate", {{"run", candidate.string()}, {"kind", c.kind}}}};
  bool all = true;
  std::string table = "statistic                      reference    candidate    error      tolerance\n";
  auto add = [&](const std::string& key, const std::vector<double>& xr, const std::vector<double>& xc, bool mean_stat,
                 double unit) {
    const Moments mr = moments(r, xr, a, b), mc = moments(c, xc, a, b);
    const Moments h1 = moments(r, xr, a, mid), h2 = moments(r, xr, mid, b);
    const double ref = (mean_stat ? mr.mean : mr.std) * unit, cand = (mean_stat ? mc.mean : mc.std) * unit;
    const double spread = std::abs(mean_stat ? h1.mean - h2.mean : h1.std - h2.std) * unit;
    const double tol = mean_stat ? s.mean_tolerance * std::abs(ref) : std::max(s.sigma_tolerance * std::abs(ref), spread);
    const bool pass = std::abs(cand - ref) <= tol;
    all = all && pass;
    j["statistics"][key] = {{"reference", ref}, {"candidate", cand}, {"error", cand - ref},
                            {"relative_error", ref != 0 ? (cand - ref) / std::abs(ref) : NAN},
                            {"tolerance", tol}, {"half_spread", spread}, {"pass", pass}};
    char line[200];
    std::snprintf(line, sizeof line, "%-28s %10.4g   %10.4g   %+8.3g   %8.3g  %s\n", key.c_str(), ref, cand, cand - ref, tol,
                  pass ? "pass" : "FAIL");
    table += line;
  };
  add("contact_force_mean_N", r.force_N, c.force_N, true, 1.0);
  add("contact_force_std_N", r.force_N, c.force_N, false, 1.0);
  add("strip_displacement_std_mm", r.strip_m, c.strip_m, false, 1e3);
  j["pass"] = all;
  j["table"] = table;
  return j;
}

}  // namespace panto::app
