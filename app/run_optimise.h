// Case kind "optimise" (issue 22): the NLopt design optimisation of the pcs pantograph
// ([design], design/design_case.h) into a run directory: optimisation.csv (every evaluation),
// summary.json design.* (baseline, optimum, improvement, result codes, sensitivity), and the
// baseline and the optimum as full pcs runs under points/000 and points/001.
#pragma once

#include "app/case_kinds.h"

namespace panto::app {

/// The registry's entry for [case] kind = "optimise".
CaseKind optimise_case_kind();

}  // namespace panto::app
