// From fits to the model file: the AR residual of a fitted output model, and the
// rom::SurrogateModel that holds the fits of every output with the scaling of the training
// set, its runs, and each output's covariance, solver summary and validation record.
//
// The residual is the free-run (simulation) residual y − ŷ of each training run after its
// first lags, so the noise model carries what the deterministic part leaves — the shedding
// peak and the turbulence — and not the one-step prediction error an equation-error fit sees.
#pragma once

#include <string>
#include <vector>

#include "fit/arx_oe.h"
#include "fit/training_set.h"
#include "rom/ar_noise.h"
#include "rom/surrogate_model.h"

namespace panto::fit {

/// Burg AR(order) fit to the simulation residuals of `model` on every run of `set` (one
/// segment per run).
rom::ArNoise fit_residual_noise(const TrainingSet& set, int output, const rom::ArxModel& model, int order);

/// One output's fit as the model file keeps it. The covariance is the sandwich one when the
/// fit computed it, else Ceres' (covariance_method says which).
struct OutputFit {
  OeResult oe;
  rom::ArNoise noise;
  rom::ValidationRecord validation;
};

/// The model of a set (the physical one, before normalisation: its runs are recorded with
/// their case hashes) fitted on `scaling`-normalised data, one OutputFit per output.
rom::SurrogateModel make_surrogate(const TrainingSet& physical, const ChannelScaling& scaling,
                                   const std::vector<OutputFit>& fits, const std::string& description);

}  // namespace panto::fit
