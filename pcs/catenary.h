// The catenary as the paper models it (§3.2): a massless support whose stiffness varies with
// the position of the pantograph along the line (Eq. 8, fitted by Guo et al. 2005 to a
// finite-element catenary), and the static sag of the contact wire between droppers (Eq. 7).
// Valid for the contact-force statistics of one pantograph at speeds well below the wave
// speed of the wire; it leaves out wave propagation, reflections and multiple pantographs.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace panto::pcs {

/// Eq. 8: k(x) = k0 [1 + k1 cos(2πx/L) + k2 cos(2πx/L1) + k3 cos²(2πx/L)
///                 + k4 cos²(πx/L) + k5 cos²(2πx/L1)],  x = v t + x0.
struct StiffnessFunction {
  double k0_N_per_m = 82300;                                  ///< paper Eq. 8
  std::array<double, 5> k = {0.467, 0.083, 0.260, -0.280, -0.336};  ///< k1…k5, paper Eq. 8
  double L_m = 50;                                            ///< span length in Eq. 8
  double L1_m = 8;                                            ///< dropper spacing in Eq. 8

  double at(double x_m) const;
  double min_over_period(int samples = 20000) const;
  double max_over_period(int samples = 20000) const;
  double mean_over_period(int samples = 20000) const;
};

/// Eq. 7: the contact wire hangs in parabolas between its attachment points (supports at 0
/// and L_s, droppers between), y_c = ρ g (x − a)(x − b) / (2 T) for a < x < b; y = 0 at the
/// attachment points, negative (below) between them. Repeats every span.
struct ContactWireShape {
  double span_m = 54;
  std::vector<double> dropper_positions_m;  ///< within one span, ascending, in (0, span)
  double linear_density_kg_per_m = 1.33;
  double tension_N = 20000;

  double height_m(double x_m) const;
  /// Deepest sag over one span (a negative number).
  double min_height_m() const;
  double mean_height_m(int samples = 20000) const;
  /// Droppers evenly spaced at `spacing_m` from the support (span/spacing intervals).
  static std::vector<double> uniform_droppers(double span_m, double spacing_m);
};

/// k(x) and y_c(x) at x0, x0 + dx, x0 + 2 dx, … for a pantograph moving at constant speed,
/// without a cosine or fmod per step: the three cosines of Eq. 8 advance as unit phasors
/// (one complex multiplication each), resynchronised with the exact values every
/// `kResyncSteps` steps so that round-off cannot accumulate; the bay of Eq. 7 is tracked.
class CatenaryStepper {
 public:
  CatenaryStepper(const StiffnessFunction& k, const ContactWireShape& w, double x0_m, double dx_m);
  /// Moves to the next position.
  void advance();
  /// Back to x0.
  void reset() {
    n_ = 0;
    sync();
  }
  double stiffness_N_per_m() const { return k_now_; }
  double wire_height_m() const { return y_now_; }
  double position_m() const { return x0_ + double(n_) * dx_; }
  static constexpr long kResyncSteps = 1024;

  /// Everything `advance` changes. The phasors carry their round-off since the last resync,
  /// so a stepper continues bit-identically only from this whole state, not from n alone.
  struct State {
    long n = 0;
    double c[3] = {}, s[3] = {};
    double xs_m = 0, bay_a_m = 0, bay_b_m = 0;
    std::size_t bay = 0;
    double stiffness_N_per_m = 0, wire_height_m = 0;
  };
  State state() const;
  /// Back to a state of a stepper built with the same functions, x0 and dx.
  void restore(const State& s);

 private:
  void sync();
  void locate_bay();
  const StiffnessFunction& k_;
  const ContactWireShape& w_;
  double x0_, dx_;
  long n_ = 0;
  // phasors e^{iθ} of θ = 2πx/L, 2πx/L1, πx/L, and their per-step rotations
  double c_[3], s_[3], dc_[3], ds_[3];
  double xs_ = 0, bay_a_ = 0, bay_b_ = 0;  // position within the span and its bay
  std::size_t bay_ = 0;
  double k_now_ = 0, y_now_ = 0;
};

/// Smallest length over which all the given periodic lengths repeat, found on a 1 mm lattice;
/// returns `limit_m` if they do not repeat below it.
double common_period_m(const std::vector<double>& lengths_m, double limit_m = 1e5);

}  // namespace panto::pcs
