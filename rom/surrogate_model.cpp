#include "rom/surrogate_model.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>

#include "core/config.h"
#include "core/error.h"
#include "core/json.h"
#include "rom/npy_f32.h"

namespace panto::rom {
namespace fs = std::filesystem;

void SurrogateModel::check(const std::string& where) const {
  if (form == SurrogateForm::kPhysical && !(sample_time_s > 0))
    throw InputError(where + ".sample_time_s", format_value(sample_time_s), "must be > 0");
  if (form == SurrogateForm::kDimensionless) {
    if (!(reduced_sample_time > 0))
      throw InputError(where + ".reduced_sample_time", format_value(reduced_sample_time), "must be > 0");
    if (!(reference_length_m > 0))
      throw InputError(where + ".reference_length_m", format_value(reference_length_m), "must be > 0");
  }
  if (outputs.empty()) throw InputError(where + ".outputs", "[]", "expected at least one output");
  for (std::size_t j = 0; j < inputs.size(); ++j)
    if (!(inputs[j].scale > 0))
      throw InputError(where + ".inputs[" + std::to_string(j) + "].scale", format_value(inputs[j].scale), "must be > 0");
  auto check_output = [&](const OutputModel& out, const std::string& f) {
    if (out.model.inputs() != int(inputs.size()))
      throw InputError(f + ".model.nb", std::to_string(out.model.inputs()) + " inputs",
                       "expected one per model input (" + std::to_string(inputs.size()) + ")");
    if (!(out.scale > 0)) throw InputError(f + ".scale", format_value(out.scale), "must be > 0");
    for (std::size_t i = 0; i < out.by_speed.size(); ++i)
      if (!(out.by_speed[i].speed_mps > 0) || !(out.by_speed[i].noise_sigma >= 0) ||
          (i > 0 && !(out.by_speed[i].speed_mps > out.by_speed[i - 1].speed_mps)))
        throw InputError(f + ".by_speed[" + std::to_string(i) + "]", format_value(out.by_speed[i].speed_mps) + " m/s",
                         "speeds > 0 in ascending order, noise_sigma >= 0");
    if (!out.model.is_stable()) throw InputError(f + ".model.a", "an unstable denominator", "expected every pole inside the unit circle");
    const Eigen::Index p = out.model.orders().parameters(out.with_constant);
    if (out.covariance.size() != 0 && (out.covariance.rows() != p || out.covariance.cols() != p))
      throw InputError(f + ".covariance.matrix", std::to_string(out.covariance.rows()) + "x" + std::to_string(out.covariance.cols()),
                       "expected " + std::to_string(p) + "x" + std::to_string(p) + " (one row per parameter)");
  };
  for (std::size_t o = 0; o < outputs.size(); ++o) check_output(outputs[o], where + ".outputs[" + std::to_string(o) + "]");
  for (std::size_t k = 0; k < pod.size(); ++k) {
    const PodField& pf = pod[k];
    const std::string f = where + ".pod[" + std::to_string(k) + "]";
    const long stacked = long(std::max<std::size_t>(1, pf.components.size()));
    if (pf.raster.nx != 0 || pf.raster.ny != 0) {
      if (pf.raster.nx < 1 || pf.raster.ny < 1 || !(pf.raster.spacing_m.minCoeff() > 0))
        throw InputError(f + ".raster", std::to_string(pf.raster.nx) + " x " + std::to_string(pf.raster.ny),
                         "expected nx, ny >= 1 and spacings > 0");
      if (pf.raster.size() * stacked != long(pf.pod.points()))
        throw InputError(f + ".points", std::to_string(pf.pod.points()),
                         "expected the raster's " + std::to_string(pf.raster.size()) + " points times " +
                             std::to_string(stacked) + " components");
    }
    if (pf.arx.empty()) continue;
    if (!(pf.arx.sample_time_s > 0))
      throw InputError(f + ".arx.sample_time_s", format_value(pf.arx.sample_time_s), "must be > 0");
    if (long(pf.arx.coefficients.size()) != pf.pod.modes_kept())
      throw InputError(f + ".arx.coefficients", std::to_string(pf.arx.coefficients.size()) + " models",
                       "expected one per kept mode (" + std::to_string(pf.pod.modes_kept()) + ")");
    for (std::size_t i = 0; i < pf.arx.coefficients.size(); ++i)
      check_output(pf.arx.coefficients[i], f + ".arx.coefficients[" + std::to_string(i) + "]");
  }
}

namespace {

Json number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json vector_json(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

Json matrix_json(const Eigen::MatrixXd& m) {
  Json a = Json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) a.push_back(vector_json(m.row(r).transpose()));
  return a;
}

Json validation_json(const ValidationRecord& v) {
  Json j;
  j["runs"] = v.runs;
  j["fit_basis"] = v.fit_basis;
  j["fit_percent"] = number_or_null(v.fit_percent);
  j["sigma_ratio"] = number_or_null(v.sigma_ratio);
  j["frequency"] = Json::array();
  for (const auto& f : v.frequency)
    j["frequency"].push_back({{"input", f.input},
                              {"frequency_Hz", f.frequency_Hz},
                              {"measured_gain", number_or_null(f.measured_gain)},
                              {"model_gain", number_or_null(f.model_gain)},
                              {"gain_ratio", number_or_null(f.gain_ratio)},
                              {"phase_error_rad", number_or_null(f.phase_error_rad)},
                              {"measured_relative_error", number_or_null(f.measured_relative_error)}});
  j["bands"] = Json::array();
  for (const auto& b : v.bands)
    j["bands"].push_back({{"f_min_Hz", b.f_min_Hz},
                          {"f_max_Hz", b.f_max_Hz},
                          {"measured", number_or_null(b.measured)},
                          {"model", number_or_null(b.model)},
                          {"segments", b.segments},
                          {"valid", b.valid}});
  j["measured_mean"] = number_or_null(v.measured_mean);
  j["model_mean"] = number_or_null(v.model_mean);
  j["measured_sigma"] = number_or_null(v.measured_sigma);
  j["model_sigma"] = number_or_null(v.model_sigma);
  j["measured_peak_Hz"] = number_or_null(v.measured_peak_Hz);
  j["model_peak_Hz"] = number_or_null(v.model_peak_Hz);
  j["speed_mps"] = number_or_null(v.speed_mps);
  j["density_kg_per_m3"] = number_or_null(v.density_kg_per_m3);
  return j;
}

std::string safe_name(const std::string& field) {
  std::string s;
  for (char c : field) s.push_back(std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? c : '_');
  return s;
}

// A JSON value with the path that leads to it, for one-line errors: "FILE: outputs[0].model.a: …".
class Node {
 public:
  Node(const Json& j, std::string file, std::string path) : j_(j), file_(std::move(file)), path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& what) const { throw InputError(file_ + ": " + path_ + ": " + what); }
  [[noreturn]] void fail_value(const std::string& expected) const {
    std::string v = j_.dump();
    if (v.size() > 40) v = v.substr(0, 37) + "...";
    throw InputError(file_ + ": " + path_ + " = " + v + ": " + expected);
  }
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }

  /// An object whose keys are all in `allowed` (an unknown key is an error: a misspelt key
  /// must not be skipped silently).
  Node object(std::initializer_list<const char*> allowed) const {
    if (!j_.is_object()) fail_value("expected an object");
    std::set<std::string> ok(allowed.begin(), allowed.end());
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!ok.count(it.key())) Node(it.value(), file_, sub(it.key())).fail("unknown key");
    return *this;
  }
  bool has(const std::string& key) const { return j_.contains(key); }
  Node at(const std::string& key) const {
    if (!j_.contains(key)) Node(j_, file_, sub(key)).fail("missing");
    return Node(j_.at(key), file_, sub(key));
  }
  std::size_t size() const {
    if (!j_.is_array()) fail_value("expected an array");
    return j_.size();
  }
  Node operator[](std::size_t i) const { return Node(j_.at(i), file_, path_ + "[" + std::to_string(i) + "]"); }
  std::string string() const {
    if (!j_.is_string()) fail_value("expected a string");
    return j_.get<std::string>();
  }
  /// A number; null reads as "not computed" (NaN) where `nullable`.
  double number(bool nullable = false) const {
    if (nullable && j_.is_null()) return kNotComputed;
    if (!j_.is_number()) fail_value(nullable ? "expected a number or null" : "expected a number");
    return j_.get<double>();
  }
  long integer(long min_value) const {
    if (!j_.is_number_integer()) fail_value("expected an integer");
    const long v = j_.get<long>();
    if (v < min_value) fail_value("must be >= " + std::to_string(min_value));
    return v;
  }
  bool boolean() const {
    if (!j_.is_boolean()) fail_value("expected true or false");
    return j_.get<bool>();
  }
  Eigen::VectorXd vector(long expected = -1) const {
    const std::size_t n = size();
    if (expected >= 0 && long(n) != expected)
      fail_value("expected " + std::to_string(expected) + " numbers");
    Eigen::VectorXd v(static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) v(Eigen::Index(i)) = (*this)[i].number();
    return v;
  }
  std::vector<std::string> strings() const {
    std::vector<std::string> s;
    for (std::size_t i = 0; i < size(); ++i) s.push_back((*this)[i].string());
    return s;
  }

 private:
  std::string sub(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const Json& j_;
  std::string file_, path_;
};

ValidationRecord read_validation(const Node& n) {
  n.object({"runs", "fit_basis", "fit_percent", "sigma_ratio", "frequency", "bands", "measured_mean", "model_mean",
            "measured_sigma", "model_sigma", "measured_peak_Hz", "model_peak_Hz", "speed_mps",
            "density_kg_per_m3"});
  ValidationRecord v;
  v.runs = n.at("runs").strings();
  if (n.has("fit_basis")) v.fit_basis = n.at("fit_basis").string();
  const auto optional = [&](const char* key, double& to) {
    if (n.has(key)) to = n.at(key).number(true);
  };
  optional("measured_mean", v.measured_mean);
  optional("model_mean", v.model_mean);
  optional("measured_sigma", v.measured_sigma);
  optional("model_sigma", v.model_sigma);
  optional("measured_peak_Hz", v.measured_peak_Hz);
  optional("model_peak_Hz", v.model_peak_Hz);
  optional("speed_mps", v.speed_mps);
  optional("density_kg_per_m3", v.density_kg_per_m3);
  v.fit_percent = n.at("fit_percent").number(true);
  v.sigma_ratio = n.at("sigma_ratio").number(true);
  const Node f = n.at("frequency");
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Node e = f[i].object({"input", "frequency_Hz", "measured_gain", "model_gain", "gain_ratio", "phase_error_rad",
                                "measured_relative_error"});
    v.frequency.push_back({int(e.at("input").integer(0)), e.at("frequency_Hz").number(), e.at("measured_gain").number(true),
                           e.at("model_gain").number(true), e.at("gain_ratio").number(true),
                           e.at("phase_error_rad").number(true),
                           e.has("measured_relative_error") ? e.at("measured_relative_error").number(true) : kNotComputed});
  }
  const Node b = n.at("bands");
  for (std::size_t i = 0; i < b.size(); ++i) {
    const Node e = b[i].object({"f_min_Hz", "f_max_Hz", "measured", "model", "segments", "valid"});
    v.bands.push_back({e.at("f_min_Hz").number(), e.at("f_max_Hz").number(), e.at("measured").number(true),
                       e.at("model").number(true), int(e.at("segments").integer(0)), e.at("valid").boolean()});
  }
  return v;
}

OutputModel read_output(const Node& n, int inputs) {
  n.object({"name", "unit", "mean", "scale", "model", "covariance", "noise", "fit", "validation", "by_speed"});
  OutputModel o;
  o.name = n.at("name").string();
  o.unit = n.at("unit").string();
  o.mean = n.at("mean").number();
  o.scale = n.at("scale").number();

  const Node m = n.at("model").object({"structure", "na", "nb", "delay", "a", "b", "c", "with_constant"});
  const std::string structure = m.at("structure").string();
  if (structure != "arx") m.at("structure").fail_value("expected \"arx\"");
  ArxOrders orders;
  orders.na = int(m.at("na").integer(0));
  const Node nb = m.at("nb"), delay = m.at("delay");
  if (long(nb.size()) != inputs) nb.fail_value("expected one order per input (" + std::to_string(inputs) + ")");
  if (long(delay.size()) != inputs) delay.fail_value("expected one delay per input (" + std::to_string(inputs) + ")");
  for (int j = 0; j < inputs; ++j) {
    orders.nb.push_back(int(nb[std::size_t(j)].integer(0)));
    orders.delay.push_back(int(delay[std::size_t(j)].integer(0)));
  }
  const Eigen::VectorXd a = m.at("a").vector(orders.na);
  const Node bn = m.at("b");
  if (long(bn.size()) != inputs) bn.fail_value("expected one tap list per input (" + std::to_string(inputs) + ")");
  std::vector<Eigen::VectorXd> b;
  for (int j = 0; j < inputs; ++j) b.push_back(bn[std::size_t(j)].vector(orders.nb[std::size_t(j)]));
  o.with_constant = m.at("with_constant").boolean();
  o.model = ArxModel(orders, a, b, m.at("c").number());

  const Node cov = n.at("covariance").object({"method", "parameters", "matrix"});
  o.covariance_method = cov.at("method").string();
  const Node rows = cov.at("matrix");
  const long p = orders.parameters(o.with_constant);
  if (rows.size() != 0) {
    if (long(rows.size()) != p) rows.fail_value("expected " + std::to_string(p) + " rows (one per parameter) or none");
    o.covariance.resize(p, p);
    for (long r = 0; r < p; ++r) o.covariance.row(r) = rows[std::size_t(r)].vector(p).transpose();
  }

  const Node noise = n.at("noise").object({"model", "order", "coefficients", "innovation_variance", "sigma"});
  if (noise.at("model").string() != "ar") noise.at("model").fail_value("expected \"ar\"");
  const long order = noise.at("order").integer(0);
  o.noise = ArNoise(noise.at("coefficients").vector(order), noise.at("innovation_variance").number(),
                    noise.file() + ": " + noise.path());

  const Node fit = n.at("fit").object(
      {"termination", "message", "iterations", "initial_cost", "final_cost", "time_s", "usable", "loss", "loss_scale"});
  o.fit.termination = fit.at("termination").string();
  o.fit.message = fit.at("message").string();
  o.fit.iterations = int(fit.at("iterations").integer(0));
  o.fit.initial_cost = fit.at("initial_cost").number(true);
  o.fit.final_cost = fit.at("final_cost").number(true);
  o.fit.time_s = fit.at("time_s").number();
  o.fit.usable = fit.at("usable").boolean();
  o.fit.loss = fit.at("loss").string();
  o.fit.loss_scale = fit.at("loss_scale").number();
  o.validation = read_validation(n.at("validation"));
  if (n.has("by_speed")) {
    const Node b = n.at("by_speed");
    for (std::size_t i = 0; i < b.size(); ++i) {
      const Node e = b[i].object({"speed_mps", "mean", "noise_sigma"});
      o.by_speed.push_back({e.at("speed_mps").number(), e.at("mean").number(), e.at("noise_sigma").number()});
    }
  }
  return o;
}

PodField read_pod(const Node& n, const fs::path& dir, int inputs) {
  n.object({"field", "unit", "points", "modes", "energies", "fluctuating_energy", "modes_90_percent", "modes_99_percent",
            "mean_file", "modes_file", "weights_file", "components", "raster", "arx"});
  PodField f;
  f.field = n.at("field").string();
  f.unit = n.at("unit").string();
  const long points = n.at("points").integer(1), modes = n.at("modes").integer(0);
  const Eigen::VectorXd energies = n.at("energies").vector(modes);
  const double fluctuating = n.at("fluctuating_energy").number();
  auto array = [&](const char* key, long cols) {
    const Node file = n.at(key);
    const fs::path path = dir / file.string();
    if (!fs::exists(path)) file.fail_value("no such file in " + dir.string());
    Eigen::MatrixXd a = read_npy_f32(path);
    if (a.rows() != points || a.cols() != cols)
      file.fail_value("holds a (" + std::to_string(a.rows()) + ", " + std::to_string(a.cols()) + ") array: expected (" +
                      std::to_string(points) + ", " + std::to_string(cols) + ")");
    return a;
  };
  const Eigen::MatrixXd mean = array("mean_file", 1), mode_matrix = array("modes_file", modes),
                        weights = array("weights_file", 1);
  f.pod = Pod(mean.col(0), mode_matrix, energies, weights.col(0), fluctuating);
  // Optional (absent in files written before POD-ARX): the stacked fields, the raster, the
  // coefficient models.
  if (n.has("components")) f.components = n.at("components").strings();
  if (n.has("raster")) {
    const Node r = n.at("raster").object({"nx", "ny", "origin_m", "spacing_m"});
    f.raster.nx = int(r.at("nx").integer(1));
    f.raster.ny = int(r.at("ny").integer(1));
    f.raster.origin_m = r.at("origin_m").vector(2);
    f.raster.spacing_m = r.at("spacing_m").vector(2);
  }
  if (n.has("arx")) {
    const Node a = n.at("arx").object({"sample_time_s", "coefficients", "validation"});
    f.arx.sample_time_s = a.at("sample_time_s").number();
    const Node c = a.at("coefficients");
    for (std::size_t i = 0; i < c.size(); ++i) f.arx.coefficients.push_back(read_output(c[i], inputs));
    const Node v = a.at("validation").object({"runs", "field_error", "projection_error"});
    f.arx.validation_runs = v.at("runs").strings();
    f.arx.field_error = v.at("field_error").number(true);
    f.arx.projection_error = v.at("projection_error").number(true);
  }
  return f;
}

}  // namespace

SurrogateModel at_speed(const SurrogateModel& m, double speed_mps, double density_kg_per_m3, const std::string& where) {
  if (m.form == SurrogateForm::kPhysical) return m;
  if (!(speed_mps > 0)) throw InputError(where + ": speed_mps", format_value(speed_mps), "must be > 0");
  if (!(density_kg_per_m3 > 0)) throw InputError(where + ": density_kg_per_m3", format_value(density_kg_per_m3), "must be > 0");
  const double D = m.reference_length_m, qD = 0.5 * density_kg_per_m3 * speed_mps * speed_mps * D;
  SurrogateModel p = m;
  p.form = SurrogateForm::kPhysical;
  p.sample_time_s = m.reduced_sample_time * D / speed_mps;
  p.reduced_sample_time = 0;
  p.reference_length_m = 0;
  p.description = m.description + " at " + format_value(speed_mps) + " m/s";
  for (std::size_t j = 0; j < p.inputs.size(); ++j) {
    InputChannel& in = p.inputs[j];
    const double f = in.unit == "m" ? D : in.unit == "m/s" ? speed_mps : 0.0;
    if (f == 0) throw InputError(where + ".inputs[" + std::to_string(j) + "].unit", "\"" + in.unit + "\"", "\"m\" or \"m/s\" in a dimensionless model");
    in.offset *= f;
    in.scale *= f;
  }
  for (std::size_t o = 0; o < p.outputs.size(); ++o) {
    OutputModel& out = p.outputs[o];
    if (out.unit != "N/m")
      throw InputError(where + ".outputs[" + std::to_string(o) + "].unit", "\"" + out.unit + "\"", "\"N/m\" in a dimensionless model");
    if (!out.by_speed.empty()) {
      const auto& pts = out.by_speed;  // ascending in speed (write_surrogate checks)
      double w = 0;
      std::size_t i = 0;
      if (speed_mps <= pts.front().speed_mps) {
        i = 0;
      } else if (speed_mps >= pts.back().speed_mps) {
        i = pts.size() - 1;
      } else {
        while (pts[i + 1].speed_mps < speed_mps) ++i;
        w = (speed_mps - pts[i].speed_mps) / (pts[i + 1].speed_mps - pts[i].speed_mps);
      }
      const auto lerp = [&](double SpeedPoint::*f) { return w > 0 ? (1 - w) * pts[i].*f + w * pts[i + 1].*f : pts[i].*f; };
      out.mean = lerp(&SpeedPoint::mean);
      const double sigma = lerp(&SpeedPoint::noise_sigma);
      if (out.noise.sigma() > 0)
        out.noise = ArNoise(out.noise.coefficients(), out.noise.innovation_variance() * std::pow(sigma / out.noise.sigma(), 2));
      out.by_speed.clear();
    }
    out.mean *= qD;
    out.scale *= qD;
  }
  return p;
}

Json calibration_json(const CalibrationRecord& c) {
  Json outputs = Json::array();
  for (const auto& o : c.outputs)
    outputs.push_back({{"name", o.name}, {"span_m", o.span_m}, {"target_mean_N", o.target_mean_N},
                       {"target_std_N", o.target_std_N}, {"mean_before", o.mean_before}, {"sigma_before", o.sigma_before},
                       {"noise_scale", o.noise_scale}});
  return {{"source", c.source}, {"base_model", c.base_model}, {"outputs", outputs}};
}

void write_surrogate(const fs::path& dir, const SurrogateModel& m) {
  m.check();
  fs::create_directories(dir);
  Json j;
  j["format"] = "panto.surrogate";
  j["schema_version"] = SurrogateModel::kSchemaVersion;
  j["description"] = m.description;
  if (m.form == SurrogateForm::kDimensionless) {
    j["form"] = "dimensionless";
    j["reduced_sample_time"] = m.reduced_sample_time;
    j["reference_length_m"] = m.reference_length_m;
  } else {
    j["sample_time_s"] = m.sample_time_s;
  }
  j["inputs"] = Json::array();
  for (const auto& in : m.inputs)
    j["inputs"].push_back({{"name", in.name}, {"unit", in.unit}, {"offset", in.offset}, {"scale", in.scale}});
  auto output_json = [](const OutputModel& o) {
    Json out;
    out["name"] = o.name;
    out["unit"] = o.unit;
    out["mean"] = o.mean;
    out["scale"] = o.scale;
    Json model;
    model["structure"] = "arx";
    model["na"] = o.model.orders().na;
    model["nb"] = o.model.orders().nb;
    model["delay"] = o.model.orders().delay;
    model["a"] = vector_json(o.model.a());
    model["b"] = Json::array();
    for (const auto& b : o.model.b()) model["b"].push_back(vector_json(b));
    model["c"] = o.model.c();
    model["with_constant"] = o.with_constant;
    out["model"] = model;
    out["covariance"] = {{"method", o.covariance_method},
                         {"parameters", o.model.parameter_names(o.with_constant)},
                         {"matrix", matrix_json(o.covariance)}};
    if (!o.by_speed.empty()) {
      out["by_speed"] = Json::array();
      for (const auto& p : o.by_speed)
        out["by_speed"].push_back({{"speed_mps", p.speed_mps}, {"mean", p.mean}, {"noise_sigma", p.noise_sigma}});
    }
    out["noise"] = {{"model", "ar"},
                    {"order", o.noise.order()},
                    {"coefficients", vector_json(o.noise.coefficients())},
                    {"innovation_variance", o.noise.innovation_variance()},
                    {"sigma", o.noise.sigma()}};
    out["fit"] = {{"termination", o.fit.termination}, {"message", o.fit.message},
                  {"iterations", o.fit.iterations},   {"initial_cost", number_or_null(o.fit.initial_cost)},
                  {"final_cost", number_or_null(o.fit.final_cost)}, {"time_s", o.fit.time_s},
                  {"usable", o.fit.usable},           {"loss", o.fit.loss},
                  {"loss_scale", o.fit.loss_scale}};
    out["validation"] = validation_json(o.validation);
    return out;
  };
  j["outputs"] = Json::array();
  for (const auto& o : m.outputs) j["outputs"].push_back(output_json(o));
  j["training_runs"] = Json::array();
  for (const auto& r : m.training_runs)
    j["training_runs"].push_back({{"name", r.name}, {"case_hash", r.case_hash}, {"samples", r.samples}});
  j["pod"] = Json::array();
  for (const auto& p : m.pod) {
    const std::string stem = "pod_" + safe_name(p.field);
    write_npy_f32(dir / (stem + "_mean.npy"), p.pod.mean());
    write_npy_f32(dir / (stem + "_modes.npy"), p.pod.modes());
    write_npy_f32(dir / (stem + "_weights.npy"), p.pod.weights());
    j["pod"].push_back({{"field", p.field},
                        {"unit", p.unit},
                        {"points", p.pod.points()},
                        {"modes", p.pod.modes_kept()},
                        {"energies", vector_json(p.pod.energies())},
                        {"fluctuating_energy", p.pod.fluctuating_energy()},
                        {"modes_90_percent", p.pod.modes_for_energy_fraction(0.90)},
                        {"modes_99_percent", p.pod.modes_for_energy_fraction(0.99)},
                        {"mean_file", stem + "_mean.npy"},
                        {"modes_file", stem + "_modes.npy"},
                        {"weights_file", stem + "_weights.npy"}});
    // The optional parts only when present: a POD without them is written as before.
    Json& pj = j["pod"].back();
    if (!p.components.empty()) pj["components"] = p.components;
    if (p.raster.nx > 0)
      pj["raster"] = {{"nx", p.raster.nx}, {"ny", p.raster.ny}, {"origin_m", vector_json(p.raster.origin_m)},
                      {"spacing_m", vector_json(p.raster.spacing_m)}};
    if (!p.arx.empty()) {
      Json coefficients = Json::array();
      for (const auto& c : p.arx.coefficients) coefficients.push_back(output_json(c));
      pj["arx"] = {{"sample_time_s", p.arx.sample_time_s},
                   {"coefficients", coefficients},
                   {"validation", {{"runs", p.arx.validation_runs},
                                   {"field_error", number_or_null(p.arx.field_error)},
                                   {"projection_error", number_or_null(p.arx.projection_error)}}}};
    }
  }
  if (m.calibration) j["calibration"] = calibration_json(*m.calibration);
  write_json_atomic(dir / "surrogate.json", j);
}

SurrogateModel read_surrogate(const fs::path& dir) {
  const fs::path file = dir / "surrogate.json";
  if (!fs::exists(file)) throw InputError(file.string() + ": no such file (expected a surrogate model directory)");
  const Json j = read_json(file);
  const Node root(j, file.string(), "");
  if (!j.is_object()) root.fail_value("expected an object");
  const Node format = root.at("format");
  if (format.string() != "panto.surrogate") format.fail_value("expected \"panto.surrogate\"");
  const long version = root.at("schema_version").integer(1);
  if (version > SurrogateModel::kSchemaVersion)
    root.at("schema_version").fail_value("this build reads surrogate files up to version " +
                                         std::to_string(SurrogateModel::kSchemaVersion) + ": update panto");
  root.object({"format", "schema_version", "description", "form", "sample_time_s", "reduced_sample_time",
               "reference_length_m", "inputs", "outputs", "training_runs", "pod", "calibration"});
  SurrogateModel m;
  m.description = root.at("description").string();
  const std::string form = root.has("form") ? root.at("form").string() : "physical";
  if (form == "dimensionless") {
    m.form = SurrogateForm::kDimensionless;
    m.reduced_sample_time = root.at("reduced_sample_time").number();
    m.reference_length_m = root.at("reference_length_m").number();
  } else if (form == "physical") {
    m.sample_time_s = root.at("sample_time_s").number();
  } else {
    root.at("form").fail_value("expected \"physical\" or \"dimensionless\"");
  }
  const Node inputs = root.at("inputs");
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const Node in = inputs[i].object({"name", "unit", "offset", "scale"});
    m.inputs.push_back({in.at("name").string(), in.at("unit").string(), in.at("offset").number(), in.at("scale").number()});
  }
  const Node outputs = root.at("outputs");
  for (std::size_t o = 0; o < outputs.size(); ++o) m.outputs.push_back(read_output(outputs[o], int(m.inputs.size())));
  const Node runs = root.at("training_runs");
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const Node run = runs[r].object({"name", "case_hash", "samples"});
    m.training_runs.push_back({run.at("name").string(), run.at("case_hash").string(), run.at("samples").integer(0)});
  }
  const Node pod = root.at("pod");
  for (std::size_t p = 0; p < pod.size(); ++p) m.pod.push_back(read_pod(pod[p], dir, int(m.inputs.size())));
  if (root.has("calibration")) {
    const Node c = root.at("calibration").object({"source", "base_model", "outputs"});
    CalibrationRecord rec;
    rec.source = c.at("source").string();
    rec.base_model = c.at("base_model").string();
    const Node outs = c.at("outputs");
    for (std::size_t o = 0; o < outs.size(); ++o) {
      const Node n = outs[o].object({"name", "span_m", "target_mean_N", "target_std_N", "mean_before", "sigma_before",
                                     "noise_scale"});
      rec.outputs.push_back({n.at("name").string(), n.at("span_m").number(), n.at("target_mean_N").number(),
                             n.at("target_std_N").number(), n.at("mean_before").number(), n.at("sigma_before").number(),
                             n.at("noise_scale").number()});
    }
    m.calibration = rec;
  }
  try {
    m.check("surrogate");
  } catch (const InputError& e) {
    throw InputError(file.string() + ": " + e.what());
  }
  return m;
}

}  // namespace panto::rom
