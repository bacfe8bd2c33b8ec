// Plausibility of a pantograph–catenary case and of its result: the checks a pantograph
// engineer makes before trusting a run. A case that passes validation may still be no real
// pantograph (a 15 000 kg frame), run too coarsely for the 0–20 Hz evaluation (Δt = 10 ms), or
// give a result no line would accept (most of the window out of contact). These are warnings,
// not errors: the run goes on, and each warning goes to the log, the terminal and
// summary.json `warnings[]` as "<code>: <sentence>", the code stable (docs/summary_keys.md).
// The ranges and their sources: docs/catenary.md, "What the warnings check".
#pragma once

#include <string>
#include <vector>

#include "pcs/contact_summary.h"
#include "pcs/pcs_case.h"

namespace panto::pcs {

struct Warning {
  std::string code;     ///< stable: loss_of_contact, static_uplift, pantograph_mass, ...
  std::string message;  ///< one sentence with the value, the range and what to do
  std::string text() const { return code + ": " + message; }
};

// The lumped masses, springs and dampers of the three published models this project carries
// (paper Table 1; Pombo & Ambrósio 2012 via paper §4.2.3.1; EN 50318:2002) span
// m 1.55–15 kg, K (i ≥ 1) 4 200–60 000 N/m, K_0 (roof) 1–130 N/m, c 0–300 N s/m; the
// plausible ranges below are these widened by about a factor of 3 each way.
constexpr double kPlausibleMassMin_kg = 0.5;
constexpr double kPlausibleMassMax_kg = 50;
constexpr double kPlausibleStiffnessMin_N_per_m = 1000;   // K_i, i ≥ 1
constexpr double kPlausibleStiffnessMax_N_per_m = 200000;
constexpr double kPlausibleRoofStiffnessMax_N_per_m = 1000;  // K_0, to the roof
constexpr double kPlausibleDampingMax_Ns_per_m = 1000;
// The static uplift of a working pantograph: the EN 50367 mean-force target 0.00097 v² + 70
// is 70 N at standstill and 266 N at 450 km/h; far outside [40, 300] N is no working pantograph.
constexpr double kPlausibleUpliftMin_N = 40;
constexpr double kPlausibleUpliftMax_N = 300;
// Loss of contact in more than a few per cent of the window: the current collection has
// failed (EN 50367 asks for a statistical minimum F_m − 3σ above 0, i.e. essentially none).
constexpr double kWarnLossOfContactPercent = 2;
// Newmark average acceleration has a period error of (ωΔt)²/12: 20 steps per period keep it
// below 1 % (the trapezoidal rule's period elongation; Bathe, Finite Element Procedures, ch. 9).
constexpr double kStepsPerPeriod = 20;
// The 0–20 Hz curve and the spectra need the force sampled well above the cut-off: fewer
// than 10 output samples per period of the cut-off (or of the dropper passing) draw a polygon.
constexpr double kMinOutputSamplesPerPeriod = 10;
// The derived output stride keeps 50 samples per period (1 kHz for 20 Hz: every 10th step at
// Δt = 1e-4 s, the stride the project always had there), so the raw force's spectrum reaches
// well beyond the dropper-passing harmonics.
constexpr double kOutputSamplesPerPeriod = 50;

/// v / (mean dropper spacing of the wire), Hz.
double dropper_passing_Hz(const PcsCase& c);
/// v / span, Hz.
double span_passing_Hz(const PcsCase& c);
/// The highest frequency the output must carry: max(low-pass cut-off, dropper passing), Hz.
double output_frequency_Hz(const PcsCase& c);
/// Every n-th coupling step: kOutputSamplesPerPeriod samples per period of output_frequency_Hz.
int derived_output_stride(const PcsCase& c);

/// Before the run: masses, springs, dampers outside the ranges above; Newmark step or output
/// sampling too coarse for the filter, the dropper passing and the pantograph on the wire.
std::vector<Warning> case_warnings(const PcsCase& c);
/// After the run: loss of contact, static uplift in effect.
std::vector<Warning> result_warnings(const PcsCase& c, const ContactStatistics& s);

}  // namespace panto::pcs
