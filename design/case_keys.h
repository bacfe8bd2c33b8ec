// The keys of [design] (an optimise case), read by DesignCase::from_config (design_case.cpp).
// The table's machinery: core/case_keys.h.
#pragma once

#include <vector>

#include "core/case_keys.h"

namespace panto::design {

/// The entries, declared in design/case_keys.cpp.
const std::vector<KeySpec>& case_keys();

/// Registers them before main wherever the reader's header (design_case.h) is included.
inline const KeyRegistration kCaseKeyRegistration{25, &case_keys};

}  // namespace panto::design
