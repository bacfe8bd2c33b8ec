// [aero] model = "surrogate" in a pcs case: the rom layer's surrogate (rom/surrogate_aero.h)
// bound to the case's pantograph by its [aero] keys (app/case_keys.cpp), registered with pcs
// (pcs::register_external_aero) from here, so that pcs never links rom and rom never links
// the application.
#pragma once

namespace panto::app {

/// Registers the reader of [aero] model = "surrogate" (once; CaseKinds does it at start).
void register_surrogate_load();

}  // namespace panto::app
