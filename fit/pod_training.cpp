#include "fit/pod_training.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/config.h"
#include "core/error.h"
#include "fit/arx_ls.h"
#include "fit/order_selection.h"
#include "fit/surrogate_fit.h"
#include "fit/validation.h"
#include "hifi/run/sampled_field.h"
#include "rom/pod_arx.h"

namespace panto::fit {
namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string run_name(const fs::path& dir) {
  fs::path d = dir.lexically_normal();
  if (d.filename().empty()) d = d.parent_path();
  return d.filename().string();
}

struct PvdEntry {
  double time_s = 0;
  std::string file;
};

// The DataSet entries of a .pvd as core/vtk.h's write_pvd writes them.
std::vector<PvdEntry> read_pvd(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw IoError("cannot open " + path.string());
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  auto attribute = [&](std::size_t tag, std::size_t end, const std::string& name) -> std::string {
    const std::string key = " " + name + "=\"";
    const std::size_t a = text.find(key, tag);
    if (a == std::string::npos || a > end) throw InputError(path.string() + ": a DataSet without " + name);
    const std::size_t b = text.find('"', a + key.size());
    return text.substr(a + key.size(), b - a - key.size());
  };
  std::vector<PvdEntry> entries;
  for (std::size_t tag = text.find("<DataSet"); tag != std::string::npos; tag = text.find("<DataSet", tag + 1)) {
    const std::size_t end = text.find('>', tag);
    if (end == std::string::npos) throw InputError(path.string() + ": truncated DataSet entry");
    const std::string t = attribute(tag, end, "timestep");
    char* stop = nullptr;
    const double time = std::strtod(t.c_str(), &stop);
    if (stop == t.c_str() || !std::isfinite(time)) throw InputError(path.string() + ": DataSet timestep = \"" + t + "\": expected a number");
    entries.push_back({time, attribute(tag, end, "file")});
  }
  return entries;
}

// The frames' common spacing; InputError naming the run for uneven ones.
double frame_spacing(const SampledFrames& f) {
  const Eigen::Index m = f.frames();
  PANTO_CHECK(m >= 2, "at least two frames");
  const double Ts = (f.time_s(m - 1) - f.time_s(0)) / double(m - 1);
  for (Eigen::Index j = 1; j < m; ++j)
    if (std::abs(f.time_s(j) - f.time_s(j - 1) - Ts) > 1e-6 * Ts)
      throw InputError("pod run \"" + f.run + "\" frame times", format_value(f.time_s(j - 1)) + ", " + format_value(f.time_s(j)),
                       "expected evenly spaced frames (" + format_value(Ts) + " s apart)");
  return Ts;
}

void check_same_layout(const SampledFrames& f, const std::vector<std::string>& fields, const rom::PodRaster& raster,
                       const std::string& expected_from) {
  if (f.fields != fields)
    throw InputError("pod run \"" + f.run + "\" fields", std::to_string(f.fields.size()) + " stacked",
                     "expected the fields of " + expected_from);
  if (!(f.raster == raster))
    throw InputError("pod run \"" + f.run + "\" raster", std::to_string(f.raster.nx) + " x " + std::to_string(f.raster.ny),
                     "expected the raster of " + expected_from + " (" + std::to_string(raster.nx) + " x " +
                         std::to_string(raster.ny) + " points, the same origin and spacing)");
}

// POD weights less the run's own masked rows.
Eigen::VectorXd run_weights(const rom::Pod& pod, const SampledFrames& f) {
  Eigen::VectorXd w = pod.weights();
  for (Eigen::Index p = 0; p < w.size(); ++p)
    if (f.masked[std::size_t(p)]) w(p) = 0;
  return w;
}

}  // namespace

InputSeries input_series(const TrainingRun& run, double first_time_s, double sample_time_s) {
  if (!(sample_time_s > 0)) throw InputError("input series sample_time_s", format_value(sample_time_s), "must be > 0");
  InputSeries s;
  s.time_s = first_time_s + sample_time_s * Eigen::VectorXd::LinSpaced(run.samples(), 0.0, double(run.samples() - 1)).array();
  s.u = run.u;
  return s;
}

Eigen::MatrixXd interpolate_inputs(const InputSeries& s, const Eigen::VectorXd& t, const std::string& what) {
  const Eigen::Index n = s.time_s.size();
  if (n < 2 || s.u.rows() != n)
    throw InputError(what, std::to_string(n) + " times, " + std::to_string(s.u.rows()) + " rows",
                     "expected at least 2 times and one row of inputs per time");
  for (Eigen::Index k = 1; k < n; ++k)
    if (!(s.time_s(k) > s.time_s(k - 1)))
      throw InputError(what + ".time_s[" + std::to_string(k) + "]", format_value(s.time_s(k)), "expected increasing times");
  const double tol = 1e-9 + 1e-6 * (s.time_s(1) - s.time_s(0));
  Eigen::MatrixXd u(t.size(), s.u.cols());
  const double* begin = s.time_s.data();
  for (Eigen::Index j = 0; j < t.size(); ++j) {
    if (t(j) < s.time_s(0) - tol || t(j) > s.time_s(n - 1) + tol)
      throw InputError(what, "a frame at " + format_value(t(j)) + " s",
                       "expected inputs over it (they cover " + format_value(s.time_s(0)) + " to " +
                           format_value(s.time_s(n - 1)) + " s)");
    const Eigen::Index k =
        std::clamp<Eigen::Index>(Eigen::Index(std::upper_bound(begin, begin + n, t(j)) - begin) - 1, 0, n - 2);
    const double a = std::clamp((t(j) - s.time_s(k)) / (s.time_s(k + 1) - s.time_s(k)), 0.0, 1.0);
    u.row(j) = (1 - a) * s.u.row(k) + a * s.u.row(k + 1);
  }
  return u;
}

SampledFrames load_sampled_frames(const fs::path& run_dir, const std::vector<std::string>& fields, double start_s, int every,
                                  double end_s) {
  if (fields.empty()) throw InputError("pod.fields", "[]", "expected at least one sampled field (e.g. \"u_mps\")");
  if (every < 1) throw InputError("pod.every", std::to_string(every), "must be >= 1");
  const fs::path pvd = run_dir / "sampled" / "sampled.pvd";
  if (!fs::exists(pvd))
    throw InputError("pod run", "\"" + run_dir.string() + "\"",
                     "a hifi run directory with sampled/sampled.pvd (a run with output.sampled_every > 0)");
  // the .pvd's times are rounded to 9 digits: choose by them with a margin, then keep the frames' own
  const std::vector<PvdEntry> all = read_pvd(pvd);
  std::vector<PvdEntry> chosen;
  for (const auto& e : all) {
    const double tol = 1e-8 * std::max(1.0, std::abs(e.time_s));
    if (e.time_s >= start_s - tol && e.time_s <= end_s + tol) chosen.push_back(e);
  }
  std::vector<PvdEntry> kept;
  for (std::size_t k = 0; k < chosen.size(); k += std::size_t(every)) kept.push_back(chosen[k]);
  if (kept.size() < 2)
    throw InputError("pod run \"" + run_name(run_dir) + "\" frames", std::to_string(kept.size()),
                     "expected at least 2 frames from " + format_value(start_s) + " s (every " + std::to_string(every) +
                         "; " + pvd.string() + " lists " + std::to_string(all.size()) + ")");

  SampledFrames f;
  f.run = run_name(run_dir);
  f.fields = fields;
  f.time_s.resize(Eigen::Index(kept.size()));
  hifi::RasterSpec spec;
  Eigen::Index n = 0;
  for (std::size_t j = 0; j < kept.size(); ++j) {
    const fs::path file = run_dir / "sampled" / kept[j].file;
    const hifi::SampledFrame frame = hifi::read_sampled_frame(file);
    if (j == 0) {
      spec = frame.spec;
      n = spec.size();
      f.raster = {spec.nx, spec.ny, spec.point_m(0, 0), Eigen::Vector2d(spec.dx_m(), spec.dy_m())};
      f.snapshots.resize(n * Eigen::Index(fields.size()), Eigen::Index(kept.size()));
      f.masked.assign(std::size_t(f.snapshots.rows()), false);
    } else if (!(frame.spec == spec)) {
      throw InputError(file.string() + ": a raster of " + std::to_string(frame.spec.nx) + " x " + std::to_string(frame.spec.ny) +
                       " points over another window than the run's first frame");
    }
    PANTO_CHECK(Eigen::Index(frame.mask.size()) == n, "one mask value per raster point");
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const hifi::SampledField* s = frame.field(fields[c]);
      if (!s) {
        std::string names;
        for (const auto& g : frame.fields) names += (names.empty() ? "" : ", ") + g.name;
        throw InputError(file.string() + ": pod.fields[" + std::to_string(c) + "] = \"" + fields[c] +
                         "\": no such point array (the frame holds " + names + ")");
      }
      for (Eigen::Index p = 0; p < n; ++p) {
        const Eigen::Index row = Eigen::Index(c) * n + p;
        f.snapshots(row, Eigen::Index(j)) = s->values[std::size_t(p)];
        if (frame.mask[std::size_t(p)] != hifi::SampleMask::flow) f.masked[std::size_t(row)] = true;
      }
    }
    f.time_s(Eigen::Index(j)) = frame.time_s;
    f.steps.push_back(frame.step);
  }
  return f;
}

rom::Pod sampled_pod(const std::vector<SampledFrames>& runs, int max_modes) {
  if (runs.empty()) throw InputError("pod.runs", "[]", "expected at least one run with sampled fields");
  const SampledFrames& first = runs.front();
  Eigen::Index m = 0;
  for (const auto& r : runs) {
    check_same_layout(r, first.fields, first.raster, "run \"" + first.run + "\"");
    m += r.frames();
  }
  const Eigen::Index rows = first.snapshots.rows();
  Eigen::MatrixXd X(rows, m);
  std::vector<bool> excluded(std::size_t(rows), false);
  Eigen::Index col = 0;
  for (const auto& r : runs) {
    X.middleCols(col, r.frames()) = r.snapshots;
    col += r.frames();
    for (std::size_t p = 0; p < excluded.size(); ++p) excluded[p] = excluded[p] || r.masked[p];
  }
  const double area = first.raster.spacing_m.x() * first.raster.spacing_m.y();
  return rom::Pod::compute(X, Eigen::VectorXd::Constant(rows, area), excluded, max_modes);
}

Eigen::MatrixXd pod_coefficients(const rom::Pod& pod, const SampledFrames& frames, int r) {
  if (r < 0) r = pod.modes_kept();
  PANTO_CHECK(r <= pod.modes_kept() && frames.snapshots.rows() == pod.points(), "frames on the POD's points");
  const Eigen::VectorXd w = run_weights(pod, frames);
  const Eigen::MatrixXd Phi = pod.modes().leftCols(r);
  const Eigen::MatrixXd WPhi = w.asDiagonal() * Phi;
  // (Φᵀ W' Φ) a = Φᵀ W' (x − x̄); Φᵀ W' Φ = I when the run masks nothing the POD keeps
  const Eigen::MatrixXd gram = Phi.transpose() * WPhi;
  const Eigen::MatrixXd rhs = WPhi.transpose() * (frames.snapshots.colwise() - pod.mean());
  return gram.ldlt().solve(rhs).transpose();
}

FieldErrorSums& FieldErrorSums::operator+=(const FieldErrorSums& o) {
  error += o.error;
  reference += o.reference;
  frames += o.frames;
  return *this;
}

double FieldErrorSums::relative() const {
  return frames > 0 && reference > 0 ? std::sqrt(error / reference) : std::numeric_limits<double>::quiet_NaN();
}

FieldErrorSums field_error_sums(const Eigen::MatrixXd& measured, const Eigen::MatrixXd& modelled, const Eigen::VectorXd& mean,
                                const Eigen::VectorXd& weights) {
  PANTO_CHECK(measured.rows() == modelled.rows() && measured.cols() == modelled.cols(), "measured and modelled frames aligned");
  PANTO_CHECK(mean.size() == measured.rows() && weights.size() == measured.rows(), "one mean and weight per point");
  FieldErrorSums s;
  s.error = (weights.asDiagonal() * (measured - modelled).cwiseAbs2()).sum();
  s.reference = (weights.asDiagonal() * (measured.colwise() - mean).cwiseAbs2()).sum();
  s.frames = long(measured.cols());
  return s;
}

FieldError field_error(const rom::SurrogateModel& model, const rom::PodField& field, const std::vector<SampledFrames>& runs,
                       const std::vector<InputSeries>& inputs) {
  PANTO_CHECK(runs.size() == inputs.size(), "one input series per run");
  if (field.arx.empty()) throw InputError("pod \"" + field.field + "\".arx", "none", "expected a POD field with POD-ARX models");
  const int r = int(field.arx.coefficients.size());
  int n0 = 0;
  for (const auto& c : field.arx.coefficients) n0 = std::max(n0, c.model.orders().first_free_sample());
  FieldError e;
  FieldErrorSums model_sums, projection_sums;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const SampledFrames& f = runs[k];
    check_same_layout(f, field.components.empty() ? std::vector<std::string>{field.field} : field.components, field.raster,
                      "POD field \"" + field.field + "\"");
    const double Ts = frame_spacing(f);
    if (std::abs(Ts - field.arx.sample_time_s) > 1e-6 * field.arx.sample_time_s)
      throw InputError("pod run \"" + f.run + "\" frame spacing", format_value(Ts),
                       "expected the POD-ARX sample time, " + format_value(field.arx.sample_time_s) + " s");
    e.runs.push_back(f.run);
    if (f.frames() <= n0) continue;
    const Eigen::MatrixXd a = pod_coefficients(field.pod, f, r);
    const Eigen::MatrixXd u = interpolate_inputs(inputs[k], f.time_s, "pod run \"" + f.run + "\" inputs");
    const Eigen::MatrixXd a_model = rom::simulate_pod_coefficients(model, field, u, a);
    const Eigen::Index m = f.frames() - n0;
    const Eigen::VectorXd w = run_weights(field.pod, f);
    const Eigen::MatrixXd x = f.snapshots.rightCols(m);
    model_sums += field_error_sums(x, rom::reconstruct_fields(field, a_model.bottomRows(m)), field.pod.mean(), w);
    projection_sums += field_error_sums(x, rom::reconstruct_fields(field, a.bottomRows(m)), field.pod.mean(), w);
  }
  e.frames = model_sums.frames;
  e.pod_arx = model_sums.relative();
  e.projection = projection_sums.relative();
  return e;
}

std::vector<rom::OutputModel> fit_coefficient_models(const TrainingSet& set, const std::vector<rom::InputChannel>& inputs,
                                                     const PodArxSettings& s, const TrainingSet* validation) {
  if (set.inputs().size() != inputs.size())
    throw InputError("pod coefficient set inputs", std::to_string(set.inputs().size()),
                     "expected one per model input (" + std::to_string(inputs.size()) + ")");
  ChannelScaling scaling = set.scaling();
  for (std::size_t j = 0; j < inputs.size(); ++j) {
    scaling.input_offset(Eigen::Index(j)) = inputs[j].offset;
    scaling.input_scale(Eigen::Index(j)) = inputs[j].scale;
  }
  const TrainingSet nt = set.normalised(scaling);
  const TrainingSet nv = validation ? validation->normalised(scaling) : TrainingSet(set.sample_time_s(), set.inputs(), set.outputs());
  OrderGrid grid{s.na, s.nb, s.delays.empty() ? std::vector<int>(inputs.size(), 0) : s.delays, s.max_pole_radius};
  OeSettings oe;
  oe.loss = s.loss;
  oe.max_pole_radius = s.max_pole_radius;
  Eigen::Index longest = 0;
  for (const auto& run : set.runs()) longest = std::max(longest, run.samples());
  std::vector<rom::OutputModel> models;
  for (int o = 0; o < int(set.outputs().size()); ++o) {
    const std::string& name = set.outputs()[std::size_t(o)].name;
    const OrderSelection sel = select_orders(nt, nullptr, o, grid, OrderCriterion::kAic, true);
    if (sel.best < 0) throw InputError("pod.arx.na", "[...]", "orders with a stable model for coefficient " + name);
    const ArxLsResult ls = fit_arx_ls(nt, o, sel.candidates[std::size_t(sel.best)].orders, true);
    rom::OutputModel c;
    c.name = name;
    c.unit = set.outputs()[std::size_t(o)].unit;
    c.mean = scaling.output_mean(o);
    c.scale = scaling.output_scale(o);
    c.with_constant = true;
    if (s.output_error) {
      // fit_arx_oe's warm-up (the start's slowest pole decayed to 1 %, up to 2000 samples) would
      // not fit in runs of a few hundred frames: at most a quarter of the longest run.
      double radius = 0;
      for (Eigen::Index i = 0; i < ls.model.poles().size(); ++i) radius = std::max(radius, std::abs(ls.model.poles()(i)));
      const int decay = radius > 0 ? int(std::min(2000.0, std::ceil(std::log(0.01) / std::log(std::min(radius, 0.9999))))) : 0;
      oe.warmup_samples = std::min<int>(decay, int(longest / 4));
      const OeResult r = fit_arx_oe(nt, o, ls.model, true, oe);
      c.model = r.model;
      c.fit = r.summary;
      if (r.sandwich_covariance.size()) {
        c.covariance = r.sandwich_covariance;
        c.covariance_method = "window sandwich";
      } else if (r.covariance_ok) {
        c.covariance = r.covariance;
        c.covariance_method = "ceres (white residuals assumed)";
      }
    } else {
      c.model = ls.model;
      c.fit = {"linear least squares", "", 0, rom::kNotComputed, rom::kNotComputed, 0.0, true, "l2", 0.0};
      c.covariance = ls.covariance;
      c.covariance_method = "least squares";
    }
    if (s.noise_order > 0) c.noise = fit_residual_noise(nt, o, c.model, s.noise_order);
    if (validation) c.validation = validate(nv, o, c.model, c.noise, ValidationSettings{}, &scaling);
    models.push_back(std::move(c));
  }
  return models;
}

PodTrainReport train_pod_arx(const PodTrainSettings& s, rom::SurrogateModel& model,
                             const std::function<void(const std::string&)>& progress) {
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  if (model.inputs.empty())
    throw InputError("surrogate.inputs", "[]", "expected the model's inputs (the force model's channels and scaling) before its POD-ARX");
  if (s.runs.empty()) throw InputError("pod.runs", "[]", "expected at least one training run with sampled fields");
  if (s.modes < 0) throw InputError("pod.modes", std::to_string(s.modes), "must be >= 0 (0: by pod.energy_fraction)");
  if (s.modes == 0 && !(s.energy_fraction > 0 && s.energy_fraction <= 1))
    throw InputError("pod.energy_fraction", format_value(s.energy_fraction), "must be in (0, 1]");
  auto load = [&](const std::vector<PodRun>& runs, const std::string& key, std::vector<SampledFrames>& frames,
                  std::vector<InputSeries>& inputs) {
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const PodRun& r = runs[k];
      if (r.inputs.u.cols() != Eigen::Index(model.inputs.size()))
        throw InputError(key + "[" + std::to_string(k) + "].inputs", std::to_string(r.inputs.u.cols()) + " columns",
                         "expected one per model input (" + std::to_string(model.inputs.size()) + ")");
      frames.push_back(load_sampled_frames(r.dir, s.fields, std::isnan(r.start_s) ? s.start_s : r.start_s, s.every, r.end_s));
      inputs.push_back(r.inputs);
    }
  };
  std::vector<SampledFrames> train, valid;
  std::vector<InputSeries> train_in, valid_in;
  load(s.runs, "pod.runs", train, train_in);
  load(s.validation_runs, "pod.validation_runs", valid, valid_in);
  const double Ts = frame_spacing(train.front());
  for (const auto* set : {&train, &valid})
    for (const auto& f : *set) {
      const double t = frame_spacing(f);
      if (std::abs(t - Ts) > 1e-6 * Ts)
        throw InputError("pod run \"" + f.run + "\" frame spacing", format_value(t),
                         "expected that of run \"" + train.front().run + "\", " + format_value(Ts) + " s");
    }

  PodTrainReport rep;
  for (const auto& f : train) rep.frames += long(f.frames());
  auto t0 = std::chrono::steady_clock::now();
  const rom::Pod all = sampled_pod(train);
  rep.pod_time_s = seconds_since(t0);
  rep.cumulative_energy_fraction = all.cumulative_energy_fraction();
  rep.modes_90_percent = all.modes_for_energy_fraction(0.90);
  rep.modes_99_percent = all.modes_for_energy_fraction(0.99);
  int r = s.modes > 0 ? std::min(s.modes, all.modes_kept()) : all.modes_for_energy_fraction(s.energy_fraction);
  if (r < 0) r = all.modes_kept();
  const Eigen::Index points = train.front().raster.size();
  for (Eigen::Index p = 0; p < points; ++p) rep.excluded_points += all.weights()(p) == 0 ? 1 : 0;
  char line[256];
  std::snprintf(line, sizeof line,
                "pod %s: %ld frames of %ld points x %zu fields (%ld excluded) in %.3g s; 90 %% in %d modes, 99 %% in %d; keeping %d (%.2f %%)",
                s.name.c_str(), rep.frames, long(points), s.fields.size(), rep.excluded_points, rep.pod_time_s,
                rep.modes_90_percent, rep.modes_99_percent, r, r > 0 ? 100 * rep.cumulative_energy_fraction(r - 1) : 0.0);
  say(line);
  if (r == 0) throw InputError("pod.runs", "frames without fluctuation", "expected at least one mode of non-zero energy");

  rom::PodField f{s.name, s.unit,
                  rom::Pod(all.mean(), all.modes().leftCols(r), all.energies().head(r), all.weights(), all.fluctuating_energy())};
  f.components = s.fields;
  f.raster = train.front().raster;

  std::vector<Channel> in, out;
  for (const auto& c : model.inputs) in.push_back({c.name, c.unit});
  for (int i = 0; i < r; ++i) out.push_back({"a" + std::to_string(i + 1), s.unit + "*m"});
  auto coefficient_set = [&](const std::vector<SampledFrames>& frames, const std::vector<InputSeries>& inputs) {
    TrainingSet set(Ts, in, out);
    for (std::size_t k = 0; k < frames.size(); ++k) {
      TrainingRun run;
      run.name = frames[k].run;
      run.u = interpolate_inputs(inputs[k], frames[k].time_s, "pod run \"" + frames[k].run + "\" inputs");
      run.y = pod_coefficients(f.pod, frames[k], r);
      set.add_run(std::move(run));
    }
    return set;
  };
  const TrainingSet coefficients = coefficient_set(train, train_in);
  const TrainingSet held_back = coefficient_set(valid, valid_in);
  t0 = std::chrono::steady_clock::now();
  f.arx.sample_time_s = Ts;
  f.arx.coefficients = fit_coefficient_models(coefficients, model.inputs, s.arx, valid.empty() ? nullptr : &held_back);
  rep.fit_time_s = seconds_since(t0);
  Json per = Json::array();
  for (const auto& c : f.arx.coefficients)
    per.push_back({{"name", c.name},
                   {"na", c.model.orders().na},
                   {"nb", c.model.orders().nb},
                   {"termination", c.fit.termination},
                   {"fit_percent", std::isfinite(c.validation.fit_percent) ? Json(c.validation.fit_percent) : Json(nullptr)}});
  if (!valid.empty()) {
    rep.validation = field_error(model, f, valid, valid_in);
    f.arx.validation_runs = rep.validation.runs;
    f.arx.field_error = rep.validation.pod_arx;
    f.arx.projection_error = rep.validation.projection;
  }
  std::snprintf(line, sizeof line, "pod %s: POD-ARX of %d coefficients at Ts = %.4g s in %.3g s; field error %.4g (projection %.4g) on %ld frames",
                s.name.c_str(), r, Ts, rep.fit_time_s, rep.validation.pod_arx, rep.validation.projection, rep.validation.frames);
  say(line);
  auto num = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  rep.summary = {{"field", s.name},
                 {"frames", rep.frames},
                 {"points", long(points)},
                 {"excluded_points", rep.excluded_points},
                 {"modes_kept", r},
                 {"energy_fraction_kept", rep.cumulative_energy_fraction(r - 1)},
                 {"modes_90_percent", rep.modes_90_percent},
                 {"modes_99_percent", rep.modes_99_percent},
                 {"pod_time_s", rep.pod_time_s},
                 {"fit_time_s", rep.fit_time_s},
                 {"sample_time_s", Ts},
                 {"coefficients", per},
                 {"validation_runs", rep.validation.runs},
                 {"field_error", num(rep.validation.pod_arx)},
                 {"projection_error", num(rep.validation.projection)}};
  rep.field = f;
  model.pod.push_back(std::move(f));
  return rep;
}

}  // namespace panto::fit
