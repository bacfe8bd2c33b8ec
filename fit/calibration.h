// Calibration of a fitted surrogate's loads to another source (`panto rom calibrate FILE --out
// MODEL`): a 2D section's shedding is spanwise-coherent and its sectional lifts, times a body's
// span, overstate a 3D pantograph's loads by an order of magnitude. The calibration keeps the
// dynamics identified from the hifi runs (the response G to the motion and the noise's
// spectrum) and sets, per output, the mean and the σ of the load on the body's span to those
// of the source — the body held fixed, as a CFD-only run has it:
//   mean' = mean_N / span − scale · c        (c: G's constant, when the model has one)
//   innovation σ' = noise_scale · innovation σ,  noise_scale = (std_N / span) / (scale σ_e)
// so that at input 0 the output's mean is mean_N / span and its σ is std_N / span. The model
// file records the source, the targets and the factors (rom::CalibrationRecord).
//
// The calibration file's keys (calibration_key_table(), listed by `panto rom calibrate --help`):
//   [calibration] model (the fitted model directory, relative to the file), source (where the
//                 targets come from), name (the new model's description), speed_kmh and
//                 density_kg_per_m3 (a dimensionless model: the flow the targets hold for; the
//                 calibrated model is the physical one of that speed, rom::at_speed)
//   [[output]]    name (a model output), span_m, mean_N, std_N
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/case_keys.h"
#include "rom/surrogate_model.h"

namespace panto::fit {

struct CalibrationTarget {
  std::string output;   ///< the model output's name
  double span_m = 0;    ///< > 0
  double mean_N = 0;
  double std_N = 0;     ///< ≥ 0
};

struct CalibrationSpec {
  std::filesystem::path model;  ///< the fitted model directory
  std::string source;
  std::string name;             ///< the calibrated model's description ("" keeps the fitted one's)
  double speed_mps = 0;         ///< > 0: the flow speed of a dimensionless model's targets
  double density_kg_per_m3 = 1.225;
  std::vector<CalibrationTarget> targets;

  /// Reads and checks a calibration file; InputError naming the key for anything wrong.
  static CalibrationSpec from_file(const std::filesystem::path& file);
};

const KeyTable& calibration_key_table();

/// The calibrated model of `fitted`. A dimensionless model needs the flow its targets hold for
/// (speed_mps > 0, density): it is calibrated as the physical model of that speed, since its
/// loads scale with the speed it runs at. InputError for an output the model does not have,
/// one named twice, an output whose noise has σ = 0 with std_N > 0, a dimensionless model
/// without a speed or a physical one with a speed.
rom::SurrogateModel calibrate(const rom::SurrogateModel& fitted, const std::vector<CalibrationTarget>& targets,
                              const std::string& source, const std::string& name = "", double speed_mps = 0,
                              double density_kg_per_m3 = 1.225);

}  // namespace panto::fit
