// `panto rom train | calibrate | info | check`: the surrogate's command line (fit/train_case.h,
// rom/surrogate_model.h). Library code so that tests call it in-process.
#pragma once

#include <filesystem>
#include <limits>
#include <string>

#include "core/json.h"

namespace panto::app {

/// Fits the model of a training file into `model_dir` (surrogate.json + .npy, train_summary.json,
/// and fit/: the free run on the validation or training runs and the residual PSD, the data of
/// `panto report MODEL`, fit/free_run.h); progress lines unless quiet. Returns the summary.
Json rom_train(const std::filesystem::path& train_file, const std::filesystem::path& model_dir, bool quiet);

/// What a model directory holds, as text: inputs, outputs, orders, poles, fit, noise, runs.
std::string rom_info(const std::filesystem::path& model_dir);

/// The model's free run against a hifi run's own motion (the columns the training file named):
/// fit %, σ ratio per output. `train_file` says which columns are the inputs and outputs;
/// the samples from `from_s` on (NaN: the training file's start for that run).
Json rom_check(const std::filesystem::path& model_dir, const std::filesystem::path& train_file,
               const std::filesystem::path& run_dir, double from_s = std::numeric_limits<double>::quiet_NaN());

/// Calibrates a fitted model's loads to another source (fit/calibration.h) into `model_dir`
/// (surrogate.json + .npy; the fitted model's fit/ records and train_summary.json copied beside
/// them, so that `panto report` still shows the fit). Returns the calibration record as JSON.
Json rom_calibrate(const std::filesystem::path& calibration_file, const std::filesystem::path& model_dir, bool quiet);

/// The calibration file's keys, for `panto rom calibrate --help`.
std::string rom_calibrate_help();

/// The training file's keys, for `panto rom train --help`.
std::string rom_train_help();

}  // namespace panto::app
