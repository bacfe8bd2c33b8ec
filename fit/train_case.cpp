#include "fit/train_case.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "core/config.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/signal.h"
#include "fit/arx_ls.h"
#include "fit/arx_oe.h"
#include "fit/order_selection.h"
#include "fit/surrogate_fit.h"
#include "fit/validation.h"

namespace panto::fit {
namespace fs = std::filesystem;

const KeyTable& train_key_table() {
  static const KeyTable table = [] {
    using K = KeySpec;
    KeyTable t;
    const unsigned all = kAllCases;
    t.add({K::table("train").doc("What trains the surrogate: forced-motion hifi runs and their sample time.").kinds(all),
           K::string("train.name").def("surrogate").doc("the model's name (its description)").source("the case").kinds(all),
           K::number("train.sample_time_s", "s")
               .def(1e-4)
               .in(Range::positive())
               .doc("the model's sample time Ts, an integer multiple of the runs' flow step (decimated to it)")
               .source("numerical choice: 1e-4 s, the pcs step, resolves the 1 kHz shedding")
               .kinds(all),
           K::strings("train.runs").required().doc("hifi run directories that train the model, relative to this file").source("the case").kinds(all),
           K::strings("train.validation_runs")
               .def(std::vector<std::string>{})
               .doc("hifi run directories held back: checked, never fitted")
               .source("the case")
               .kinds(all),
           K::number("train.start_s", "s")
               .def(0.0)
               .in(Range::non_negative())
               .doc("the samples from this time on (the transient before is dropped)")
               .source("the case")
               .kinds(all),
           K::tables("input").doc("the model inputs, in order").kinds(all),
           K::string("input[].name").required().doc("the input's name in the model file").source("the case").kinds(all),
           K::string("input[].unit").required().doc("its unit: \"m\" (a displacement) or \"m/s\" (a velocity)").source("the case").kinds(all),
           K::string("input[].column").required().doc("its column of the runs' timeseries/motion.csv").source("the case").kinds(all),
           K::string("input[].minus").optional("nothing subtracted").doc("a column subtracted (a gap: y_strip_m minus y_support_m)").source("the case").kinds(all),
           K::tables("output").doc("the model outputs (a body's lift), in order").kinds(all),
           K::string("output[].name").required().doc("the output's name in the model file").source("the case").kinds(all),
           K::string("output[].unit").def("N/m").doc("its unit (N/m: a force per unit span)").source("the case").kinds(all),
           K::string("output[].column").required().doc("its column of motion.csv or forces.csv").source("the case").kinds(all),
           K::string("output[].minus").optional("nothing subtracted").doc("a column subtracted").source("the case").kinds(all),
           K::table("model").doc("The orders to try and the fit.").kinds(all),
           K::numbers("model.na").def(std::vector<double>{1, 2, 3, 4}).in(Range::between(1, 50)).doc("the autoregressive orders to try").source("convention").kinds(all),
           K::numbers("model.nb").def(std::vector<double>{1, 2, 3}).in(Range::between(1, 50)).doc("the input taps to try (the same for every input)").source("convention").kinds(all),
           K::numbers("model.delays")
               .derived("0 for every input")
               .in(Range::between(0, 1000))
               .doc("each input's delay, samples")
               .source("convention")
               .kinds(all),
           K::choice("model.criterion", {"aic", "validation"})
               .def("aic")
               .doc("orders chosen by AIC on the training runs, or by the fit on the validation runs")
               .source("Akaike 1974; Ljung 1999 §16")
               .kinds(all),
           K::choice("model.loss", {"huber", "cauchy", "l2"})
               .def("huber")
               .doc("the output-error refinement's loss")
               .source("Huber 1964")
               .kinds(all),
           K::integer("model.noise_order")
               .def(20)
               .in(1, 200)
               .doc("the order of the AR model of the residual (its spectrum, the shedding peak)")
               .source("numerical choice")
               .kinds(all)},
          0);
    return t;
  }();
  return table;
}

namespace {

std::vector<int> whole(const std::vector<double>& v) {
  std::vector<int> out;
  for (double x : v) out.push_back(int(std::lround(x)));
  return out;
}

TrainColumn read_column(ConfigSection s) {
  TrainColumn c;
  c.name = s.string("name");
  c.unit = s.string("unit");
  c.column = s.string("column");
  if (s.has("minus")) c.minus = s.string("minus");
  return c;
}

// FNV-1a 64 of a file's bytes: the identity of the case a run was made from.
std::string file_hash(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : bytes) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  char b[40];
  std::snprintf(b, sizeof b, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return b;
}

}  // namespace

TrainSpec TrainSpec::from_file(const fs::path& file, bool check_runs) {
  Config config = Config::from_file(file, train_key_table());
  ConfigSection root = config.root();
  TrainSpec s;
  ConfigSection t = root.section("train");
  s.name = t.string("name");
  s.sample_time_s = t.number("sample_time_s");
  for (const auto& r : t.strings("runs")) s.runs.push_back(config.resolve_path(r));
  for (const auto& r : t.strings("validation_runs")) s.validation_runs.push_back(config.resolve_path(r));
  if (s.runs.empty()) t.fail("runs", "at least one run directory");
  s.start_s = t.number("start_s");
  for (ConfigSection in : root.sections("input")) s.inputs.push_back(read_column(in));
  for (ConfigSection out : root.sections("output")) s.outputs.push_back(read_column(out));
  if (s.inputs.empty()) root.fail("input", "at least one [[input]]");
  if (s.outputs.empty()) root.fail("output", "at least one [[output]]");
  ConfigSection m = root.section("model");
  s.na = whole(m.numbers("na"));
  s.nb = whole(m.numbers("nb"));
  s.delays = whole(m.numbers("delays", std::vector<double>(s.inputs.size(), 0.0)));
  if (s.delays.size() != s.inputs.size()) m.fail("delays", "one delay per [[input]]");
  s.validation_criterion = m.string("criterion") == "validation";
  if (s.validation_criterion && s.validation_runs.empty())
    m.fail("criterion", "train.validation_runs to choose the orders on (or \"aic\")");
  s.loss = m.string("loss");
  s.noise_order = int(m.integer("noise_order"));
  config.check_all_keys_used();
  if (!check_runs) return s;
  for (const auto& dir : s.runs) load_hifi_run(dir, s);  // every column is there: fail now
  for (const auto& dir : s.validation_runs) load_hifi_run(dir, s);
  return s;
}

TrainingRun load_hifi_run(const fs::path& run_dir, const TrainSpec& spec) {
  const fs::path motion_file = run_dir / "timeseries" / "motion.csv", forces_file = run_dir / "timeseries" / "forces.csv";
  for (const fs::path& f : {motion_file, forces_file})
    if (!fs::exists(f)) throw InputError("train.runs", "\"" + run_dir.string() + "\"", "a hifi run directory with " + f.string());
  const CsvTable motion = read_csv(motion_file), forces = read_csv(forces_file);
  if (motion.rows() != forces.rows())
    throw InputError("train.runs", "\"" + run_dir.string() + "\"", "motion.csv and forces.csv of the same steps (a complete run)");
  const std::vector<double>& t = motion.column("time_s");
  if (t.size() < 3) throw InputError("train.runs", "\"" + run_dir.string() + "\"", "a run of more than two steps");
  const double dt = t[1] - t[0];
  auto column = [&](const std::string& name, const std::string& key) -> const std::vector<double>& {
    if (motion.has(name)) return motion.column(name);
    if (forces.has(name)) return forces.column(name);
    throw InputError(key, "\"" + name + "\"", "a column of " + motion_file.string() + " or forces.csv");
  };
  std::size_t first = 0;
  while (first < t.size() && t[first] < spec.start_s - 1e-12) ++first;
  const Eigen::Index n = Eigen::Index(t.size() - first);
  TrainingRun raw;
  raw.name = run_dir.filename().string();
  raw.case_hash = file_hash(run_dir / "case.resolved.toml");
  raw.start_time_s = first < t.size() ? t[first] : spec.start_s;
  raw.u.resize(n, Eigen::Index(spec.inputs.size()));
  raw.y.resize(n, Eigen::Index(spec.outputs.size()));
  auto fill = [&](Eigen::MatrixXd& m, const std::vector<TrainColumn>& cols, const std::string& table) {
    for (std::size_t j = 0; j < cols.size(); ++j) {
      const std::string at = table + "[" + std::to_string(j) + "].";
      const std::vector<double>& a = column(cols[j].column, at + "column");
      const std::vector<double>* b = cols[j].minus.empty() ? nullptr : &column(cols[j].minus, at + "minus");
      for (Eigen::Index k = 0; k < n; ++k) m(k, Eigen::Index(j)) = a[first + std::size_t(k)] - (b ? (*b)[first + std::size_t(k)] : 0.0);
    }
  };
  fill(raw.u, spec.inputs, "input");
  fill(raw.y, spec.outputs, "output");
  return decimate(raw, dt, spec.sample_time_s);
}

std::size_t thin_run(const fs::path& run_dir, const fs::path& out_dir, int every, double cutoff_fraction) {
  if (every < 1) throw InputError("--every", std::to_string(every), "a whole number >= 1");
  const fs::path in = run_dir / "timeseries";
  for (const char* f : {"motion.csv", "forces.csv"})
    if (!fs::exists(in / f)) throw InputError("run", "\"" + run_dir.string() + "\"", "a hifi run directory with timeseries/" + std::string(f));
  const CsvTable motion = read_csv_whole_lines(in / "motion.csv"), forces = read_csv_whole_lines(in / "forces.csv");
  const std::size_t n = std::min(motion.rows(), forces.rows());
  if (n < 3) throw InputError("run", "\"" + run_dir.string() + "\"", "a run of more than two steps");
  const double dt = motion.columns[0][1] - motion.columns[0][0];
  const double fc = cutoff_fraction * 0.5 / (dt * every);
  fs::create_directories(out_dir / "timeseries");
  for (const auto& [name, t] : {std::pair<std::string, const CsvTable*>{"motion.csv", &motion}, {"forces.csv", &forces}}) {
    CsvTable o;
    o.metadata = t->metadata;
    o.metadata.emplace_back("thinned_from", (run_dir / "timeseries" / name).string());
    o.metadata.emplace_back("thinned", "every " + std::to_string(every) + "th row after a zero-phase low-pass at " +
                                           format_value(fc) + " Hz");
    for (std::size_t j = 0; j < t->names.size(); ++j) {
      std::vector<double> col(t->columns[j].begin(), t->columns[j].begin() + long(n));
      // time and counters are kept as they are; the signals are filtered before they are thinned
      if (j > 0 && every > 1 && t->names[j] != "coupling_iterations" && t->names[j] != "pressure_iterations" &&
          t->names[j] != "cells_changed_type")
        col = lowpass_zero_phase(col, 1.0 / dt, fc);
      std::vector<double> kept;
      for (std::size_t k = 0; k < n; k += std::size_t(every)) kept.push_back(col[k]);
      o.add_column(t->names[j], kept);
    }
    write_csv(out_dir / "timeseries" / name, o);
  }
  if (fs::exists(run_dir / "case.resolved.toml"))
    fs::copy_file(run_dir / "case.resolved.toml", out_dir / "case.resolved.toml", fs::copy_options::overwrite_existing);
  return (n + std::size_t(every) - 1) / std::size_t(every);
}

TrainReport train_surrogate(const TrainSpec& spec, const std::function<void(const std::string&)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  std::vector<Channel> in, out;
  for (const auto& c : spec.inputs) in.push_back({c.name, c.unit});
  for (const auto& c : spec.outputs) out.push_back({c.name, c.unit});
  TrainingSet train(spec.sample_time_s, in, out), valid(spec.sample_time_s, in, out);
  for (const auto& d : spec.runs) train.add_run(load_hifi_run(d, spec));
  for (const auto& d : spec.validation_runs) valid.add_run(load_hifi_run(d, spec));
  say("rom train: " + std::to_string(train.runs().size()) + " runs, " + std::to_string(train.samples()) +
      " samples at Ts = " + format_value(spec.sample_time_s) + " s");
  const ChannelScaling scaling = train.scaling();
  const TrainingSet nt = train.normalised(scaling);
  const TrainingSet nv = valid.runs().empty() ? nt : valid.normalised(scaling);
  OrderGrid grid;
  grid.na = spec.na;
  grid.nb = spec.nb;
  grid.delay = spec.delays;
  OeSettings oe;
  oe.loss = spec.loss == "l2" ? RobustLoss::kL2 : spec.loss == "cauchy" ? RobustLoss::kCauchy : RobustLoss::kHuber;
  std::vector<OutputFit> fits;
  TrainReport report;
  report.summary = Json::object();
  for (int o = 0; o < int(spec.outputs.size()); ++o) {
    const OrderSelection sel = select_orders(nt, valid.runs().empty() ? nullptr : &nv, o, grid,
                                             spec.validation_criterion ? OrderCriterion::kValidationFit : OrderCriterion::kAic);
    if (sel.best < 0)
      throw InputError("model.na", "[...]", "orders with a stable model for output \"" + spec.outputs[std::size_t(o)].name + "\"");
    const rom::ArxOrders& orders = sel.candidates[std::size_t(sel.best)].orders;
    const ArxLsResult ls = fit_arx_ls(nt, o, orders);
    OutputFit f;
    f.oe = fit_arx_oe(nt, o, ls.model, false, oe);
    f.noise = fit_residual_noise(nt, o, f.oe.model, spec.noise_order);
    f.validation = validate(nv, o, f.oe.model, f.noise, ValidationSettings{}, &scaling);
    char line[256];
    std::snprintf(line, sizeof line, "rom train: %s: na %d, %s, fit %.1f %%, sigma ratio %.3f, %s in %.3g s",
                  spec.outputs[std::size_t(o)].name.c_str(), orders.na, f.oe.summary.termination.c_str(),
                  f.validation.fit_percent, f.validation.sigma_ratio, f.oe.summary.loss.c_str(), f.oe.summary.time_s);
    say(line);
    report.summary[spec.outputs[std::size_t(o)].name] = {{"na", orders.na},
                                                         {"nb", orders.nb},
                                                         {"fit_percent", f.validation.fit_percent},
                                                         {"sigma_ratio", f.validation.sigma_ratio},
                                                         {"termination", f.oe.summary.termination},
                                                         {"iterations", f.oe.summary.iterations}};
    fits.push_back(std::move(f));
  }
  report.model = make_surrogate(train, scaling, fits, spec.name);
  report.free_runs = free_runs(report.model, valid.runs().empty() ? train : valid, !valid.runs().empty());
  report.summary["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace panto::fit
