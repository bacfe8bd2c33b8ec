#include "fit/train_case.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>

#include "core/config.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/signal.h"
#include "fit/arx_ls.h"
#include "fit/arx_oe.h"
#include "fit/order_selection.h"
#include "fit/surrogate_fit.h"
#include "fit/periodic.h"
#include "fit/pod_training.h"
#include "fit/surrogate_check.h"
#include "fit/validation.h"

#include <toml++/toml.h>

namespace panto::fit {
namespace fs = std::filesystem;

const KeyTable& train_key_table() {
  static const KeyTable table = [] {
    using K = KeySpec;
    KeyTable t;
    const unsigned all = kAllCases;
    t.add({K::table("train").doc("What trains the surrogate: forced-motion hifi runs and their sample time.").kinds(all),
           K::string("train.name").def("surrogate").doc("the model's name (its description)").source("the case").kinds(all),
           K::choice("train.form", {"physical", "dimensionless"})
               .def("physical")
               .doc("the model's channels in their units at one speed, or over the flow's scales (y/D, v/U, F/(qD), "
                    "time in D/U) so that runs at several speeds train one model")
               .source("convention")
               .kinds(all),
           K::number("train.sample_time_s", "s")
               .def(1e-4)
               .in(Range::positive())
               .doc("form = \"physical\": the model's sample time Ts (the runs are resampled to it)")
               .source("numerical choice: 1e-4 s, the pcs step, resolves the 1 kHz shedding")
               .kinds(all),
           K::number("train.reduced_sample_time")
               .required("with form = \"dimensionless\"")
               .in(Range::positive())
               .doc("form = \"dimensionless\": the sample time in units of D/U (Ts U/D); each run is sampled at its own "
                    "Ts = reduced_sample_time D/U")
               .source("numerical choice")
               .kinds(all),
           K::number("train.period_s", "s")
               .def(0.0)
               .in(Range::non_negative())
               .doc("the period of a periodic excitation (0: none); start_s must then be the start of a period, and "
                    "the deterministic part is fitted to each run's periodic part")
               .source("the excitation (fit/excitation.h)")
               .kinds(all),
           K::strings("train.runs").required().doc("hifi run directories that train the model, relative to this file").source("the case").kinds(all),
           K::strings("train.validation_runs")
               .def(std::vector<std::string>{})
               .doc("hifi run directories held back: checked, never fitted")
               .source("the case")
               .kinds(all),
           K::numbers("train.run_starts_s", "s")
               .optional("start_s for every run")
               .in(Range::non_negative())
               .doc("each run's own start, one per entry of runs and then of validation_runs (runs whose motion starts "
                    "at different times)")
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
           K::numbers("model.na").def(std::vector<double>{1, 2, 3, 4}).in(Range::between(0, 50)).doc("the autoregressive orders to try (0: a finite impulse response)").source("convention").kinds(all),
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
           K::number("model.max_pole_radius")
               .def(1.0)
               .in(Range::between(0.5, 1))
               .doc("every pole of the deterministic part inside |z| < this (1: stability alone); the time constant -Ts/ln R bounds the model's memory")
               .source("numerical choice: keeps near-integrators out of fits to noisy records")
               .kinds(all),
           K::choice("model.loss", {"huber", "cauchy", "l2"})
               .def("huber")
               .doc("the output-error refinement's loss")
               .source("Huber 1964")
               .kinds(all),
           K::number("model.band_Hz", "Hz")
               .def(250.0)
               .in(Range::positive())
               .doc("with train.period_s: the periodic part's band (above the excited lines, below the shedding)")
               .source("numerical choice: the lines reach 110 Hz, the shedding starts near 480 Hz")
               .kinds(all),
           K::numbers("model.check_bands_Hz", "Hz")
               .def(std::vector<double>{})
               .in(Range::non_negative())
               .doc("edges of the PSD bands whose energies the check compares (ascending)")
               .source("convention")
               .kinds(all),
           K::integer("model.noise_order")
               .def(20)
               .in(1, 200)
               .doc("the order of the AR model of the residual (its spectrum, the shedding peak)")
               .source("numerical choice")
               .kinds(all),
           K::table("pod").doc("POD-ARX (fit/pod_training.h): the POD of the runs' composite sampled fields and an ARX model per kept "
                               "mode driven by the model's inputs, so that the surrogate also gives a flow field. Physical form only "
                               "(the frames are of one speed).").kinds(all),
           K::strings("pod.runs").required().doc("hifi run directories with sampled/sampled.pvd, relative to this file").source("the case").kinds(all),
           K::strings("pod.validation_runs")
               .def(std::vector<std::string>{})
               .doc("run directories held back for the field error (may be a training run: then give validation_window_s)")
               .source("the case")
               .kinds(all),
           K::numbers("pod.window_s", "s", 2)
               .optional("train.start_s to the end")
               .in(Range::non_negative())
               .doc("[start, end] of the training frames")
               .source("the case")
               .kinds(all),
           K::numbers("pod.validation_window_s", "s", 2)
               .optional("train.start_s to the end")
               .in(Range::non_negative())
               .doc("[start, end] of the held-back frames (a later part of a training run stays unseen by the fit)")
               .source("the case")
               .kinds(all),
           K::strings("pod.fields").def(std::vector<std::string>{"u_mps", "v_mps"}).doc("the sampled-frame arrays stacked in the POD vector").source("docs/sampled_fields.md").kinds(all),
           K::string("pod.name").def("velocity").doc("the POD field's name in the model").source("convention").kinds(all),
           K::string("pod.unit").def("m/s").doc("the unit of the stacked fields").source("convention").kinds(all),
           K::integer("pod.every").def(1).in(1, 1000).doc("every k-th frame").source("the case").kinds(all),
           K::integer("pod.modes").def(0).in(0, 10000).doc("modes kept (0: the fewest holding pod.energy_fraction)").source("convention").kinds(all),
           K::number("pod.energy_fraction")
               .def(0.99)
               .in(Range::between(1e-6, 1))
               .doc("with modes = 0: the fraction of the fluctuating energy the kept modes hold")
               .source("convention")
               .kinds(all),
           K::numbers("pod.na").def(std::vector<double>{1, 2, 3, 4}).in(Range::between(0, 50)).doc("the coefficient models' autoregressive orders to try").source("convention").kinds(all),
           K::numbers("pod.nb").def(std::vector<double>{1, 2, 3}).in(Range::between(1, 50)).doc("their input taps to try").source("convention").kinds(all),
           K::boolean("pod.output_error").def(true).doc("refine each coefficient model by the Ceres output-error fit").source("convention").kinds(all),
           K::integer("pod.noise_order").def(0).in(0, 200).doc("AR residual per coefficient (0: none)").source("convention").kinds(all)},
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
  s.dimensionless = t.string("form") == "dimensionless";
  s.sample_time_s = t.number("sample_time_s");
  if (s.dimensionless) {
    if (!t.has("reduced_sample_time")) t.fail("reduced_sample_time", "a value with form = \"dimensionless\"");
    s.reduced_sample_time = t.number("reduced_sample_time");
  } else if (t.has("reduced_sample_time")) {
    t.fail("reduced_sample_time", "only with form = \"dimensionless\" (this file's form is \"physical\")");
  }
  s.period_s = t.number("period_s");
  for (const auto& r : t.strings("runs")) s.runs.push_back(config.resolve_path(r));
  for (const auto& r : t.strings("validation_runs")) s.validation_runs.push_back(config.resolve_path(r));
  if (s.runs.empty()) t.fail("runs", "at least one run directory");
  s.start_s = t.number("start_s");
  if (t.has("run_starts_s")) {
    s.run_starts_s = t.numbers("run_starts_s");
    if (s.run_starts_s.size() != s.runs.size() + s.validation_runs.size())
      t.fail("run_starts_s", "one start per run and validation run (" + std::to_string(s.runs.size() + s.validation_runs.size()) + ")");
  }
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
  s.max_pole_radius = m.number("max_pole_radius");
  s.noise_order = int(m.integer("noise_order"));
  s.band_Hz = m.number("band_Hz");
  s.check_bands_Hz = m.numbers("check_bands_Hz");
  for (std::size_t i = 1; i < s.check_bands_Hz.size(); ++i)
    if (!(s.check_bands_Hz[i] > s.check_bands_Hz[i - 1])) m.fail("check_bands_Hz", "ascending band edges");
  if (root.has("pod")) {
    ConfigSection p = root.section("pod");
    if (s.dimensionless) p.fail("runs", "a physical model (train.form = \"physical\"): POD-ARX frames are of one speed");
    PodSpec pod;
    for (const auto& r : p.strings("runs")) pod.runs.push_back(config.resolve_path(r));
    for (const auto& r : p.strings("validation_runs")) pod.validation_runs.push_back(config.resolve_path(r));
    if (pod.runs.empty()) p.fail("runs", "at least one run directory with sampled fields");
    const auto window = [&](const char* key, double& a, double& b) {
      if (!p.has(key)) return;
      const std::vector<double> w = p.numbers(key);
      if (!(w[1] > w[0])) p.fail(key, "[start, end] with end > start");
      a = w[0];
      b = w[1];
    };
    pod.settings.start_s = s.start_s;
    window("window_s", pod.start_s, pod.end_s);
    window("validation_window_s", pod.validation_start_s, pod.validation_end_s);
    if (std::isnan(pod.start_s)) pod.start_s = s.start_s;
    if (std::isnan(pod.validation_start_s)) pod.validation_start_s = s.start_s;
    pod.settings.fields = p.strings("fields");
    if (pod.settings.fields.empty()) p.fail("fields", "at least one sampled-frame array");
    pod.settings.name = p.string("name");
    pod.settings.unit = p.string("unit");
    pod.settings.every = int(p.integer("every"));
    pod.settings.modes = int(p.integer("modes"));
    pod.settings.energy_fraction = p.number("energy_fraction");
    pod.settings.arx.na = whole(p.numbers("na"));
    pod.settings.arx.nb = whole(p.numbers("nb"));
    pod.settings.arx.delays = s.delays;
    pod.settings.arx.output_error = p.boolean("output_error");
    pod.settings.arx.loss = s.loss == "l2" ? RobustLoss::kL2 : s.loss == "cauchy" ? RobustLoss::kCauchy : RobustLoss::kHuber;
    pod.settings.arx.noise_order = int(p.integer("noise_order"));
    pod.settings.arx.max_pole_radius = s.max_pole_radius;  // model.max_pole_radius
    s.pod = std::move(pod);
  }
  config.check_all_keys_used();
  if (!check_runs) return s;
  for (const auto& dir : s.runs) load_hifi_run(dir, s);  // every column is there: fail now
  for (const auto& dir : s.validation_runs) load_hifi_run(dir, s);
  if (s.pod)
    for (const auto* dirs : {&s.pod->runs, &s.pod->validation_runs})
      for (const auto& dir : *dirs)
        if (!fs::exists(dir / "sampled" / "sampled.pvd"))
          throw InputError(dirs == &s.pod->runs ? "pod.runs" : "pod.validation_runs", "\"" + dir.string() + "\"",
                           "a hifi run directory with sampled/sampled.pvd (output.sampled_every > 0)");
  return s;
}

FlowScales read_flow_scales(const fs::path& run_dir) {
  const fs::path file = run_dir / "case.resolved.toml";
  if (!fs::exists(file))
    throw InputError("train.runs", "\"" + run_dir.string() + "\"", "a run directory with its case.resolved.toml (form = \"dimensionless\" reads the flow's scales there)");
  toml::table t;
  try {
    t = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw InputError(file.string() + ": " + std::string(e.description()));
  }
  FlowScales f;
  const auto get = [&](const char* key) {
    const auto v = t["flow"][key].value<double>();
    if (!v || !(*v > 0)) throw InputError(file.string() + ": flow." + key, v ? format_value(*v) : "missing", "a value > 0");
    return *v;
  };
  f.speed_mps = get("speed_mps");
  f.density_kg_per_m3 = get("density_kg_per_m3");
  f.reference_length_m = get("reference_length_m");
  return f;
}

namespace {

// The run's case says its bodies are held ([motion] type = "fixed", or no [motion]).
bool held_run(const fs::path& run_dir) {
  const fs::path file = run_dir / "case.resolved.toml";
  if (!fs::exists(file)) return false;
  try {
    const toml::table t = toml::parse_file(file.string());
    return t["motion"]["type"].value_or(std::string("fixed")) == "fixed";
  } catch (const toml::parse_error&) {
    return false;
  }
}

// The motion columns the spec reads, all 0, on the forces' time axis.
CsvTable zero_motion(const CsvTable& forces, const TrainSpec& spec) {
  CsvTable m;
  m.add_column("time_s", forces.column("time_s"));
  const std::vector<double> zero(forces.rows(), 0.0);
  for (const auto* cols : {&spec.inputs, &spec.outputs})
    for (const auto& c : *cols)
      for (const std::string& name : {c.column, c.minus})
        if (!name.empty() && !forces.has(name) && !m.has(name)) m.add_column(name, zero);
  return m;
}

}  // namespace

double TrainSpec::start_of(const fs::path& dir) const {
  if (run_starts_s.empty()) return start_s;
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (runs[i] == dir) return run_starts_s[i];
  for (std::size_t i = 0; i < validation_runs.size(); ++i)
    if (validation_runs[i] == dir) return run_starts_s[runs.size() + i];
  return start_s;
}

HifiRun load_hifi_run(const fs::path& run_dir, const TrainSpec& spec) {
  const fs::path motion_file = run_dir / "timeseries" / "motion.csv", forces_file = run_dir / "timeseries" / "forces.csv";
  if (!fs::exists(forces_file)) throw InputError("train.runs", "\"" + run_dir.string() + "\"", "a hifi run directory with " + forces_file.string());
  const CsvTable forces = read_csv(forces_file);
  // A held section (motion "fixed") writes no motion.csv: every motion column is 0 there.
  const bool held = !fs::exists(motion_file);
  if (held && !held_run(run_dir))
    throw InputError("train.runs", "\"" + run_dir.string() + "\"", "a hifi run directory with " + motion_file.string());
  const CsvTable motion = held ? zero_motion(forces, spec) : read_csv(motion_file);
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
  const double start_s = spec.start_of(run_dir);
  while (first < t.size() && t[first] < start_s - 1e-12) ++first;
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
  HifiRun run;
  run.held = held;
  if (spec.dimensionless) run.flow = read_flow_scales(run_dir);
  run.sample_time_s = spec.dimensionless ? spec.reduced_sample_time * run.flow.reference_length_m / run.flow.speed_mps
                                         : spec.sample_time_s;
  run.physical = resample(raw, dt, run.sample_time_s);
  return run;
}

TrainingRun model_units(const HifiRun& run, const TrainSpec& spec) {
  if (!spec.dimensionless) return run.physical;
  TrainingRun r = run.physical;
  const FlowScales& f = run.flow;
  for (std::size_t j = 0; j < spec.inputs.size(); ++j) {
    const std::string& unit = spec.inputs[j].unit;
    if (unit != "m" && unit != "m/s")
      throw InputError("input[" + std::to_string(j) + "].unit", "\"" + unit + "\"", "\"m\" or \"m/s\" with form = \"dimensionless\"");
    r.u.col(Eigen::Index(j)) /= unit == "m" ? f.reference_length_m : f.speed_mps;
  }
  for (std::size_t o = 0; o < spec.outputs.size(); ++o) {
    if (spec.outputs[o].unit != "N/m")
      throw InputError("output[" + std::to_string(o) + "].unit", "\"" + spec.outputs[o].unit + "\"", "\"N/m\" with form = \"dimensionless\"");
    r.y.col(Eigen::Index(o)) /= f.dynamic_pressure_times_length();
  }
  return r;
}

std::size_t thin_run(const fs::path& run_dir, const fs::path& out_dir, int every, double cutoff_fraction) {
  if (every < 1) throw InputError("--every", std::to_string(every), "a whole number >= 1");
  const fs::path in = run_dir / "timeseries";
  const bool held = !fs::exists(in / "motion.csv") && held_run(run_dir);  // a held section has no motion.csv
  for (const char* f : {"motion.csv", "forces.csv"})
    if (!fs::exists(in / f) && !(held && std::string(f) == "motion.csv"))
      throw InputError("run", "\"" + run_dir.string() + "\"", "a hifi run directory with timeseries/" + std::string(f));
  const CsvTable forces = read_csv_whole_lines(in / "forces.csv");
  const CsvTable motion = held ? forces : read_csv_whole_lines(in / "motion.csv");
  const std::size_t n = std::min(motion.rows(), forces.rows());
  if (n < 3) throw InputError("run", "\"" + run_dir.string() + "\"", "a run of more than two steps");
  const double dt = motion.columns[0][1] - motion.columns[0][0];
  const double fc = cutoff_fraction * 0.5 / (dt * every);
  fs::create_directories(out_dir / "timeseries");
  std::vector<std::pair<std::string, const CsvTable*>> tables{{"forces.csv", &forces}};
  if (!held) tables.insert(tables.begin(), {"motion.csv", &motion});
  for (const auto& [name, t] : tables) {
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

std::size_t copy_sampled_frames(const fs::path& run_dir, const fs::path& out_dir, double from_s, double to_s) {
  const fs::path index = run_dir / "sampled" / "sampled.pvd";
  if (!fs::exists(index))
    throw InputError("run", "\"" + run_dir.string() + "\"", "a hifi run directory with sampled/sampled.pvd (output.sampled_every > 0)");
  std::ifstream in(index);
  const std::regex entry(R"re(<DataSet\s+timestep="([^"]+)"[^>]*file="([^"]+)")re");
  std::vector<std::pair<std::string, std::string>> kept;
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, entry)) continue;
    const double t = std::stod(m[1].str());
    if (t >= from_s - 1e-12 && t <= to_s + 1e-12) kept.emplace_back(m[1].str(), m[2].str());
  }
  if (kept.empty())
    throw InputError("--frames-from", format_value(from_s) + " s", "a window holding frames of " + index.string());
  fs::create_directories(out_dir / "sampled");
  std::ostringstream pvd;
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, file] : kept) {
    fs::copy_file(run_dir / "sampled" / file, out_dir / "sampled" / file, fs::copy_options::overwrite_existing);
    pvd << "<DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << file << "\"/>\n";
  }
  pvd << "</Collection>\n</VTKFile>\n";
  write_text_atomic(out_dir / "sampled" / "sampled.pvd", pvd.str());
  return kept.size();
}

namespace {

// A run's periodic part (fit/periodic.h): the periodic parts of its inputs and outputs,
// evaluated over its whole periods and kWarmupPeriods more, so that the output-error fit's
// warm-up (from measured outputs) finds a record long enough at either speed: the parts are
// periodic, so the extra periods are the same signal.
constexpr int kWarmupPeriods = 2;

TrainingRun periodic_run(const TrainingRun& r, double run_sample_time_s, const TrainSpec& spec) {
  const auto part = [&](const Eigen::VectorXd& x) {
    return periodic_part(x, run_sample_time_s, spec.period_s, 0, spec.band_Hz, "train.period_s");
  };
  const int periods = part(r.y.col(0)).periods + kWarmupPeriods;
  const Eigen::Index n = Eigen::Index(std::floor(periods * spec.period_s / run_sample_time_s + 1e-9));
  TrainingRun p{r.name, r.case_hash, Eigen::MatrixXd(n, r.u.cols()), Eigen::MatrixXd(n, r.y.cols())};
  for (Eigen::Index j = 0; j < r.u.cols(); ++j) p.u.col(j) = part(r.u.col(j)).series(n, run_sample_time_s);
  for (Eigen::Index o = 0; o < r.y.cols(); ++o) p.y.col(o) = part(r.y.col(o)).series(n, run_sample_time_s);
  return p;
}

std::vector<Band> check_bands(const TrainSpec& spec) {
  std::vector<Band> bands;
  for (std::size_t i = 1; i < spec.check_bands_Hz.size(); ++i) bands.push_back({spec.check_bands_Hz[i - 1], spec.check_bands_Hz[i]});
  return bands;
}

// Each training speed's own output mean and noise σ (runs at one speed pooled), for a
// dimensionless model (rom::SpeedPoint), from the normalised whole records. The noise σ is
// what the deterministic part leaves of the output's variance, σ_e² = σ_y² − σ_ŷ² (ŷ its free
// run): so the model's σ is the measured one at each training speed. (The residual's own
// variance would add 2 σ_ŷ² − 2 cov(ŷ, y) to it: the part of ŷ that the fit took from the
// noise counts twice.)
std::vector<rom::SpeedPoint> speed_points(const TrainingSet& set, const std::vector<FlowScales>& flows, int output,
                                          const rom::ArxModel& model, const ChannelScaling& scaling) {
  std::vector<rom::SpeedPoint> points;
  const int n0 = model.orders().first_free_sample();
  std::vector<std::size_t> order(flows.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return flows[a].speed_mps < flows[b].speed_mps; });
  for (std::size_t i = 0; i < order.size();) {
    const double U = flows[order[i]].speed_mps;
    std::vector<double> y_all, det_all;
    for (; i < order.size() && std::abs(flows[order[i]].speed_mps - U) <= 1e-6 * U; ++i) {
      const TrainingRun& run = set.runs()[order[i]];
      const Eigen::VectorXd y = run.y.col(output), det = model.simulate(run.u, y);
      y_all.insert(y_all.end(), y.data() + n0, y.data() + y.size());
      det_all.insert(det_all.end(), det.data() + n0, det.data() + det.size());
    }
    const auto moments = [](const std::vector<double>& x, double& mean, double& var) {
      mean = var = 0;
      for (double v : x) mean += v;
      mean /= double(x.size());
      for (double v : x) var += (v - mean) * (v - mean);
      var /= double(x.size());
    };
    double my, vy, md, vd;
    moments(y_all, my, vy);
    moments(det_all, md, vd);
    points.push_back({U, scaling.output_mean(output) + scaling.output_scale(output) * my, std::sqrt(std::max(0.0, vy - vd))});
  }
  return points;
}

// The POD-ARX of spec.pod on `model` (its inputs drive it): each run's motion columns as the
// model's inputs over the frames' window, in physical units.
Json train_pod(const TrainSpec& spec, rom::SurrogateModel& model, const std::function<void(const std::string&)>& say) {
  const PodSpec& p = *spec.pod;
  PodTrainSettings s = p.settings;
  auto runs = [&](const std::vector<fs::path>& dirs, double start_s, double end_s) {
    std::vector<PodRun> out;
    for (const auto& d : dirs) {
      TrainSpec one = spec;  // the motion from the window's start, at the model's sample time
      one.run_starts_s.clear();
      one.start_s = std::max(0.0, start_s - 2 * spec.sample_time_s);  // inputs that cover the first frame
      const HifiRun h = load_hifi_run(d, one);
      PodRun r;
      r.dir = d;
      r.inputs = input_series(h.physical, h.physical.start_time_s, h.sample_time_s);
      r.start_s = start_s;
      r.end_s = end_s;
      out.push_back(std::move(r));
    }
    return out;
  };
  s.runs = runs(p.runs, p.start_s, p.end_s);
  s.validation_runs = runs(p.validation_runs, p.validation_start_s, p.validation_end_s);
  return train_pod_arx(s, model, say).summary;
}

}  // namespace

TrainReport train_surrogate(const TrainSpec& spec, const std::function<void(const std::string&)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  std::vector<Channel> in, out;
  for (const auto& c : spec.inputs) in.push_back({c.name, c.unit});
  for (const auto& c : spec.outputs) out.push_back({c.name, c.unit});
  const double Ts = spec.dimensionless ? spec.reduced_sample_time : spec.sample_time_s;
  const bool periodic = spec.period_s > 0;
  // whole records (the noise model) and, with a periodic excitation, their periodic parts
  // (the deterministic part), both in model units
  TrainingSet train(Ts, in, out), moving(Ts, in, out), train_det(Ts, in, out), valid_det(Ts, in, out);
  std::vector<HifiRun> checks;
  std::vector<FlowScales> flows;  // of each training run
  for (const auto& d : spec.runs) {
    const HifiRun h = load_hifi_run(d, spec);
    flows.push_back(h.flow);
    const TrainingRun r = model_units(h, spec);
    train.add_run(r);
    // A held section has nothing for the deterministic part (its inputs are 0): it trains the
    // noise and, in the dimensionless form, the mean and noise level at its speed (by_speed).
    if (h.held) continue;
    moving.add_run(r);
    train_det.add_run(periodic ? periodic_run(r, h.sample_time_s, spec) : r);
  }
  if (train_det.runs().empty()) throw InputError("train.runs", "held sections only", "at least one run with motion");
  for (const auto& d : spec.validation_runs) {
    checks.push_back(load_hifi_run(d, spec));
    const TrainingRun r = model_units(checks.back(), spec);
    valid_det.add_run(periodic ? periodic_run(r, checks.back().sample_time_s, spec) : r);
  }
  say("rom train: " + std::to_string(train.runs().size()) + " runs, " + std::to_string(train.samples()) + " samples at Ts = " +
      format_value(Ts) + (spec.dimensionless ? " D/U" : " s") +
      (periodic ? ", deterministic part on the periodic part below " + format_value(spec.band_Hz) + " Hz" : ""));
  // the channels' scaling from the whole records of the runs with motion: a held section's zero
  // inputs would shrink the input scales, and with them the robust loss's and the order search's footing
  const ChannelScaling scaling = moving.scaling();
  const TrainingSet nt = train.normalised(scaling), nd = train_det.normalised(scaling);
  const bool held_back = !valid_det.runs().empty();
  const TrainingSet nv = held_back ? valid_det.normalised(scaling) : nd;
  OrderGrid grid;
  grid.na = spec.na;
  grid.nb = spec.nb;
  grid.delay = spec.delays;
  grid.max_pole_radius = spec.max_pole_radius;
  OeSettings oe;
  oe.max_pole_radius = spec.max_pole_radius;
  oe.loss = spec.loss == "l2" ? RobustLoss::kL2 : spec.loss == "cauchy" ? RobustLoss::kCauchy : RobustLoss::kHuber;
  std::vector<OutputFit> fits;
  TrainReport report;
  report.summary = Json::object();
  for (int o = 0; o < int(spec.outputs.size()); ++o) {
    const std::string& name = spec.outputs[std::size_t(o)].name;
    const OrderSelection sel = select_orders(nd, held_back ? &nv : nullptr, o, grid,
                                             spec.validation_criterion ? OrderCriterion::kValidationFit : OrderCriterion::kAic);
    if (sel.best < 0) throw InputError("model.na", "[...]", "orders with a stable model for output \"" + name + "\"");
    const rom::ArxOrders& orders = sel.candidates[std::size_t(sel.best)].orders;
    const ArxLsResult ls = fit_arx_ls(nd, o, orders);
    OutputFit f;
    f.oe = fit_arx_oe(nd, o, ls.model, false, oe);
    f.noise = fit_residual_noise(nt, o, f.oe.model, spec.noise_order);
    char line[256];
    std::snprintf(line, sizeof line, "rom train: %s: na %d, nb %d, %s (%s) in %.3g s, noise AR(%d)", name.c_str(), orders.na,
                  orders.nb.empty() ? 0 : orders.nb[0], f.oe.summary.termination.c_str(), f.oe.summary.loss.c_str(),
                  f.oe.summary.time_s, spec.noise_order);
    say(line);
    report.summary["outputs"][name] = {{"na", orders.na},
                                       {"nb", orders.nb},
                                       {"termination", f.oe.summary.termination},
                                       {"iterations", f.oe.summary.iterations}};
    fits.push_back(std::move(f));
  }
  report.model = make_surrogate(train, scaling, fits, spec.name);
  if (spec.dimensionless) {
    const double D = flows.front().reference_length_m;
    for (const FlowScales& f : flows)
      if (std::abs(f.reference_length_m - D) > 1e-9 * D)
        throw InputError("train.runs", format_value(f.reference_length_m) + " m", "one reference length for every run (" + format_value(D) + " m)");
    for (int o = 0; o < int(spec.outputs.size()); ++o)
      report.model.outputs[std::size_t(o)].by_speed = speed_points(nt, flows, o, fits[std::size_t(o)].oe.model, scaling);
    report.model.form = rom::SurrogateForm::kDimensionless;
    report.model.reduced_sample_time = Ts;
    report.model.reference_length_m = D;
    report.model.sample_time_s = 0;
  }
  // the checks, in physical units at each run's speed: the held-back runs, else the training runs
  if (checks.empty())
    for (const auto& d : spec.runs) checks.push_back(load_hifi_run(d, spec));
  CheckSettings cs;
  cs.period_s = spec.period_s;
  cs.band_Hz = spec.band_Hz;
  cs.bands = check_bands(spec);
  report.summary["checked_on"] = held_back ? "validation_runs" : "training runs (no validation_runs given)";
  for (std::size_t r = 0; r < checks.size(); ++r) {
    const HifiRun& h = checks[r];
    const rom::SurrogateModel at = rom::at_speed(report.model, h.flow.speed_mps, h.flow.density_kg_per_m3);
    TrainingSet one(h.sample_time_s, in, out);
    one.add_run(h.physical);
    for (FreeRun& f : free_runs(at, one, held_back)) report.free_runs.push_back(std::move(f));
    for (int o = 0; o < int(spec.outputs.size()); ++o) {
      cs.noise_seed = 1 + r;
      rom::ValidationRecord v = check_output(h.physical, at, o, cs);
      if (spec.dimensionless) {
        v.speed_mps = h.flow.speed_mps;
        v.density_kg_per_m3 = h.flow.density_kg_per_m3;
      }
      if (r == 0) report.model.outputs[std::size_t(o)].validation = v;
      const std::string& name = spec.outputs[std::size_t(o)].name;
      report.summary["outputs"][name]["checks"].push_back(check_json(v));
      char line[256];
      std::snprintf(line, sizeof line, "rom check: %s on %s: fit %.1f %% (%s), mean %.4g / %.4g, sigma %.4g / %.4g, peak %.4g / %.4g Hz",
                    name.c_str(), h.physical.name.c_str(), v.fit_percent, v.fit_basis.c_str(), v.model_mean, v.measured_mean,
                    v.model_sigma, v.measured_sigma, v.model_peak_Hz, v.measured_peak_Hz);
      say(line);
    }
  }
  if (spec.pod) report.summary["pod"] = train_pod(spec, report.model, say);
  report.summary["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace panto::fit
