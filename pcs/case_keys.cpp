// The pcs sections' keys (core/case_keys.h), in the order of the reader, pcs_case.cpp.
#include "pcs/case_keys.h"

#include <initializer_list>

#include "pcs/pcs_case.h"

namespace panto::pcs {

namespace {

using K = KeySpec;

// Appends a section's keys in their order.
void append(std::vector<KeySpec>& keys, std::initializer_list<KeySpec> more) {
  keys.insert(keys.end(), more.begin(), more.end());
}

// [pantograph]: the lumped-mass pantograph (masses, springs, dampers, static uplift).
void add_pantograph_keys(std::vector<KeySpec>& keys) {
  append(keys, {
      K::table("pantograph")
          .doc("The lumped-mass pantograph (paper §3.1.1, Eqs. 1-3): masses bottom to top, each on a spring and "
               "damper to the one below; in a hifi case, with [motion] type = \"pantograph\"."),
      K::choice("pantograph.preset", LumpedPantograph::preset_names())
          .def("li2025_table1")
          .doc("the mass-spring-damper chain: paper Table 1 (4 masses), Pombo & Ambrosio 2012 (3), EN 50318 (2), "
               "or custom (masses_kg, stiffness_N_per_m, damping_Ns_per_m)")
          .source("paper Table 1; paper §4.2.3.1 after Pombo & Ambrosio 2012; EN 50318:2002"),
      K::numbers("pantograph.masses_kg", "kg")
          .derived("the preset's (required with preset = \"custom\")")
          .in(Range::positive())
          .doc("m_i, bottom to top")
          .source("the preset"),
      K::strings("pantograph.mass_names")
          .optional("the preset's names (custom: mass_1, mass_2, ..., pan_head at the top)")
          .doc("a name per mass, bottom to top, as CSV columns, plots, summary.json and aero.columns show them "
               "(letters, digits and _; the top one is the pan head pan_head_* keys set unless another is "
               "named pan_head)")
          .source("the case"),
      K::numbers("pantograph.stiffness_N_per_m", "N/m")
          .derived("the preset's")
          .in(Range::non_negative())
          .doc("K_i joining mass i to the one below (i = 0: to the roof, the only one that may be 0); one per mass")
          .source("the preset"),
      K::numbers("pantograph.damping_Ns_per_m", "N s/m")
          .derived("the preset's")
          .in(Range::non_negative())
          .doc("c_i beside K_i; one per mass")
          .source("the preset"),
      K::number("pantograph.pan_head_mass_kg", "kg")
          .derived("the preset's")
          .in(Range::positive())
          .doc("overrides the mass named pan_head (else the top one): the design variable of Table 2")
          .source("paper Table 2 (6.5-9.5 kg)"),
      K::number("pantograph.pan_head_stiffness_N_per_m", "N/m")
          .derived("the preset's")
          .in(Range::positive())
          .doc("overrides the pan head's spring K_i")
          .source("the preset"),
      K::choice<UpliftMode>("pantograph.uplift")
          .def(UpliftMode::kTarget)
          .doc("static uplift F_t on the lowest mass: \"target\" finds the one whose mean contact force is "
               "target_mean_force_N; \"given\" takes uplift_N")
          .source("EN 50367 (mean contact force)"),
      K::number("pantograph.uplift_N", "N")
          .required("with uplift = \"given\" (and only then)")
          .in(Range::positive())
          .doc("the static uplift F_t")
          .source("the case"),
  });
}

// [catenary]: the catenary as a support of varying stiffness, and its wave speed.
void add_catenary_keys(std::vector<KeySpec>& keys, const StiffnessFunction& k) {
  append(keys, {
      K::table("catenary")
          .doc("The catenary as a support whose stiffness varies along the line (paper §3.2, Eq. 8) and the "
               "contact wire's sag between droppers (Eq. 7); docs/catenary.md explains both and the readings of k0."),
      K::number("catenary.k0_N_per_m", "N/m")
          .optional("k0 from the mid-span string stiffness (k0_from = \"midspan_string\")")
          .in(Range::positive())
          .doc("k0 of Eq. 8 as a value (k0_from = \"value\"); the paper prints 82300, a contact-stiffness size that "
               "gives 40-65 % loss of contact (docs/catenary.md)")
          .source("paper Eq. 8"),
      K::numbers("catenary.k_coefficients", "", 5, "expected 5 values k1…k5 of Eq. 8")
          .def(std::vector<double>(k.k.begin(), k.k.end()))
          .doc("k1…k5 of Eq. 8; k must stay > 0 over a period")
          .source("paper Eq. 8 (the fit of Guo et al. 2005)"),
      K::number("catenary.span_m", "m")
          .def(50)
          .in(Range::positive())
          .doc("span length L_s between supports")
          .source("paper Eq. 8: L = 50 m"),
      K::number("catenary.stiffness_span_m", "m")
          .derived("span_m")
          .in(Range::positive())
          .doc("L of Eq. 8")
          .source("paper Eq. 8"),
      K::numbers("catenary.dropper_positions_m", "m")
          .derived("evenly spaced at dropper_spacing_m")
          .in(Range::positive())
          .doc("droppers within a span, increasing, inside (0, span_m); instead of dropper_spacing_m")
          .source("the case"),
      K::number("catenary.dropper_spacing_m", "m")
          .def(8)
          .in(Range::positive())
          .doc("even dropper spacing from the supports (without dropper_positions_m); at most span_m")
          .source("paper Eq. 8: L1 = 8 m"),
      K::number("catenary.stiffness_dropper_spacing_m", "m")
          .derived("dropper_spacing_m, or span_m / (droppers + 1) with dropper_positions_m")
          .in(Range::positive())
          .doc("L1 of Eq. 8")
          .source("paper Eq. 8"),
      K::number("catenary.wire_density_kg_per_m", "kg/m")
          .def(1.33)
          .in(Range::non_negative())
          .doc("contact wire mass per length, for its sag (Eq. 7)")
          .source("paper §4.2.3.1 (rho_cw = 1.33 kg/m)"),
      K::number("catenary.wire_tension_N", "N")
          .def(20000)
          .in(Range::positive())
          .doc("contact wire tension T_cw, for its sag (Eq. 7) and k0_from = \"midspan_string\"")
          .source("paper §4.2.3.1 (T_cw = 20 kN)"),
      K::choice<K0From>("catenary.k0_from")
          .derived("\"value\" when k0_N_per_m is given, else \"midspan_string\"")
          .doc("\"midspan_string\": k0 such that k(L_s/2) = 4 (T_cw + T_mw) / L_s, the contact and messenger wires "
               "as taut strings loaded at mid-span (the reading that reproduces paper Table 2, docs/catenary.md); "
               "\"value\": k0_N_per_m")
          .source("paper Eq. 8; taut-string statics; studies/pombo2012_table2"),
      K::number("catenary.messenger_tension_N", "N")
          .def(16000)
          .in(Range::positive())
          .doc("messenger wire tension T_mw (k0_from = \"midspan_string\")")
          .source("EN 50318:2002 messenger wire (the paper does not give it)"),
      K::number("catenary.start_position_m", "m")
          .def(0.0)
          .doc("where along the line the pantograph starts")
          .source("convention"),
  });
}

// [run]: train speed, time step, Newmark-beta, output and the evaluation window.
void add_run_keys(std::vector<KeySpec>& keys, const NewmarkSettings& newmark) {
  append(keys, {
      K::table("run").doc("The run: train speed, time step, Newmark-beta, output and the evaluation window."),
      K::number("run.speed_kmh", "km/h")
          .def(300)
          .in({0, 1000, true, false})
          .doc("train speed v (with motion \"pantograph\": the flow's speed)")
          .source("paper Table 2 (300 km/h)"),
      K::number("run.time_step_s", "s")
          .def(1e-4)
          .in({0, 0.01, true, false})
          .doc("Newmark step (with motion \"pantograph\": solver.time_step_s / substeps)")
          .source("numerical choice"),
      K::integer("run.substeps")
          .def(1)
          .in(1, 1000)
          .doc("Newmark steps per coupling step")
          .source("numerical choice"),
      K::number("run.newmark_beta")
          .def(newmark.beta)
          .in({0, 0.5, true, false})
          .doc("Newmark beta (1/4: average acceleration, unconditionally stable)")
          .source("Newmark 1959, average acceleration"),
      K::number("run.newmark_gamma")
          .def(newmark.gamma)
          .in(Range::between(0.5, 1.0))
          .doc("Newmark gamma (1/2: no numerical damping)")
          .source("Newmark 1959, average acceleration"),
      K::integer("run.output_stride")
          .derived("50 samples per period of max(statistics.lowpass_Hz, dropper passing v/L1): 10 at 1e-4 s, 20 Hz")
          .in(1, 1000000)
          .doc("every n-th coupling step goes to timeseries/pcs.csv (the statistics use every step)")
          .source("the 0-20 Hz evaluation (EN 50317/50318); pcs/plausibility.h"),
      K::choice<WindowUnit>("run.window_unit")
          .def(WindowUnit::kPeriod)
          .doc("unit of run_in and evaluation: the common period of k(x) and the sag, or a span")
          .source("convention"),
      K::number("run.run_in", "window_unit")
          .def(1)
          .in(Range::non_negative())
          .doc("length run and discarded before the evaluation window")
          .source("convention"),
      K::number("run.evaluation", "window_unit")
          .def(2)
          .in(Range::positive())
          .doc("length of the evaluation window")
          .source("convention"),
  });
}

// [statistics]: the contact-force statistics and the EN 50367 checks.
void add_statistics_keys(std::vector<KeySpec>& keys) {
  append(keys, {
      K::table("statistics").doc("Contact-force statistics and the EN 50367 checks (paper §4.2.3.2)."),
      K::number("statistics.lowpass_Hz", "Hz")
          .def(20)
          .in(Range::positive())
          .doc("low-pass cut-off of the filtered contact force; below the Nyquist frequency")
          .source("EN 50317 / EN 50318 (0-20 Hz)"),
      K::numbers("statistics.contact_force_band_Hz", "Hz", 2, "expected [f_min_Hz, f_max_Hz] with f_max > f_min")
          .def(std::vector<double>{0.5, 50})
          .in(Range::non_negative())
          .doc("band of the contact force's dominant frequency")
          .source("assumed"),
      K::numbers("statistics.contact_point_band_Hz", "Hz", 2, "expected [f_min_Hz, f_max_Hz] with f_max > f_min")
          .def(std::vector<double>{0.5, 20})
          .in(Range::non_negative())
          .doc("band of the contact point's dominant frequency")
          .source("assumed"),
      K::numbers("statistics.lower_arm_band_Hz", "Hz", 2, "expected [f_min_Hz, f_max_Hz] with f_max > f_min")
          .def(std::vector<double>{0.1, 5})
          .in(Range::non_negative())
          .doc("band of the lower arm's dominant frequency")
          .source("assumed"),
      K::number("statistics.target_mean_force_N", "N")
          .derived("0.00097 v^2 + 70 at run.speed_kmh")
          .in(Range::positive())
          .doc("the mean contact force uplift = \"target\" meets and the EN 50367 check compares with")
          .source("EN 50367"),
  });
}

// [aero]: the aerodynamic loads on the masses.
void add_aero_keys(std::vector<KeySpec>& keys) {
  append(keys, {
      K::table("aero").doc("Aerodynamic loads on the masses, added to the contact dynamics."),
      K::choice<AeroModel>("aero.model")
          .def(AeroModel::kNone)
          .doc("\"constant\": forces_N; \"table\": columns of a CSV file against time; \"surrogate\": the "
               "rom layer's model, registered by the application")
          .source("convention"),
      K::numbers("aero.forces_N", "N")
          .required("with model = \"constant\"")
          .doc("one constant force per mass, bottom to top")
          .source("the case"),
      K::string("aero.file", "path")
          .required("with model = \"table\"")
          .doc("CSV of the loads against time, relative to the case file")
          .source("the case"),
      K::string("aero.time_column")
          .def("time_s")
          .doc("the CSV's time column")
          .source("convention"),
      K::number("aero.scale")
          .def(1.0)
          .doc("factor on every tabulated force")
          .source("convention"),
      K::number("aero.time_offset_s", "s")
          .def(0.0)
          .doc("shift of the table's time axis")
          .source("convention"),
      K::boolean("aero.repeat")
          .def(true)
          .doc("repeat the table past its end (else hold its last row)")
          .source("convention"),
      K::table("aero.columns").doc("with model = \"table\": mass name = CSV column, e.g. { pan_head = \"lift_N\" }"),
      K::string("aero.columns.<mass>")
          .optional("no load on that mass")
          .doc("the CSV column of the force on the mass of that name")
          .source("the case"),
  });
}

// [frame_aero]: the quasi-steady lift of the lower arm and upper frame.
void add_frame_aero_keys(std::vector<KeySpec>& keys, const FrameAeroSettings& frame) {
  append(keys, {
      K::table("frame_aero")
          .doc("Quasi-steady lift of the lower arm and upper frame as tubes in cross-flow (pcs/aero_load.h), "
               "added to [aero] and, with motion \"pantograph\", to the CFD loads."),
      K::choice<FrameAeroModel>("frame_aero.model")
          .def(FrameAeroModel::kNone)
          .doc("\"quasi_steady\": F = 1/2 rho d L C_n |U_n| U_n on each member at its working-pose angle")
          .source("Hoerner 1965 §3-11 (cross-flow principle)"),
      K::number("frame_aero.lower_arm_diameter_m", "m")
          .def(frame.lower_arm_diameter_m)
          .in(Range::positive())
          .doc("lower-arm tube diameter")
          .source("assumed (the paper gives no member sizes)"),
      K::number("frame_aero.upper_frame_diameter_m", "m")
          .def(frame.upper_frame_diameter_m)
          .in(Range::positive())
          .doc("diameter of the one equivalent tube of the upper frame")
          .source("assumed"),
      K::number("frame_aero.normal_drag_coefficient")
          .def(frame.normal_drag_coefficient)
          .in(Range::positive())
          .doc("C_n of a circular cylinder in cross-flow")
          .source("Hoerner 1965, subcritical circular cylinder"),
      K::number("frame_aero.density_kg_per_m3", "kg/m^3")
          .def(frame.density_kg_per_m3)
          .in(Range::positive())
          .doc("air density")
          .source("ISA sea level"),
  });
}

// The sections in the order of the reader (the reference docs/case_reference.md keeps it).
std::vector<KeySpec> make_keys() {
  const FrameAeroSettings frame;
  const StiffnessFunction k;
  const NewmarkSettings newmark;
  std::vector<KeySpec> keys;
  add_pantograph_keys(keys);
  add_catenary_keys(keys, k);
  add_run_keys(keys, newmark);
  add_statistics_keys(keys);
  add_aero_keys(keys);
  add_frame_aero_keys(keys, frame);
  return keys;
}

}  // namespace

const std::vector<KeySpec>& case_keys() {
  static const std::vector<KeySpec> keys = make_keys();
  return keys;
}

}  // namespace panto::pcs
