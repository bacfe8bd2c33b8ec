// The keys of the pcs sections, [pantograph], [catenary], [run], [statistics], [aero] and
// [frame_aero], read by PcsCase::from_config (pcs_case.cpp), in pcs cases and in hifi cases
// with [motion] type = "pantograph". The table's machinery: core/case_keys.h.
#pragma once

#include <vector>

#include "core/case_keys.h"

namespace panto::pcs {

/// The entries, declared in pcs/case_keys.cpp.
const std::vector<KeySpec>& case_keys();

/// Registers them before main wherever the reader's header (pcs_case.h) is included.
inline const KeyRegistration kCaseKeyRegistration{10, &case_keys};

}  // namespace panto::pcs
