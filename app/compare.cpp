#include "app/compare.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <iomanip>
#include <sstream>

#include "core/error.h"

namespace panto::app {

std::optional<CompareSpec> read_compare_spec(ConfigSection root, const Config& config) {
  if (!root.has("compare")) return std::nullopt;
  ConfigSection s = root.section("compare");
  CompareSpec spec;
  spec.reference_csv = config.resolve_path(s.string("reference_csv"));
  spec.title = s.string("title");
  spec.table = read_csv(spec.reference_csv);
  for (const auto& name : spec.table.names) {
    const auto slash = name.find('/');
    if (slash == std::string::npos) {
      spec.match.push_back(name);
      continue;
    }
    const std::string src = name.substr(0, slash), key = name.substr(slash + 1);
    if (std::find(spec.sources.begin(), spec.sources.end(), src) == spec.sources.end())
      spec.sources.push_back(src);
    if (std::find(spec.statistics.begin(), spec.statistics.end(), key) == spec.statistics.end())
      spec.statistics.push_back(key);
  }
  if (spec.sources.empty())
    s.fail("reference_csv", "the table has no \"<source>/<summary key>\" columns");
  return spec;
}

double json_number(const Json& j, const std::string& dotted) {
  const Json* cur = &j;
  std::istringstream in(dotted);
  std::string part;
  while (std::getline(in, part, '.')) {
    if (!cur->is_object() || !cur->contains(part)) return std::nan("");
    cur = &(*cur)[part];
  }
  return cur->is_number() ? cur->get<double>() : std::nan("");
}

namespace {

/// Row of the reference table whose match columns equal the point's parameters.
std::optional<std::size_t> find_row(const CompareSpec& spec, const Json& params) {
  for (std::size_t r = 0; r < spec.table.rows(); ++r) {
    bool ok = true;
    for (const auto& m : spec.match) {
      if (!params.contains(m)) {
        ok = false;
        break;
      }
      const double want = spec.table.column(m)[r], have = params[m].get<double>();
      ok = ok && std::abs(want - have) <= 1e-9 * std::max(1.0, std::abs(want));
    }
    if (ok) return r;
  }
  return std::nullopt;
}

std::string f2(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << v;
  return s.str();
}

}  // namespace

Json compare_with_reference(const CompareSpec& spec, const std::filesystem::path& out_dir,
                            const std::vector<Json>& params, const std::vector<Json>& summaries,
                            Log& log) {
  Json out = Json::object();
  std::ostringstream t;
  t << "\ncomparison with " << spec.title << " (" << spec.reference_csv.filename().string()
    << "), deviation = |ours - ref| / |ref|\n";
  CsvTable csv;
  csv.metadata = {{"reference", spec.reference_csv.string()}};
  std::vector<std::vector<double>> cols;
  std::vector<std::string> names;
  for (const auto& m : spec.match) names.push_back(m);
  for (const auto& k : spec.statistics) {
    names.push_back("ours/" + k);
    for (const auto& src : spec.sources) {
      names.push_back(src + "/" + k);
      names.push_back(src + "_deviation_percent/" + k);
    }
  }
  cols.assign(names.size(), {});

  // dev[source][stat][point]
  std::map<std::string, std::map<std::string, std::vector<double>>> dev;
  for (std::size_t p = 0; p < summaries.size(); ++p) {
    const auto row = find_row(spec, params[p]);
    if (!row) continue;
    std::size_t c = 0;
    t << "\n  point";
    for (const auto& m : spec.match) {
      t << " " << m << " = " << params[p][m].get<double>();
      cols[c++].push_back(params[p][m].get<double>());
    }
    t << "\n    " << std::left << std::setw(34) << "statistic" << std::right << std::setw(10) << "ours";
    for (const auto& src : spec.sources) t << std::setw(10) << src << std::setw(8) << "dev %";
    t << "\n";
    for (const auto& k : spec.statistics) {
      const double ours = json_number(summaries[p], k);
      t << "    " << std::left << std::setw(34) << k << std::right << std::setw(10) << f2(ours);
      cols[c++].push_back(ours);
      for (const auto& src : spec.sources) {
        const std::string col = src + "/" + k;
        const double ref = spec.table.has(col) ? spec.table.column(col)[*row] : std::nan("");
        const double d = 100 * std::abs(ours - ref) / std::abs(ref);
        t << std::setw(10) << f2(ref) << std::setw(8) << f2(d);
        cols[c++].push_back(ref);
        cols[c++].push_back(d);
        if (std::isfinite(d)) dev[src][k].push_back(d);
      }
      t << "\n";
    }
  }
  for (std::size_t j = 0; j < names.size(); ++j) csv.add_column(names[j], cols[j]);
  write_csv(out_dir / "comparison.csv", csv);

  t << "\n  mean deviation per statistic (over points):\n";
  for (const auto& src : spec.sources) {
    Json js;
    double sum = 0, worst = 0;
    int n = 0;
    Json per_stat = Json::object();
    t << "    " << src << ":";
    for (const auto& k : spec.statistics) {
      const auto& v = dev[src][k];
      if (v.empty()) continue;
      double s = 0;
      for (double d : v) {
        s += d;
        worst = std::max(worst, d);
      }
      per_stat[k] = s / double(v.size());
      t << " " << k << " " << f2(s / double(v.size())) << " %;";
      sum += s;
      n += int(v.size());
    }
    js["mean_deviation_percent"] = n ? sum / n : std::nan("");
    js["max_deviation_percent"] = worst;
    js["per_statistic"] = per_stat;
    js["values_compared"] = n;
    t << "\n    " << src << " overall: mean " << f2(n ? sum / n : 0) << " %, worst " << f2(worst)
      << " % over " << n << " values\n";
    out[src] = js;
  }
  log.info(t.str());
  return out;
}

}  // namespace panto::app
