// Training and validation data for the surrogate: aligned input and output series at the
// model's sample time Ts, one segment per run (a hifi run, a forced-motion table), so that
// no lag of a fit, a simulation or a residual model ever reaches across a run boundary.
//
// A run recorded at the flow's step (8 µs for the pan-head section) is brought to Ts by
// `decimate`: an anti-alias low-pass (core/signal.h's zero-phase 4th-order Butterworth, run
// forward and backward, |H|² = 1/(1 + (f/fc)^8)), then every M-th sample, M = Ts/Δt an
// integer. With the default cut-off at half the new Nyquist frequency, content at the new
// Nyquist is attenuated by 48 dB before it can alias; a zero-phase filter shifts no input
// against an output, which would otherwise show up as a spurious delay in the fit.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace panto::fit {

struct Channel {
  std::string name;
  std::string unit;
};

struct TrainingRun {
  std::string name;
  std::string case_hash;  ///< of the case that produced it (recorded in the model file)
  Eigen::MatrixXd u;      ///< samples × inputs
  Eigen::MatrixXd y;      ///< samples × outputs
  double start_time_s = 0;  ///< the run's own time at sample 0 (for plots; no fit uses it)
  Eigen::Index samples() const { return u.rows(); }
};

/// Normalisation of a set: u_model = (u − input_offset)/input_scale, y_model = (y −
/// output_mean)/output_scale; from a set, the offsets and means are its means over all runs
/// and the scales its standard deviations (1 where a channel is constant).
struct ChannelScaling {
  Eigen::VectorXd input_offset, input_scale, output_mean, output_scale;
};

class TrainingSet {
 public:
  TrainingSet(double sample_time_s, std::vector<Channel> inputs, std::vector<Channel> outputs);

  /// Throws InputError naming the run for another number of columns, inputs and outputs of
  /// different lengths, fewer than 2 samples or a non-finite value.
  void add_run(TrainingRun run);

  double sample_time_s() const { return Ts_; }
  const std::vector<Channel>& inputs() const { return inputs_; }
  const std::vector<Channel>& outputs() const { return outputs_; }
  const std::vector<TrainingRun>& runs() const { return runs_; }
  Eigen::Index samples() const;
  /// Output `output` of every run, one segment per run.
  std::vector<Eigen::VectorXd> output_segments(int output) const;

  ChannelScaling scaling() const;
  /// The set in model units (channel names and units kept).
  TrainingSet normalised(const ChannelScaling& s) const;
  /// The runs whose names are listed (InputError for a name not in the set).
  TrainingSet subset(const std::vector<std::string>& names) const;

 private:
  double Ts_;
  std::vector<Channel> inputs_, outputs_;
  std::vector<TrainingRun> runs_;
};

inline constexpr double kDefaultCutoffFractionOfNyquist = 0.5;

/// A run sampled at `raw_step_s` brought to `sample_time_s` (an integer multiple, within 1e-9
/// relative; InputError otherwise): every column low-passed at
/// cutoff_fraction × 1/(2 sample_time_s), then every M-th sample from the first.
TrainingRun decimate(const TrainingRun& raw, double raw_step_s, double sample_time_s,
                     double cutoff_fraction_of_nyquist = kDefaultCutoffFractionOfNyquist);

/// A run sampled at `raw_step_s` brought to any sample time: decimate() when it is a whole
/// multiple of the step; otherwise (a slower Ts, e.g. the same reduced sample time at another
/// speed) every column low-passed as decimate() does, then read at k·Ts by cubic (Keys, a = −½)
/// interpolation, whose gain error at f is O((2π f raw_step)⁴): below 0.5 % up to a fifth of
/// the raw sample rate. A Ts shorter than the step is an InputError (no upsampling).
TrainingRun resample(const TrainingRun& raw, double raw_step_s, double sample_time_s,
                     double cutoff_fraction_of_nyquist = kDefaultCutoffFractionOfNyquist);

}  // namespace panto::fit
