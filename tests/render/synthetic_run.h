// Synthetic run directories in the format pcs and sweep runs write (DESIGN.md "Files a run
// writes"), for the run-product tests and the browser check.
#pragma once

#include <filesystem>

namespace panto::render::test {

/// A pcs run: 10 s at 1 kHz, contact force 160 N mean (EN 50367 target at 300 km/h: 157.3 N) with a 1.6 Hz span-passing term and
/// a 7 Hz term, four masses, summary.json with EN 50367 verdicts, case.resolved.toml.
void write_pcs_run(const std::filesystem::path& dir, double mean_force_N = 160.0);

/// A hifi run: O-grid around a cylinder of diameter 0.1 m (potential flow, 10 m/s, written
/// through core's write_vts as the solver does), fields.pvd, forces.csv with a 20 Hz lift
/// oscillation, and summary.json with the shedding frequency.
void write_hifi_run(const std::filesystem::path& dir);

/// A sweep over `parameters` (1 or 2) of pcs runs; σ has its minimum at the centre point.
/// `optimum`: the summary names one, as a sweep with [sweep] optimum does.
void write_sweep_run(const std::filesystem::path& dir, int parameters, bool optimum = true);

}  // namespace panto::render::test
