// The app sections' keys (core/case_keys.h).
#include "app/case_keys.h"

namespace panto::app {

const std::vector<KeySpec>& case_keys() {
  using K = KeySpec;
  static const std::vector<KeySpec> keys = {
      // ---- [sweep]
      K::table("sweep").doc("A sweep: one full run per point, in parallel, into RUN/points/NNN/ and RUN/sweep.csv."),
      K::choice("sweep.mode", {"grid", "zip"})
          .def("grid")
          .doc("\"grid\": every combination of the parameters' values; \"zip\": their i-th values together")
          .source("convention"),
      K::choice("sweep.optimum", {"none", "contact_force_filtered.std_N", "contact_force.std_N",
                                  "contact_force_filtered.max_N", "contact_force.max_N",
                                  "contact_force.loss_of_contact_percent"})
          .def("none")
          .doc("the statistic whose smallest value over the points that pass EN 50367 the sweep reports as its "
               "optimum (summary.json optimum, the report); \"none\": no optimum (a sweep over speed or any "
               "non-design variable has none to offer)")
          .source("the case"),
      K::tables("sweep.parameter").doc("one swept key per table"),
      K::string("sweep.parameter[].key")
          .required()
          .doc("the dotted case key it sets, e.g. \"pantograph.pan_head_mass_kg\" (or \"a.b[2]\")")
          .source("the case"),
      K::string("sweep.parameter[].name")
          .derived("the last part of key")
          .doc("its column in sweep.csv and its name in the points' parameters")
          .source("convention"),
      K::numbers("sweep.parameter[].values")
          .optional("start, stop and count")
          .doc("the values it takes; or start, stop, count")
          .source("the case"),
      K::number("sweep.parameter[].start")
          .required("without values")
          .doc("first of count evenly spaced values")
          .source("the case"),
      K::number("sweep.parameter[].stop")
          .required("without values")
          .doc("last of count evenly spaced values")
          .source("the case"),
      K::integer("sweep.parameter[].count")
          .def(5)
          .in(1, 100000)
          .doc("number of evenly spaced values from start to stop")
          .source("convention"),

      // ---- [aero] model = "surrogate": the rom layer's model, bound to the pantograph here
      K::string("aero.surrogate", "path")
          .required("with model = \"surrogate\"")
          .doc("model = \"surrogate\": the model directory (surrogate.json + .npy files), relative to the case file")
          .source("the case")
          .kinds(kAllCases),
      K::integer("aero.seed")
          .def(1)
          .in(0, 2147483647)
          .doc("model = \"surrogate\": seed of the residual noise streams (the same seed gives the same run bit for bit)")
          .source("convention")
          .kinds(kAllCases),
      K::number("aero.density_kg_per_m3", "kg/m^3")
          .def(1.225)
          .in(Range::positive())
          .doc("model = \"surrogate\": the air density that turns a dimensionless model's coefficients into N/m (with the run's speed)")
          .source("ISA sea level, 15 °C")
          .kinds(kAllCases),
      K::boolean("aero.noise")
          .def(true)
          .doc("model = \"surrogate\": add the model's stochastic residual (false: its deterministic part only)")
          .source("convention")
          .kinds(kAllCases),
      K::tables("aero.input")
          .doc("model = \"surrogate\": what each model input is, in the model's input order")
          .kinds(kAllCases),
      K::choice("aero.input[].quantity", {"displacement", "velocity"})
          .def("displacement")
          .doc("the input is a lumped mass's displacement (m) or velocity (m/s)")
          .source("the model")
          .kinds(kAllCases),
      K::string("aero.input[].mass")
          .required()
          .doc("the mass, by its preset name (e.g. \"contact_strip\")")
          .source("the model")
          .kinds(kAllCases),
      K::string("aero.input[].relative_to")
          .optional("the mass alone")
          .doc("a second mass subtracted from the first (a gap: contact_strip relative to pan_head)")
          .source("the model")
          .kinds(kAllCases),
      K::number("aero.input[].origin")
          .optional("the structure's static start position (as a hifi-coupled run moves its grids)")
          .doc("the structural value (m or m/s from the working position) that the training motion's 0 stands for")
          .source("the training runs")
          .kinds(kAllCases),
      K::tables("aero.output")
          .doc("model = \"surrogate\": where each model output (a body's lift, N/m) acts, in the model's output order")
          .kinds(kAllCases),
      K::string("aero.output[].mass").required().doc("the mass that carries it").source("the model").kinds(kAllCases),
      K::number("aero.output[].span_m", "m")
          .required()
          .in(Range::positive())
          .doc("the span the 2D section stands for: N/m x span = N")
          .source("the pantograph's geometry (hifi/coupling/coupling.h: 1.2 m strip, 1.94 m pan head)")
          .kinds(kAllCases),

      // ---- [compare]
      K::table("compare").doc("A comparison of the run (or of each sweep point) with published values."),
      K::string("compare.reference_csv", "path")
          .required()
          .doc("CSV of \"<source>/<summary key>\" columns (and sweep-parameter columns to match points), relative "
               "to the case file")
          .source("the case"),
      K::string("compare.title")
          .def("reference")
          .doc("the comparison's name in the printed table")
          .source("convention"),
  };
  return keys;
}

}  // namespace panto::app
