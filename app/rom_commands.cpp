#include "app/rom_commands.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "core/config.h"
#include "core/error.h"
#include "fit/calibration.h"
#include "fit/surrogate_check.h"
#include "fit/train_case.h"
#include "fit/validation.h"
#include "rom/surrogate_model.h"

namespace panto::app {
namespace fs = std::filesystem;

Json rom_train(const fs::path& train_file, const fs::path& model_dir, bool quiet) {
  const fit::TrainSpec spec = fit::TrainSpec::from_file(train_file);  // all checked before anything is written
  const fit::TrainReport r = fit::train_surrogate(spec, [&](const std::string& line) {
    if (!quiet) std::cout << line << std::endl;
  });
  rom::write_surrogate(model_dir, r.model);
  fit::write_fit_records(model_dir, r.free_runs);
  write_json_atomic(model_dir / "train_summary.json", r.summary);
  if (!quiet) std::cout << "rom train: wrote " << model_dir.string() << std::endl;
  return r.summary;
}

Json rom_calibrate(const fs::path& calibration_file, const fs::path& model_dir, bool quiet) {
  const fit::CalibrationSpec spec = fit::CalibrationSpec::from_file(calibration_file);
  const rom::SurrogateModel fitted = rom::read_surrogate(spec.model);
  const rom::SurrogateModel m = fit::calibrate(fitted, spec.targets, spec.source, spec.name, spec.speed_mps, spec.density_kg_per_m3);
  if (fs::weakly_canonical(spec.model) == fs::weakly_canonical(model_dir))
    throw InputError("--out " + model_dir.string() + ": the fitted model itself (expected another directory)");
  rom::write_surrogate(model_dir, m);
  if (fs::exists(spec.model / "fit")) fs::copy(spec.model / "fit", model_dir / "fit", fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  if (fs::exists(spec.model / "train_summary.json"))
    fs::copy_file(spec.model / "train_summary.json", model_dir / "train_summary.json", fs::copy_options::overwrite_existing);
  for (const auto& o : m.calibration->outputs) {
    if (!quiet)
      std::cout << "rom calibrate: " << o.name << ": mean " << format_value(o.mean_before) << " -> "
                << format_value(o.target_mean_N / o.span_m) << " N/m, noise sigma " << format_value(o.sigma_before)
                << " -> " << format_value(o.target_std_N / o.span_m) << " N/m (x" << format_value(o.noise_scale) << ")\n";
  }
  if (!quiet) std::cout << "rom calibrate: wrote " << model_dir.string() << std::endl;
  return rom::calibration_json(*m.calibration);
}

std::string rom_calibrate_help() { return fit::calibration_key_table().help_text(); }

std::string rom_info(const fs::path& model_dir) {
  const rom::SurrogateModel m = rom::read_surrogate(model_dir);
  std::ostringstream s;
  s << "surrogate " << model_dir.string() << ": " << m.description << "\n";
  if (m.form == rom::SurrogateForm::kDimensionless)
    s << "  dimensionless: sample time " << format_value(m.reduced_sample_time) << " D/U, D = " << format_value(m.reference_length_m)
      << " m; inputs over D (m) or U (m/s), outputs over q D\n  inputs:";
  else
    s << "  sample time " << format_value(m.sample_time_s) << " s\n  inputs:";
  for (const auto& in : m.inputs) s << " " << in.name << " (" << in.unit << ")";
  s << "\n";
  for (const auto& o : m.outputs) {
    const rom::ArxOrders& ord = o.model.orders();
    s << "  output " << o.name << " (" << o.unit << "): mean " << format_value(o.mean) << ", na " << ord.na << ", nb [";
    for (std::size_t j = 0; j < ord.nb.size(); ++j) s << (j ? ", " : "") << ord.nb[j];
    double pole = 0;
    for (const auto& p : o.model.poles()) pole = std::max(pole, std::abs(p));
    char line[200];
    std::snprintf(line, sizeof line, "], largest |pole| %.4f, noise AR(%d) sigma %.4g %s, fit %.1f %%, sigma ratio %.3f (%s)\n",
                  pole, int(o.noise.coefficients().size()), o.noise.sigma() * o.scale, o.unit.c_str(),
                  o.validation.fit_percent, o.validation.sigma_ratio, o.fit.termination.c_str());
    s << line;
  }
  if (m.calibration) {
    s << "  calibrated to " << m.calibration->source << " (from " << m.calibration->base_model << "):";
    for (const auto& o : m.calibration->outputs)
      s << " " << o.name << " " << format_value(o.target_mean_N) << " +- " << format_value(o.target_std_N) << " N on "
        << format_value(o.span_m) << " m;";
    s << "\n";
  }
  s << "  trained on:";
  for (const auto& r : m.training_runs) s << " " << r.name << " (" << r.samples << " samples, " << r.case_hash << ")";
  s << "\n";
  return s.str();
}

Json rom_check(const fs::path& model_dir, const fs::path& train_file, const fs::path& run_dir, double from_s) {
  const rom::SurrogateModel m = rom::read_surrogate(model_dir);
  fit::TrainSpec spec = fit::TrainSpec::from_file(train_file, /*check_runs=*/false);
  if (!std::isnan(from_s)) {
    spec.run_starts_s.clear();
    spec.start_s = from_s;
  }
  if ((m.form == rom::SurrogateForm::kDimensionless) != spec.dimensionless)
    throw InputError("train.form", spec.dimensionless ? "\"dimensionless\"" : "\"physical\"", "the model's form");
  const fit::HifiRun h = fit::load_hifi_run(run_dir, spec);
  const rom::SurrogateModel at = rom::at_speed(m, h.flow.speed_mps, h.flow.density_kg_per_m3);
  if (std::abs(h.sample_time_s - at.sample_time_s) > 1e-9 * at.sample_time_s)
    throw InputError(spec.dimensionless ? "train.reduced_sample_time" : "train.sample_time_s", format_value(h.sample_time_s) + " s at this run",
                     "the model's sample time, " + format_value(at.sample_time_s) + " s");
  fit::CheckSettings cs;
  cs.period_s = spec.period_s;
  cs.band_Hz = spec.band_Hz;
  for (std::size_t i = 1; i < spec.check_bands_Hz.size(); ++i) cs.bands.push_back({spec.check_bands_Hz[i - 1], spec.check_bands_Hz[i]});
  Json j = {{"run", run_dir.string()}, {"model", model_dir.string()}};
  if (spec.dimensionless) j["speed_mps"] = h.flow.speed_mps;
  for (std::size_t o = 0; o < at.outputs.size(); ++o)
    j["outputs"][at.outputs[o].name] = fit::check_json(fit::check_output(h.physical, at, int(o), cs));
  return j;
}

std::string rom_train_help() { return fit::train_key_table().help_text(); }

}  // namespace panto::app
