#include "app/run_optimise.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "core/config.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/json.h"
#include "design/design_case.h"

namespace panto::app {
namespace fs = std::filesystem;

namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "nan";
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

/// Every digit: the point's run must be the evaluated design to the last bit.
std::string exact(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

std::string toml_array(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + exact(v[i]);
  return s + "]";
}

std::string objective_column(const design::PantographDesign& d) {
  return d.objective == design::ObjectiveKind::kStd ? "objective_std_N" : "objective_std_over_mean";
}

/// optimisation.csv: one row per evaluation, units in the column names; a '#' line says what
/// the objective and the constraints are.
void write_history(const fs::path& path, const design::Problem& p, const design::PantographDesign& d,
                   const std::vector<design::EvaluationRecord>& rows) {
  std::ostringstream s;
  s << "# objective: " << to_string(d.objective) << " of the " << to_string(d.force)
    << " contact force; constraints g = value / limit - 1 <= 0 (dimensionless); penalised: what NLopt saw\n";
  s << "index,stage";
  for (const auto& v : p.variables) s << "," << v.name;
  s << "," << objective_column(d) << ",penalised";
  for (const auto& c : p.constraint_names) s << ",g_" << c;
  s << ",feasible";
  for (const auto& o : p.output_names) s << "," << o;
  s << ",wall_s,failure\n";
  for (const auto& r : rows) {
    s << r.index << "," << r.stage;
    for (double x : r.x) s << "," << num(x);
    s << "," << num(r.objective) << "," << num(r.penalised);
    for (double g : r.constraints) s << "," << num(g);
    s << "," << (r.feasible ? 1 : 0);
    for (std::size_t i = 0; i < p.output_names.size(); ++i) s << "," << (i < r.outputs.size() ? num(r.outputs[i]) : "nan");
    std::string failure = r.failure;
    for (char& ch : failure)
      if (ch == ',' || ch == '\n') ch = ';';
    s << "," << num(r.wall_s) << "," << failure << "\n";
  }
  write_text_atomic(path, s.str());
}

Json point_json(const design::Problem& p, const design::EvaluationRecord& r) {
  Json x = Json::object(), g = Json::object(), o = Json::object();
  for (std::size_t i = 0; i < r.x.size(); ++i) x[p.variables[i].name] = r.x[i];
  for (std::size_t i = 0; i < r.constraints.size() && r.failure.empty(); ++i) g[p.constraint_names[i]] = r.constraints[i];
  for (std::size_t i = 0; i < r.outputs.size(); ++i) o[p.output_names[i]] = r.outputs[i];
  Json j = {{"index", r.index}, {"variables", x}, {"feasible", r.feasible}, {"constraints", g}, {"outputs", o}};
  j["objective"] = std::isfinite(r.objective) ? Json(r.objective) : Json(nullptr);
  if (!r.failure.empty()) j["failure"] = r.failure;
  return j;
}

/// A full pcs run of the design x at the case's own speed, into dir: the case with its [design]
/// dropped and the pantograph's masses, springs and dampers written out.
Json run_design_point(const Config& config, const design::PantographDesign& d, const std::vector<double>& x,
                      const design::Problem& p, const fs::path& dir, bool quiet) {
  Config c = config.clone();
  c.erase("design");
  c.set("case.kind", "\"pcs\"");
  const pcs::PcsCase pc = design::apply(d.cases.front(), d.variables, x);
  c.set("pantograph.masses_kg", toml_array(pc.pantograph.mass_kg));
  c.set("pantograph.stiffness_N_per_m", toml_array(pc.pantograph.stiffness_N_per_m));
  c.set("pantograph.damping_Ns_per_m", toml_array(pc.pantograph.damping_Ns_per_m));
  // the named overrides would undo the arrays: they take the design's values too
  ConfigSection pan = c.root().section("pantograph");
  const int head = [&] {
    for (int i = 0; i < pc.pantograph.dof(); ++i)
      if (pc.pantograph.names[std::size_t(i)] == "pan_head") return i;
    return pc.pantograph.top();
  }();
  if (pan.has("pan_head_mass_kg")) c.set("pantograph.pan_head_mass_kg", exact(pc.pantograph.mass_kg[std::size_t(head)]));
  if (pan.has("pan_head_stiffness_N_per_m"))
    c.set("pantograph.pan_head_stiffness_N_per_m", exact(pc.pantograph.stiffness_N_per_m[std::size_t(head)]));
  fs::create_directories(dir);
  Log log(dir / "log.txt");
  log.set_quiet(true);
  RunPoint point{.dir = dir, .quiet = true, .parameters = Json::object(), .log = &log};
  for (std::size_t i = 0; i < x.size(); ++i) point.parameters[p.variables[i].name] = x[i];
  (void)quiet;
  return CaseKinds::instance().find("pcs")->run(c, point);
}

void validate_optimise(Config& config) {
  ConfigSection root = config.root();
  design::DesignCase::from_config(root, config);
  root.section("case").string("kind");
}

Json run_optimise_point(Config& config, const RunPoint& point) {
  Log& log = *point.log;
  const fs::path& dir = point.dir;
  fs::create_directories(dir);
  const Config original = config.clone();
  ConfigSection root = config.root();
  const design::DesignCase dc = design::DesignCase::from_config(root, config);
  root.section("case").string("kind");
  config.check_all_keys_used();
  write_text_atomic(dir / "case.resolved.toml", config.resolved_toml() + "\n");

  const design::PantographDesign& d = dc.problem;
  const design::Problem p = design::make_problem(d);
  std::string vars;
  for (const auto& v : p.variables)
    vars += (vars.empty() ? "" : ", ") + v.name + " [" + num(v.lower) + ", " + num(v.upper) + "]";
  log.info("optimise " + d.cases.front().name + ": " + to_string(d.objective) + " over " + vars + "; " +
           std::to_string(p.constraint_names.size()) + " constraints; " + to_string(dc.settings.global) + " (" +
           std::to_string(dc.settings.global_maxeval) + " evaluations) then " + to_string(dc.settings.local));
  const design::OptimiserResult r = design::optimise(p, dc.settings);
  std::vector<design::EvaluationRecord> rows = r.history;
  design::Sensitivity sens;
  if (!r.stopped && !r.x.empty()) {
    sens = design::sensitivity(p, dc.settings, r.x, r.objective, dc.sensitivity_step, int(rows.size()));
    rows.insert(rows.end(), sens.evaluations.begin(), sens.evaluations.end());
  }
  write_history(dir / "optimisation.csv", p, d, rows);

  Json j = {{"kind", "optimise"}, {"case", d.cases.front().name}, {"parameters", point.parameters}};
  Json dj = Json::object();  // apart from j: j's ordered map moves its values as it grows
  dj["objective"] = to_string(d.objective);
  dj["force"] = to_string(d.force);
  Json speeds = Json::array();
  for (const auto& c : d.cases) speeds.push_back(c.speed_kmh);
  dj["speeds_kmh"] = speeds;
  dj["weights"] = d.weights;
  Json variables = Json::array();
  for (const auto& v : p.variables)
    variables.push_back({{"name", v.name}, {"lower", v.lower}, {"upper", v.upper}, {"baseline", v.initial}});
  dj["variables"] = variables;
  dj["constraints"] = p.constraint_names;
  dj["baseline"] = point_json(p, r.baseline);
  const bool any = !r.history.empty();  // a stop before the baseline leaves none
  dj["optimum"] = any ? point_json(p, r.history[std::size_t(r.best_index)]) : Json(nullptr);
  if (!any) dj["baseline"] = nullptr;
  dj["improvement_percent"] = any && std::isfinite(r.baseline.objective) && r.baseline.objective != 0
                                  ? Json(100 * (r.baseline.objective - r.objective) / r.baseline.objective)
                                  : Json(nullptr);
  dj["result"] = r.result;
  dj["stopped"] = r.stopped;
  dj["evaluations"] = int(r.history.size());
  dj["global"] = {{"algorithm", r.global.algorithm}, {"result", r.global.result},
                  {"evaluations", r.global.evaluations}, {"wall_s", r.global.wall_s}};
  dj["local"] = {{"algorithm", r.local.algorithm}, {"result", r.local.result}, {"evaluations", r.local.evaluations},
                 {"wall_s", r.local.wall_s}};
  Json s = Json::object();
  for (std::size_t i = 0; i < sens.normalised.size(); ++i)
    s[p.variables[i].name] = std::isfinite(sens.normalised[i]) ? Json(sens.normalised[i]) : Json(nullptr);
  dj["sensitivity"] = {{"step", dc.sensitivity_step}, {"d_ln_objective_d_ln_x", s}};
  dj["optimisation_wall_s"] = r.wall_s;
  j["design"] = dj;
  j["status"] = r.stopped ? "interrupted" : "ok";
  write_json_atomic(dir / "summary.json", j);

  if (r.stopped) {
    const std::string how = "optimisation stopped after " + std::to_string(r.history.size()) +
                            " evaluations; the best point so far is in " + (dir / "summary.json").string();
    log.warn(how);
    throw Interrupted(how, interrupt_requested() ? interrupt_requested() : 2);
  }
  // the baseline and the optimum as full pcs runs, at the case's own speed
  const Json base = run_design_point(original, d, r.baseline.x, p, dir / "points" / "000", point.quiet);
  const Json best = run_design_point(original, d, r.x, p, dir / "points" / "001", point.quiet);
  dj["points"] = {{"baseline", "points/000"}, {"optimum", "points/001"}};
  for (const char* key : {"contact_force", "contact_force_filtered"}) {
    dj["comparison"][key]["baseline"] = base[key];
    dj["comparison"][key]["optimum"] = best[key];
  }
  j["design"] = dj;
  double simulated_s = 0;
  for (const auto& c : d.cases) simulated_s += c.duration_s() * double(rows.size());
  j["timing"] = {{"wall_s", r.wall_s}, {"simulated_s", simulated_s}, {"evaluations", int(rows.size())},
                 {"ms_per_evaluation", 1e3 * r.wall_s / double(std::max<std::size_t>(1, r.history.size()))}};
  write_json_atomic(dir / "summary.json", j);
  return j;
}

std::string optimise_report(const Json& j) {
  const Json& d = j["design"];
  std::ostringstream s;
  s << "  design " << d["objective"].get<std::string>() << " (" << d["force"].get<std::string>()
    << " force): baseline " << num(d["baseline"]["objective"].is_number() ? d["baseline"]["objective"].get<double>() : NAN)
    << ", optimum " << num(d["optimum"]["objective"].is_number() ? d["optimum"]["objective"].get<double>() : NAN);
  if (d["improvement_percent"].is_number()) s << " (" << std::fixed << std::setprecision(1) << d["improvement_percent"].get<double>() << " % better)";
  s << "\n  " << d["global"]["algorithm"].get<std::string>() << " " << d["global"]["result"].get<std::string>() << " ("
    << d["global"]["evaluations"].get<int>() << "), " << d["local"]["algorithm"].get<std::string>() << " "
    << d["local"]["result"].get<std::string>() << " (" << d["local"]["evaluations"].get<int>() << "); feasible "
    << (d["optimum"]["feasible"].get<bool>() ? "yes" : "NO") << "\n";
  for (const auto& [name, value] : d["optimum"]["variables"].items()) {
    s << "  " << std::left << std::setw(30) << name << std::right << std::setw(12) << num(d["baseline"]["variables"][name].get<double>())
      << " -> " << std::setw(12) << num(value.get<double>());
    const Json& sv = d["sensitivity"]["d_ln_objective_d_ln_x"];
    if (sv.contains(name) && sv[name].is_number()) s << "   sensitivity " << std::setprecision(3) << sv[name].get<double>();
    s << "\n";
  }
  return s.str();
}

}  // namespace

CaseKind optimise_case_kind() {
  return {"optimise", "a design optimisation of the pcs pantograph ([design]): NLopt global stage then local polish",
          validate_optimise, run_optimise_point, optimise_report};
}

}  // namespace panto::app
