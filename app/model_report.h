// `panto report MODEL`: the report of a surrogate model directory (rom/surrogate_model.h),
// with the plots a system-identification user checks a fit by, drawn from the model file and
// from MODEL/fit/ (fit/free_run.h, which `panto rom train` writes):
//  - per output and run of MODEL/fit/: measured and simulated (free run, deterministic part)
//    output, and the residual, with the fit %;
//  - per output: the residual's Welch PSD with the AR noise model's one-sided PSD over it,
//    S(f) = 2 σ_w² Ts scale² / |1 − Σ φ_i e^{−i2πf i Ts}|² (rom/ar_noise.h, in the output's unit);
//  - per output: the poles of its ARX model and of its noise AR in the z-plane, unit circle;
//  - per input → output: gain (output unit per input unit) and phase of
//    G_j(e^{i2πfTs}) × scale / scale_in from 10⁻³ of the Nyquist frequency to it, on decades,
//    with the validation record's measured points (ValidationRecord::frequency) where present;
//  - per POD field: the cumulative energy fraction against the number of modes with the 90 and
//    99 % marks, and, where the entry has its raster, the mean and the first modes as images;
//  - tables: inputs, outputs, orders, coefficients with standard errors (model units), poles
//    (|z|, frequency, damping ratio of s = ln z / Ts), fit %, σ ratio, solver summary,
//    frequency checks and band energies, training runs with their case hashes.
// Without MODEL/fit/ (a model trained before it existed) the free-run plots are left out and
// the PSD shows the AR model alone; the page says so.
#pragma once

#include <filesystem>

namespace panto::app {

/// A surrogate model directory: one that holds surrogate.json.
bool is_model_directory(const std::filesystem::path& dir);

/// Writes MODEL/images/*.png (with images/index.json, their captions) and MODEL/report.html,
/// self-contained (every image a data URI). Returns the page's path. Throws what
/// rom::read_surrogate and fit::read_fit_records throw for a bad model or fit file.
std::filesystem::path write_model_report(const std::filesystem::path& model_dir);

}  // namespace panto::app
