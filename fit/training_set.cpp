#include "fit/training_set.h"

#include <algorithm>
#include <cmath>

#include "core/config.h"
#include "core/error.h"
#include "core/signal.h"

namespace panto::fit {

TrainingSet::TrainingSet(double Ts, std::vector<Channel> inputs, std::vector<Channel> outputs)
    : Ts_(Ts), inputs_(std::move(inputs)), outputs_(std::move(outputs)) {
  if (!(Ts_ > 0)) throw InputError("training.sample_time_s", format_value(Ts_), "must be > 0");
  if (outputs_.empty()) throw InputError("training.outputs", "[]", "expected at least one output");
}

void TrainingSet::add_run(TrainingRun run) {
  const std::string f = "training.runs['" + run.name + "']";
  if (run.u.cols() != Eigen::Index(inputs_.size()))
    throw InputError(f + ".inputs", std::to_string(run.u.cols()) + " columns",
                     "expected " + std::to_string(inputs_.size()));
  if (run.y.cols() != Eigen::Index(outputs_.size()))
    throw InputError(f + ".outputs", std::to_string(run.y.cols()) + " columns",
                     "expected " + std::to_string(outputs_.size()));
  if (run.u.rows() != run.y.rows())
    throw InputError(f + ".outputs", std::to_string(run.y.rows()) + " samples",
                     "expected as many as the inputs (" + std::to_string(run.u.rows()) + ")");
  if (run.y.rows() < 2) throw InputError(f, std::to_string(run.y.rows()) + " samples", "expected at least 2");
  if (!run.u.allFinite() || !run.y.allFinite()) throw InputError(f, "a non-finite value", "expected finite samples");
  for (const auto& r : runs_)
    if (r.name == run.name) throw InputError(f, "a second run of that name", "expected unique run names");
  runs_.push_back(std::move(run));
}

Eigen::Index TrainingSet::samples() const {
  Eigen::Index n = 0;
  for (const auto& r : runs_) n += r.samples();
  return n;
}

std::vector<Eigen::VectorXd> TrainingSet::output_segments(int output) const {
  std::vector<Eigen::VectorXd> s;
  for (const auto& r : runs_) s.push_back(r.y.col(output));
  return s;
}

ChannelScaling TrainingSet::scaling() const {
  PANTO_CHECK(!runs_.empty(), "scaling of an empty set");
  const Eigen::Index nu = Eigen::Index(inputs_.size()), ny = Eigen::Index(outputs_.size());
  Eigen::VectorXd su = Eigen::VectorXd::Zero(nu), sy = Eigen::VectorXd::Zero(ny);
  for (const auto& r : runs_) {
    su += r.u.colwise().sum().transpose();
    sy += r.y.colwise().sum().transpose();
  }
  const double n = double(samples());
  ChannelScaling s{su / n, Eigen::VectorXd::Zero(nu), sy / n, Eigen::VectorXd::Zero(ny)};
  for (const auto& r : runs_) {
    s.input_scale += (r.u.rowwise() - s.input_offset.transpose()).colwise().squaredNorm().transpose();
    s.output_scale += (r.y.rowwise() - s.output_mean.transpose()).colwise().squaredNorm().transpose();
  }
  auto finish = [n](Eigen::VectorXd& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = v(i) > 0 ? std::sqrt(v(i) / n) : 1.0;
  };
  finish(s.input_scale);
  finish(s.output_scale);
  return s;
}

TrainingSet TrainingSet::normalised(const ChannelScaling& s) const {
  TrainingSet out(Ts_, inputs_, outputs_);
  for (const auto& r : runs_) {
    TrainingRun n = r;
    n.u = ((r.u.rowwise() - s.input_offset.transpose()).array().rowwise() / s.input_scale.transpose().array()).matrix();
    n.y = ((r.y.rowwise() - s.output_mean.transpose()).array().rowwise() / s.output_scale.transpose().array()).matrix();
    out.runs_.push_back(std::move(n));
  }
  return out;
}

TrainingSet TrainingSet::subset(const std::vector<std::string>& names) const {
  TrainingSet out(Ts_, inputs_, outputs_);
  for (const auto& name : names) {
    bool found = false;
    for (const auto& r : runs_)
      if (r.name == name) {
        out.runs_.push_back(r);
        found = true;
      }
    if (!found) throw InputError("training.runs", "'" + name + "'", "not a run of this set");
  }
  return out;
}

TrainingRun decimate(const TrainingRun& raw, double dt, double Ts, double fraction) {
  const std::string f = "training.runs['" + raw.name + "']";
  if (!(dt > 0)) throw InputError(f + ".raw_step_s", format_value(dt), "must be > 0");
  const double ratio = Ts / dt;
  const long M = std::lround(ratio);
  if (M < 1 || std::abs(ratio - double(M)) > 1e-9 * ratio)
    throw InputError(f + ".sample_time_s", format_value(Ts),
                     "expected a whole multiple of the run's step " + format_value(dt) + " s");
  if (!(fraction > 0 && fraction < 1))
    throw InputError("training.cutoff_fraction_of_nyquist", format_value(fraction), "expected a value in (0, 1)");
  const Eigen::Index n_out = (raw.samples() + M - 1) / M;
  TrainingRun out{raw.name, raw.case_hash, Eigen::MatrixXd(n_out, raw.u.cols()), Eigen::MatrixXd(n_out, raw.y.cols())};
  out.start_time_s = raw.start_time_s;
  const double fs = 1.0 / dt, fc = fraction * 0.5 / Ts;
  auto column = [&](const Eigen::MatrixXd& in, Eigen::MatrixXd& to) {
    for (Eigen::Index c = 0; c < in.cols(); ++c) {
      std::vector<double> x(in.col(c).data(), in.col(c).data() + in.rows());
      if (M > 1) x = lowpass_zero_phase(x, fs, fc);
      for (Eigen::Index k = 0; k < n_out; ++k) to(k, c) = x[std::size_t(k * M)];
    }
  };
  column(raw.u, out.u);
  column(raw.y, out.y);
  return out;
}

namespace {

// Keys' cubic convolution kernel (a = −1/2): exact for quadratics, C¹.
double keys(double x) {
  x = std::abs(x);
  if (x < 1) return (1.5 * x - 2.5) * x * x + 1;
  if (x < 2) return ((-0.5 * x + 2.5) * x - 4) * x + 2;
  return 0;
}

}  // namespace

TrainingRun resample(const TrainingRun& raw, double dt, double Ts, double fraction) {
  const std::string f = "training.runs['" + raw.name + "']";
  if (!(dt > 0)) throw InputError(f + ".raw_step_s", format_value(dt), "must be > 0");
  const double ratio = Ts / dt;
  if (std::abs(ratio - std::round(ratio)) <= 1e-9 * ratio && std::lround(ratio) >= 1) return decimate(raw, dt, Ts, fraction);
  if (!(ratio > 1))
    throw InputError(f + ".sample_time_s", format_value(Ts), "expected at least the run's step " + format_value(dt) + " s");
  if (!(fraction > 0 && fraction < 1))
    throw InputError("training.cutoff_fraction_of_nyquist", format_value(fraction), "expected a value in (0, 1)");
  const Eigen::Index n_in = raw.samples();
  const Eigen::Index n_out = Eigen::Index(std::floor(double(n_in - 1) / ratio + 1e-9)) + 1;
  TrainingRun out{raw.name, raw.case_hash, Eigen::MatrixXd(n_out, raw.u.cols()), Eigen::MatrixXd(n_out, raw.y.cols())};
  out.start_time_s = raw.start_time_s;
  const double fs = 1.0 / dt, fc = fraction * 0.5 / Ts;
  auto column = [&](const Eigen::MatrixXd& in, Eigen::MatrixXd& to) {
    for (Eigen::Index c = 0; c < in.cols(); ++c) {
      const std::vector<double> x = lowpass_zero_phase(std::vector<double>(in.col(c).data(), in.col(c).data() + n_in), fs, fc);
      for (Eigen::Index k = 0; k < n_out; ++k) {
        const double s = double(k) * ratio;  // position on the raw grid
        const Eigen::Index i = Eigen::Index(std::floor(s));
        double v = 0;
        for (Eigen::Index m = i - 1; m <= i + 2; ++m) {
          const Eigen::Index mm = std::clamp<Eigen::Index>(m, 0, n_in - 1);  // ends: the edge sample repeated
          v += x[std::size_t(mm)] * keys(s - double(m));
        }
        to(k, c) = v;
      }
    }
  };
  column(raw.u, out.u);
  column(raw.y, out.y);
  return out;
}

}  // namespace panto::fit
