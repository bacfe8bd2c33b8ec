#include "pcs/catenary.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/units.h"

namespace panto::pcs {

double StiffnessFunction::at(double x) const {
  const double c = std::cos(2 * kPi * x / L_m);
  const double c1 = std::cos(2 * kPi * x / L1_m);
  const double ch = std::cos(kPi * x / L_m);
  return k0_N_per_m * (1 + k[0] * c + k[1] * c1 + k[2] * c * c + k[3] * ch * ch + k[4] * c1 * c1);
}

double StiffnessFunction::min_over_period(int samples) const {
  const double P = common_period_m({L_m, L1_m});
  double lo = at(0);
  for (int i = 1; i < samples; ++i) lo = std::min(lo, at(P * i / samples));
  return lo;
}

double StiffnessFunction::max_over_period(int samples) const {
  const double P = common_period_m({L_m, L1_m});
  double hi = at(0);
  for (int i = 1; i < samples; ++i) hi = std::max(hi, at(P * i / samples));
  return hi;
}

double StiffnessFunction::mean_over_period(int samples) const {
  const double P = common_period_m({L_m, L1_m});
  double s = 0;
  for (int i = 0; i < samples; ++i) s += at(P * i / samples);
  return s / samples;
}

double ContactWireShape::height_m(double x) const {
  double xs = std::fmod(x, span_m);
  if (xs < 0) xs += span_m;
  // Attachment points bracketing xs: supports at 0 and span, droppers between.
  const auto next = std::upper_bound(dropper_positions_m.begin(), dropper_positions_m.end(), xs);  // ascending
  const double a = next == dropper_positions_m.begin() ? 0.0 : *(next - 1);
  const double b = next == dropper_positions_m.end() ? span_m : *next;
  return linear_density_kg_per_m * kGravity_mps2 * (xs - a) * (xs - b) / (2 * tension_N);
}

double ContactWireShape::min_height_m() const {
  double lo = 0, a = 0;
  std::vector<double> pts = dropper_positions_m;
  pts.push_back(span_m);
  for (double b : pts) {
    lo = std::min(lo, height_m(0.5 * (a + b)));
    a = b;
  }
  return lo;
}

double ContactWireShape::mean_height_m(int samples) const {
  double s = 0;
  for (int i = 0; i < samples; ++i) s += height_m(span_m * (i + 0.5) / samples);
  return s / samples;
}

std::vector<double> ContactWireShape::uniform_droppers(double span_m, double spacing_m) {
  std::vector<double> d;
  const int n = int(std::floor(span_m / spacing_m + 1e-9));
  for (int i = 1; i < n; ++i) d.push_back(i * spacing_m);
  if (!d.empty() && span_m - d.back() < 1e-9) d.pop_back();
  return d;
}

CatenaryStepper::CatenaryStepper(const StiffnessFunction& k, const ContactWireShape& w,
                                 double x0_m, double dx_m)
    : k_(k), w_(w), x0_(x0_m), dx_(dx_m) {
  const double rate[3] = {2 * kPi / k.L_m, 2 * kPi / k.L1_m, kPi / k.L_m};
  for (int i = 0; i < 3; ++i) {
    dc_[i] = std::cos(rate[i] * dx_m);
    ds_[i] = std::sin(rate[i] * dx_m);
  }
  sync();
}

void CatenaryStepper::sync() {
  const double x = position_m();
  const double rate[3] = {2 * kPi / k_.L_m, 2 * kPi / k_.L1_m, kPi / k_.L_m};
  for (int i = 0; i < 3; ++i) {
    c_[i] = std::cos(rate[i] * x);
    s_[i] = std::sin(rate[i] * x);
  }
  xs_ = std::fmod(x, w_.span_m);
  if (xs_ < 0) xs_ += w_.span_m;
  locate_bay();
  k_now_ = k_.at(x);
  y_now_ = w_.height_m(x);
}

void CatenaryStepper::locate_bay() {
  const auto& d = w_.dropper_positions_m;
  bay_ = std::size_t(std::upper_bound(d.begin(), d.end(), xs_) - d.begin());
  bay_a_ = bay_ == 0 ? 0.0 : d[bay_ - 1];
  bay_b_ = bay_ < d.size() ? d[bay_] : w_.span_m;
}

void CatenaryStepper::advance() {
  ++n_;
  if (n_ % kResyncSteps == 0) {
    sync();
    return;
  }
  for (int i = 0; i < 3; ++i) {
    const double c = c_[i] * dc_[i] - s_[i] * ds_[i];
    s_[i] = s_[i] * dc_[i] + c_[i] * ds_[i];
    c_[i] = c;
  }
  const auto& k = k_.k;
  k_now_ = k_.k0_N_per_m * (1 + k[0] * c_[0] + k[1] * c_[1] + k[2] * c_[0] * c_[0] +
                            k[3] * c_[2] * c_[2] + k[4] * c_[1] * c_[1]);
  xs_ += dx_;
  if (xs_ >= bay_b_) {
    if (xs_ >= w_.span_m) xs_ -= w_.span_m;
    locate_bay();
  }
  y_now_ = w_.linear_density_kg_per_m * kGravity_mps2 * (xs_ - bay_a_) * (xs_ - bay_b_) /
           (2 * w_.tension_N);
}

CatenaryStepper::State CatenaryStepper::state() const {
  State s;
  s.n = n_;
  for (int i = 0; i < 3; ++i) {
    s.c[i] = c_[i];
    s.s[i] = s_[i];
  }
  s.xs_m = xs_;
  s.bay_a_m = bay_a_;
  s.bay_b_m = bay_b_;
  s.bay = bay_;
  s.stiffness_N_per_m = k_now_;
  s.wire_height_m = y_now_;
  return s;
}

void CatenaryStepper::restore(const State& s) {
  n_ = s.n;
  for (int i = 0; i < 3; ++i) {
    c_[i] = s.c[i];
    s_[i] = s.s[i];
  }
  xs_ = s.xs_m;
  bay_a_ = s.bay_a_m;
  bay_b_ = s.bay_b_m;
  bay_ = s.bay;
  k_now_ = s.stiffness_N_per_m;
  y_now_ = s.wire_height_m;
}

double common_period_m(const std::vector<double>& lengths_m, double limit_m) {
  long long lcm = 1;
  for (double L : lengths_m) {
    const long long mm = std::llround(L * 1000);
    if (mm <= 0 || std::abs(L * 1000 - double(mm)) > 1e-6 * L * 1000) return limit_m;
    lcm = std::lcm(lcm, mm);
    if (double(lcm) / 1000 > limit_m) return limit_m;
  }
  return double(lcm) / 1000;
}

}  // namespace panto::pcs
