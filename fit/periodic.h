// The periodic part of a record driven by a periodic excitation (the multisine training runs,
// fit/excitation.h): what the deterministic part of the surrogate is fitted to and judged on.
//
// The record from t₀ (the start of a period) is cut into its P whole periods of length T. In
// each period p the harmonics n = 0..K of 1/T are fitted by linear least squares,
//   y(t) ≈ Re Σ_n c_{p,n} e^{2πi n (t − t₀)/T}   (c_{p,0} real: the period's mean),
// which for an integer number of samples per period is the DFT of the period, and stays exact
// when T is not a whole number of samples (the runs' sample times are chosen by the dynamics,
// not by the excitation). The periodic part is the average c_n = (1/P) Σ_p c_{p,n}: what is
// locked to the excitation survives it, the shedding and turbulence (not locked) shrink as
// 1/√P. The period-to-period scatter gives each line's standard error, that of the real and
// of the imaginary part of c_n (so se_n/|c_n| is the relative error of its magnitude and the
// error of its phase in rad),
//   se_n = √( Σ_p |c_{p,n} − c_n|² / (2 P (P − 1)) ),
// the noise floor at that line (Pintelon & Schoukens, "System Identification: A Frequency
// Domain Approach", 2nd ed. 2012, §2.4 and §6). K = ⌊f_band T⌋ band-limits the part: the
// harmonics above f_band (the shedding's band) are not part of it, so it is also the zero-
// phase low-pass that the measured and the modelled signal both pass through. When T is not a
// whole number of samples the harmonics are not exactly orthogonal over a period's samples,
// and a periodic component above the band leaks into the part by a few 1e-3 of its amplitude
// (what is not periodic, the shedding, is noise and is in se_n).
#pragma once

#include <complex>
#include <vector>

#include <Eigen/Dense>

namespace panto::fit {

struct PeriodicPart {
  double period_s = 0;              ///< T
  double start_s = 0;               ///< t₀ relative to the record's first sample (0: it)
  int periods = 0;                  ///< P
  Eigen::VectorXcd coefficients;    ///< c_n, n = 0..K
  Eigen::VectorXd standard_errors;  ///< se_n (of Re c_n and Im c_n; NaN for P = 1)

  int harmonics() const { return int(coefficients.size()) - 1; }
  /// The periodic part at time t (s, the record's clock: t = 0 at its first sample).
  double value(double t_s) const;
  /// The periodic part at the samples k Ts, k = 0..samples − 1.
  Eigen::VectorXd series(Eigen::Index samples, double sample_time_s) const;
};

/// The periodic part of y (samples at Ts, y(0) at t = 0) from t₀ = start_s over as many whole
/// periods as the record holds, harmonics up to band_Hz. Throws InputError naming `what` for
/// a period or band ≤ 0, a period shorter than 2 (2K + 1) samples, or no whole period left.
PeriodicPart periodic_part(const Eigen::VectorXd& y, double sample_time_s, double period_s, double start_s,
                           double band_Hz, const std::string& what = "periodic part");

/// The lines an input excites: the harmonics n ≥ 1 whose amplitude |c_n| is at least
/// `fraction` of the largest.
std::vector<int> excited_lines(const PeriodicPart& input, double fraction = 0.01);

}  // namespace panto::fit
