#include "app/rom_commands.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "core/config.h"
#include "core/error.h"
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

std::string rom_info(const fs::path& model_dir) {
  const rom::SurrogateModel m = rom::read_surrogate(model_dir);
  std::ostringstream s;
  s << "surrogate " << model_dir.string() << ": " << m.description << "\n";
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
  s << "  trained on:";
  for (const auto& r : m.training_runs) s << " " << r.name << " (" << r.samples << " samples, " << r.case_hash << ")";
  s << "\n";
  return s.str();
}

Json rom_check(const fs::path& model_dir, const fs::path& train_file, const fs::path& run_dir) {
  const rom::SurrogateModel m = rom::read_surrogate(model_dir);
  const fit::TrainSpec spec = fit::TrainSpec::from_file(train_file);
  if (std::abs(spec.sample_time_s - m.sample_time_s) > 1e-12 * m.sample_time_s)
    throw InputError("train.sample_time_s", format_value(spec.sample_time_s),
                     "the model's sample time, " + format_value(m.sample_time_s) + " s");
  std::vector<fit::Channel> in, out;
  for (const auto& c : spec.inputs) in.push_back({c.name, c.unit});
  for (const auto& c : spec.outputs) out.push_back({c.name, c.unit});
  fit::TrainingSet set(spec.sample_time_s, in, out);
  set.add_run(fit::load_hifi_run(run_dir, spec));
  fit::ChannelScaling sc;
  const Eigen::Index ni = Eigen::Index(m.inputs.size()), no = Eigen::Index(m.outputs.size());
  sc.input_offset.resize(ni);
  sc.input_scale.resize(ni);
  sc.output_mean.resize(no);
  sc.output_scale.resize(no);
  for (Eigen::Index j = 0; j < ni; ++j) {
    sc.input_offset(j) = m.inputs[std::size_t(j)].offset;
    sc.input_scale(j) = m.inputs[std::size_t(j)].scale;
  }
  for (Eigen::Index o = 0; o < no; ++o) {
    sc.output_mean(o) = m.outputs[std::size_t(o)].mean;
    sc.output_scale(o) = m.outputs[std::size_t(o)].scale;
  }
  const fit::TrainingSet ns = set.normalised(sc);
  Json j = {{"run", run_dir.string()}, {"model", model_dir.string()}};
  for (Eigen::Index o = 0; o < no; ++o) {
    const rom::OutputModel& om = m.outputs[std::size_t(o)];
    const rom::ValidationRecord v = fit::validate(ns, int(o), om.model, om.noise, fit::ValidationSettings{}, &sc);
    j["outputs"][om.name] = {{"fit_percent", v.fit_percent}, {"sigma_ratio", v.sigma_ratio}};
  }
  return j;
}

std::string rom_train_help() { return fit::train_key_table().help_text(); }

}  // namespace panto::app
