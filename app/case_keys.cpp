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
