// The keys of the app sections, [sweep] (read in run_case.cpp) and [compare] (compare.cpp),
// of any case kind. The table's machinery: core/case_keys.h.
#pragma once

#include <vector>

#include "core/case_keys.h"

namespace panto::app {

/// The entries, declared in app/case_keys.cpp.
const std::vector<KeySpec>& case_keys();

/// Registers them before main wherever a reader's header (run_case.h, compare.h) is included.
inline const KeyRegistration kCaseKeyRegistration{30, &case_keys};

}  // namespace panto::app
