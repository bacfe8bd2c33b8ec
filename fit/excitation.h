// Periodic excitation for the forced-motion training runs: multisines on chosen lines of a
// base frequency 1/T, so that the response can be averaged over whole periods against the
// shedding and the lines not excited show the noise floor (Pintelon & Schoukens, "System
// Identification: A Frequency Domain Approach", 2012, ch. 2–3).
//
//   y(t) = w(t − t₀) Σ_k A_k sin(2π n_k (t − t₀)/T + φ_k),  φ_k = −π k(k − 1)/K (Schroeder 1970,
//   a low crest factor for equal amplitudes), w a raised-cosine ramp over ramp_s from t₀
//   (0 before, 1 after), so that displacement and velocity start continuously.
// Past the ramp the signal is periodic with period T; the first period is the transient.
#pragma once

#include <string>
#include <vector>

#include "core/csv.h"

namespace panto::fit {

struct Multisine {
  double period_s = 0.1;           ///< T: the base frequency is 1/T
  std::vector<int> harmonics;      ///< n_k: the excited lines are n_k / T
  std::vector<double> amplitude;   ///< A_k (the signal's unit, e.g. m), one per line
  std::vector<double> phase_rad;   ///< φ_k, one per line
  double start_s = 0;              ///< t₀: zero before
  double ramp_s = 0;               ///< raised-cosine ramp from t₀ (0: a step)

  /// Equal amplitudes with Schroeder phases. Throws InputError naming `what` for a period or
  /// ramp ≤ 0 (ramp < 0), no lines, a non-positive or repeated harmonic, an amplitude ≤ 0.
  static Multisine schroeder(double period_s, std::vector<int> harmonics, double amplitude, double start_s,
                             double ramp_s, const std::string& what = "multisine");
  double value(double t_s) const;
  double rate(double t_s) const;  ///< dy/dt, exact (ramp included)
  /// The excited frequencies, Hz.
  std::vector<double> frequencies_Hz() const;
};

/// The motion table of a body (time_s, y_m, v_mps) every `step_s` from 0 to `end_s`: the sum
/// of `parts` (e.g. the pan-head heave plus the strip–support gap for the strip).
CsvTable motion_table(const std::vector<Multisine>& parts, double step_s, double end_s);

/// True when no line of `a` is a line of `b` (the inputs never share a line).
bool disjoint_lines(const Multisine& a, const Multisine& b);

}  // namespace panto::fit
