#include "fit/surrogate_fit.h"

#include "core/error.h"

namespace panto::fit {

rom::ArNoise fit_residual_noise(const TrainingSet& set, int output, const rom::ArxModel& model, int order) {
  const int n0 = model.orders().first_free_sample();
  std::vector<Eigen::VectorXd> segments;
  for (const auto& run : set.runs()) {
    if (run.samples() <= n0) continue;
    const Eigen::VectorXd sim = model.simulate(run.u, run.y.col(output));
    segments.push_back((run.y.col(output) - sim).tail(run.samples() - n0));
  }
  return rom::ArNoise::fit_burg(segments, order);
}

rom::SurrogateModel make_surrogate(const TrainingSet& physical, const ChannelScaling& scaling,
                                   const std::vector<OutputFit>& fits, const std::string& description) {
  PANTO_CHECK(fits.size() == physical.outputs().size(), "one fit per output");
  rom::SurrogateModel m;
  m.description = description;
  m.sample_time_s = physical.sample_time_s();
  for (std::size_t j = 0; j < physical.inputs().size(); ++j)
    m.inputs.push_back({physical.inputs()[j].name, physical.inputs()[j].unit, scaling.input_offset(Eigen::Index(j)),
                        scaling.input_scale(Eigen::Index(j))});
  for (std::size_t o = 0; o < fits.size(); ++o) {
    const OutputFit& f = fits[o];
    rom::OutputModel out;
    out.name = physical.outputs()[o].name;
    out.unit = physical.outputs()[o].unit;
    out.mean = scaling.output_mean(Eigen::Index(o));
    out.scale = scaling.output_scale(Eigen::Index(o));
    out.model = f.oe.model;
    out.with_constant = f.oe.with_constant;
    if (f.oe.sandwich_covariance.size()) {
      out.covariance = f.oe.sandwich_covariance;
      out.covariance_method = "window sandwich";
    } else if (f.oe.covariance_ok) {
      out.covariance = f.oe.covariance;
      out.covariance_method = "ceres (white residuals assumed)";
    }
    out.noise = f.noise;
    out.fit = f.oe.summary;
    out.validation = f.validation;
    m.outputs.push_back(std::move(out));
  }
  for (const auto& run : physical.runs()) m.training_runs.push_back({run.name, run.case_hash, long(run.samples())});
  m.check();
  return m;
}

}  // namespace panto::fit
