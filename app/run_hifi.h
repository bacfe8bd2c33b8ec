// A high-fidelity flow run (case kind "hifi") into a run directory: grid, URANS time loop,
// forces, fields, snapshots, checkpoints, summary.
#pragma once

#include <filesystem>

#include "core/config.h"
#include "core/json.h"
#include "core/log.h"

namespace panto::app {

/// Runs the case into `dir`; the config must hold the point's values. Throws InputError for
/// bad input and std::runtime_error (after writing what it had) for a diverging run.
Json run_hifi(Config& config, const std::filesystem::path& dir, bool quiet, const Json& parameters, Log& log);

}  // namespace panto::app
