// A surrogate model against one hifi run it has not seen, in the run's physical units: what
// `panto rom train` records for its held-back runs and `panto rom check` prints.
//
// The model (physical: rom::at_speed for a dimensionless one, at the run's speed) runs free on
// the run's inputs from the run's first samples; its noise is one seeded realisation.
//  - Deterministic part. With a periodic excitation (period_s > 0, the record starting on a
//    period), the measured and the modelled output are both reduced to their periodic part
//    below band_Hz (fit/periodic.h), the same zero-phase band limit for both; fit % compares
//    those, each less its own mean (the response to the motion; the means are judged with the
//    stochastic part), over the whole periods. At each line an input excites, the measured response
//    Ĝ = Y_n / U_n (with its standard error from the period-to-period scatter) is compared with
//    the model's G(e^{iωTs}). Without a period, fit % compares the whole record.
//  - Stochastic part. Mean, σ and the dominant frequency above band_Hz (the shedding) of the
//    measured output against the deterministic part plus the noise; Welch band energies where
//    ≥ 8 segments fit (fit/validation.h).
#pragma once

#include <cstdint>
#include <vector>

#include "core/json.h"
#include "fit/training_set.h"
#include "fit/validation.h"
#include "rom/surrogate_model.h"

namespace panto::fit {

struct CheckSettings {
  double period_s = 0;         ///< > 0: the excitation's period; the record starts on a period
  double band_Hz = 250;        ///< the periodic part's band, and the floor of the shedding search
  std::uint64_t noise_seed = 1;
  int segment_length = 256;    ///< Welch segment, samples
  std::vector<Band> bands;     ///< Hz
};

/// Output `output` of a physical model against a physical run sampled at the model's own
/// sample time (InputError naming `model.sample_time_s` otherwise, or for a run with other
/// channel counts).
rom::ValidationRecord check_output(const TrainingRun& run, const rom::SurrogateModel& model, int output,
                                   const CheckSettings& settings);

/// A check as train_summary.json and `panto rom check` report it: run, fit_basis,
/// fit_percent, mean/sigma/peak_Hz {measured, model}, lines [{input, frequency_Hz,
/// measured_gain, model_gain, gain_ratio, phase_error_deg, measured_relative_error}].
Json check_json(const rom::ValidationRecord& v);

/// The model's channel scaling (offsets, scales, means) as a ChannelScaling.
ChannelScaling model_scaling(const rom::SurrogateModel& model);

}  // namespace panto::fit
