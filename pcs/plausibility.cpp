#include "pcs/plausibility.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/config.h"

namespace panto::pcs {

namespace {

std::string num(double v, int digits = 3) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string mass_label(const PcsCase& c, std::size_t i) {
  return c.pantograph.names[i] + " (pantograph.masses_kg[" + std::to_string(i) + "])";
}

}  // namespace

double dropper_passing_Hz(const PcsCase& c) {
  const double spacing_m = c.wire.span_m / double(c.wire.dropper_positions_m.size() + 1);
  return c.speed_mps() / spacing_m;
}

double span_passing_Hz(const PcsCase& c) { return c.speed_mps() / c.wire.span_m; }

double output_frequency_Hz(const PcsCase& c) { return std::max(c.lowpass_Hz, dropper_passing_Hz(c)); }

int derived_output_stride(const PcsCase& c) {
  const double step_s = c.time_step_s * c.substeps;
  const double n = 1.0 / (step_s * kOutputSamplesPerPeriod * output_frequency_Hz(c));
  return std::max(1, int(std::floor(n * (1 + 1e-9))));
}

std::vector<Warning> case_warnings(const PcsCase& c) {
  std::vector<Warning> w;
  const LumpedPantograph& p = c.pantograph;
  const std::string ranges = " (the range of real pantographs' lumped models, docs/catenary.md)";
  for (std::size_t i = 0; i < p.mass_kg.size(); ++i) {
    const double m = p.mass_kg[i];
    if (m < kPlausibleMassMin_kg || m > kPlausibleMassMax_kg)
      w.push_back({"pantograph_mass", "mass " + mass_label(c, i) + " = " + format_value(m) + " kg is outside " +
                                          format_value(kPlausibleMassMin_kg) + "-" + format_value(kPlausibleMassMax_kg) + " kg" + ranges});
  }
  for (std::size_t i = 0; i < p.stiffness_N_per_m.size(); ++i) {
    const double k = p.stiffness_N_per_m[i];
    const double lo = i == 0 ? 0 : kPlausibleStiffnessMin_N_per_m;
    const double hi = i == 0 ? kPlausibleRoofStiffnessMax_N_per_m : kPlausibleStiffnessMax_N_per_m;
    if (k < lo || k > hi)
      w.push_back({"pantograph_stiffness",
                   "spring under " + p.names[i] + " (pantograph.stiffness_N_per_m[" + std::to_string(i) + "]) = " + format_value(k) +
                       " N/m is outside " + format_value(lo) + "-" + format_value(hi) + " N/m" + (i == 0 ? " for the spring to the roof" : "") +
                       ranges});
  }
  for (std::size_t i = 0; i < p.damping_Ns_per_m.size(); ++i) {
    const double d = p.damping_Ns_per_m[i];
    if (d > kPlausibleDampingMax_Ns_per_m)
      w.push_back({"pantograph_damping", "damper under " + p.names[i] + " (pantograph.damping_Ns_per_m[" +
                                             std::to_string(i) + "]) = " + format_value(d) + " N s/m is above " +
                                             format_value(kPlausibleDampingMax_Ns_per_m) + " N s/m" + ranges});
  }
  if (c.uplift_mode == UpliftMode::kGiven && (c.uplift_N < kPlausibleUpliftMin_N || c.uplift_N > kPlausibleUpliftMax_N))
    w.push_back({"static_uplift", "pantograph.uplift_N = " + format_value(c.uplift_N) + " N is outside " +
                                      format_value(kPlausibleUpliftMin_N) + "-" + format_value(kPlausibleUpliftMax_N) +
                                      " N, the static uplift of a working pantograph (uplift = \"target\" finds the "
                                      "one that meets the mean-force target)"});

  const double spans = c.evaluation_m / c.wire.span_m;
  if (std::abs(spans - std::round(spans)) > 1e-6 * std::max(1.0, spans))
    w.push_back({"evaluation_window", "the evaluation window is " + num(spans) + " spans (" + num(c.evaluation_m) +
                                          " m): EN 50317/50318 statistics are taken over whole spans; set run.evaluation "
                                          "in whole spans (run.window_unit = \"span\") or whole periods"});

  // What the step must resolve: the filter's band, the dropper passing, the pantograph's highest
  // mode pressed on the stiffest point of the wire.
  const double f_drop = dropper_passing_Hz(c);
  const double f_top = p.modes(c.stiffness.max_over_period()).frequency_Hz.back();
  struct Need {
    double f_Hz;
    std::string what;
  };
  const Need needs[] = {{c.lowpass_Hz, "the " + num(c.lowpass_Hz) + " Hz low-pass (statistics.lowpass_Hz)"},
                        {f_drop, "the dropper passing, " + num(f_drop) + " Hz"},
                        {f_top, "the pantograph's highest mode on the wire, " + num(f_top) + " Hz"}};
  const Need* worst = &needs[0];
  for (const Need& n : needs)
    if (n.f_Hz > worst->f_Hz) worst = &n;
  const double dt_max = 1.0 / (kStepsPerPeriod * worst->f_Hz);
  if (c.time_step_s > dt_max * (1 + 1e-9))
    w.push_back({"time_step", "run.time_step_s = " + format_value(c.time_step_s) + " s gives " + num(1 / (c.time_step_s * worst->f_Hz), 2) +
                                  " steps per period of " + worst->what + "; use at most " + num(dt_max, 2) + " s (" +
                                  num(kStepsPerPeriod, 2) + " steps per period)"});
  const double f_out = output_frequency_Hz(c);
  const double out_step = c.time_step_s * c.substeps * c.output_stride;
  if (out_step * kMinOutputSamplesPerPeriod * f_out > 1 + 1e-9)
    w.push_back({"output_sampling", "timeseries/pcs.csv is sampled every " + num(out_step) + " s, " +
                                        num(1 / (out_step * f_out), 2) + " samples per period of " +
                                        (f_out == c.lowpass_Hz ? "the " + num(f_out) + " Hz low-pass"
                                                               : "the dropper passing (" + num(f_out) + " Hz)") +
                                        ": its curves and spectra cannot show it; use a sample step of at most " +
                                        num(1 / (kMinOutputSamplesPerPeriod * f_out), 2) +
                                        " s (run.time_step_s x run.substeps x run.output_stride" +
                                        (c.output_stride > 1 ? "; leave output_stride out for " +
                                                                   num(kOutputSamplesPerPeriod, 2) + " samples per period)"
                                                             : ")")});
  return w;
}

std::vector<Warning> result_warnings(const PcsCase& c, const ContactStatistics& s) {
  std::vector<Warning> w;
  if (s.raw.loss_of_contact_percent > kWarnLossOfContactPercent)
    w.push_back({"loss_of_contact", "the strip is off the wire " + num(s.raw.loss_of_contact_percent) +
                                        " % of the evaluation window (raw force; longest " + num(s.raw.longest_loss_ms) +
                                        " ms), above " + num(kWarnLossOfContactPercent) +
                                        " %: the current collection has failed; check the catenary stiffness "
                                        "(docs/catenary.md), the uplift and the pantograph"});
  if (c.uplift_mode == UpliftMode::kTarget && (s.uplift_N < kPlausibleUpliftMin_N || s.uplift_N > kPlausibleUpliftMax_N))
    w.push_back({"static_uplift", "the static uplift that meets the mean-force target " + num(c.target_mean_force_N) +
                                      " N is " + num(s.uplift_N) + " N, outside " + format_value(kPlausibleUpliftMin_N) + "-" +
                                      format_value(kPlausibleUpliftMax_N) + " N, the static uplift of a working pantograph"});
  return w;
}

}  // namespace panto::pcs
