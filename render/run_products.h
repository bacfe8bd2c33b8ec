// Images and the HTML report of a run directory (DESIGN.md "Files a run writes").
//
// Reads only files: RUN/summary.json ("kind": "pcs", "sweep" or "hifi"), RUN/timeseries/*.csv,
// RUN/sweep.csv, RUN/points/NNN/, RUN/comparison.csv, RUN/case.resolved.toml. What is drawn:
//  - pcs: contact force with the EN 50367 limits (F_max, target mean) and its 0–20 Hz
//    filtered trace; displacements of the lumped masses; wire and contact-point heights;
//    aerodynamic forces and arm angles when present; Welch PSD of contact force and contact
//    point height with the dominant frequency marked.
//  - hifi: the last field snapshot (fields/fields.pvd → .vts): speed with streamlines,
//    vorticity with Q iso-lines, pressure, zoomed on the body; force and force-coefficient
//    histories (timeseries/forces.csv) and the lift spectrum with the shedding frequency;
//    the pcs images too when the run is coupled (timeseries/pcs.csv).
//  - sweep: each statistic against the swept parameter (one parameter: line plot; two: heat
//    map), the optimum (smallest contact-force σ among EN-passing points) marked; the optimum
//    point's contact-force history.
#pragma once

#include <filesystem>
#include <vector>

namespace panto::render {

/// Writes the images the run's kind calls for into RUN/images/ (plus RUN/images/index.json,
/// their captions) and returns their paths. Throws std::runtime_error naming the path for a
/// missing run directory, a missing or invalid summary.json, an unknown kind, or a missing
/// data file the kind needs.
std::vector<std::filesystem::path> render_run(const std::filesystem::path& run_dir);

/// Writes RUN/report.html: the case (case.resolved.toml), summary tables (EN 50367 pass/fail,
/// statistics, reference comparison where present), and every image embedded as a base64
/// data URI, so the file is self-contained and opens without a server. Renders the images
/// first when RUN/images/index.json is missing. Returns the path; throws like render_run().
std::filesystem::path write_report(const std::filesystem::path& run_dir);

}  // namespace panto::render
