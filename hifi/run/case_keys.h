// The keys of the hifi sections, [flow], [grid], [boundary], [motion], [structure],
// [coupling], [pantograph_coupling], [solver] and [output], read by HifiCase::from_config
// (hifi_case.cpp) and the from_config functions of coupling.cpp. The table's machinery:
// core/case_keys.h.
#pragma once

#include <vector>

#include "core/case_keys.h"

namespace panto::hifi {

/// The entries, declared in hifi/run/case_keys.cpp.
const std::vector<KeySpec>& case_keys();

/// Registers them before main wherever the reader's header (run/hifi_case.h) is included.
inline const KeyRegistration kCaseKeyRegistration{20, &case_keys};

}  // namespace panto::hifi
