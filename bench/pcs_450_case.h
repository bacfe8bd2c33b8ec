// The benchmarks' pcs case: the Table 1 pantograph on k(t) of Eq. 8 (L = 50 m, L1 = 8 m: a
// 200 m period) at 450 km/h, Δt = 1e-4 s, 1250 m = 10 s.
#pragma once

#include "core/config.h"
#include "pcs/pcs_case.h"

namespace panto::bench {

inline pcs::PcsCase case_450() {
  Config c = Config::from_string(
      "[pantograph]\npreset = \"li2025_table1\"\n[catenary]\nk0_from = \"midspan_string\"\n"
      "[run]\nspeed_kmh = 450\ntime_step_s = 1e-4\nrun_in = 0.25\nevaluation = 6\n",
      "bench");
  return pcs::PcsCase::from_config(c.root(), c);
}

}  // namespace panto::bench
