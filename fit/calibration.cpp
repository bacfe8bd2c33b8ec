#include "fit/calibration.h"

#include <cmath>

#include "core/config.h"
#include "core/error.h"
#include "core/units.h"

namespace panto::fit {
namespace fs = std::filesystem;

const KeyTable& calibration_key_table() {
  static const KeyTable table = [] {
    using K = KeySpec;
    const unsigned all = kAllCases;
    KeyTable t;
    t.add({K::table("calibration").doc("Which fitted model is calibrated, and to what.").kinds(all),
           K::string("calibration.model").required().doc("the fitted model directory, relative to this file").source("the case").kinds(all),
           K::string("calibration.source")
               .required()
               .doc("where the targets come from (a publication and its table, or a run)")
               .source("the case")
               .kinds(all),
           K::string("calibration.name").def("").doc("the calibrated model's description (\"\": the fitted model's)").source("the case").kinds(all),
           K::number("calibration.speed_kmh", "km/h")
               .optional("a physical model: it holds for one speed already")
               .in(Range::positive())
               .doc("a dimensionless model: the speed the targets hold for; the calibrated model is the physical one of "
                    "that speed")
               .source("the source")
               .kinds(all),
           K::number("calibration.density_kg_per_m3", "kg/m^3")
               .def(1.225)
               .in(Range::positive())
               .doc("a dimensionless model: the air density with speed_kmh")
               .source("ISA sea level")
               .kinds(all),
           K::tables("output").doc("One calibrated output: its load on a body's span in the source.").kinds(all),
           K::string("output[].name").required().doc("the model output (rom info lists them)").source("the model").kinds(all),
           K::number("output[].span_m", "m")
               .required()
               .in(Range::positive())
               .doc("the span the sectional output stands for: N/m x span = N")
               .source("the pantograph's geometry")
               .kinds(all),
           K::number("output[].mean_N", "N").required().doc("the source's mean load on that span, the body fixed").source("the source").kinds(all),
           K::number("output[].std_N", "N")
               .required()
               .in(Range::non_negative())
               .doc("the source's standard deviation of that load, the body fixed")
               .source("the source")
               .kinds(all)},
          0);
    return t;
  }();
  return table;
}

CalibrationSpec CalibrationSpec::from_file(const fs::path& file) {
  Config config = Config::from_file(file, calibration_key_table());
  ConfigSection root = config.root();
  ConfigSection c = root.section("calibration");
  CalibrationSpec s;
  s.model = config.resolve_path(c.string("model"));
  s.source = c.string("source");
  s.name = c.string("name");
  if (c.has("speed_kmh")) s.speed_mps = kmh_to_mps(c.number("speed_kmh"));
  s.density_kg_per_m3 = c.number("density_kg_per_m3");
  for (ConfigSection o : root.sections("output"))
    s.targets.push_back({o.string("name"), o.number("span_m"), o.number("mean_N"), o.number("std_N")});
  if (s.targets.empty()) root.fail("output", "at least one [[output]]");
  config.check_all_keys_used();
  return s;
}

rom::SurrogateModel calibrate(const rom::SurrogateModel& fitted, const std::vector<CalibrationTarget>& targets,
                              const std::string& source, const std::string& name, double speed_mps,
                              double density_kg_per_m3) {
  const bool dimensionless = fitted.form == rom::SurrogateForm::kDimensionless;
  if (dimensionless && !(speed_mps > 0))
    throw InputError("calibration.speed_kmh: required for a dimensionless model (its loads scale with the speed it "
                     "runs at): the speed the targets hold for");
  if (!dimensionless && speed_mps > 0)
    throw InputError("calibration.speed_kmh: only for a dimensionless model (this one is physical: it holds for one "
                     "speed already)");
  rom::SurrogateModel m = dimensionless ? rom::at_speed(fitted, speed_mps, density_kg_per_m3, "calibration.model") : fitted;
  rom::CalibrationRecord rec;
  rec.source = source;
  rec.base_model = m.description;
  if (fitted.calibration) rec.base_model += " (calibrated to " + fitted.calibration->source + ")";
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const CalibrationTarget& target = targets[t];
    const std::string where = "output[" + std::to_string(t) + "].name = \"" + target.output + "\"";
    for (std::size_t u = 0; u < t; ++u)
      if (targets[u].output == target.output) throw InputError(where + ": named twice (output[" + std::to_string(u) + "])");
    rom::OutputModel* out = nullptr;
    std::string names;
    for (auto& o : m.outputs) {
      if (o.name == target.output) out = &o;
      names += (names.empty() ? "" : ", ") + o.name;
    }
    if (!out) throw InputError(where + ": the model has no such output (expected one of " + names + ")");
    if (!(target.span_m > 0)) throw InputError("output[" + std::to_string(t) + "].span_m: expected > 0");
    if (out->unit != "N/m") throw InputError(where + ": its unit is " + out->unit + " (expected a load per span, N/m)");
    rom::CalibrationRecord::Output r;
    r.name = target.output;
    r.span_m = target.span_m;
    r.target_mean_N = target.mean_N;
    r.target_std_N = target.std_N;
    r.mean_before = out->mean;
    r.sigma_before = out->noise.sigma() * out->scale;
    const double constant = out->with_constant ? out->scale * out->model.c() : 0.0;
    out->mean = target.mean_N / target.span_m - constant;
    if (target.std_N > 0 && !(r.sigma_before > 0))
      throw InputError(where + ": its noise has sigma 0, so std_N = " + format_value(target.std_N) + " cannot be met");
    r.noise_scale = r.sigma_before > 0 ? (target.std_N / target.span_m) / r.sigma_before : 0.0;
    out->noise = rom::ArNoise(out->noise.coefficients(), out->noise.innovation_variance() * r.noise_scale * r.noise_scale,
                              where);
    rec.outputs.push_back(r);
  }
  m.calibration = rec;
  if (!name.empty()) m.description = name;
  return m;
}

}  // namespace panto::fit
