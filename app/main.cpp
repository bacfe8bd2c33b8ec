// panto — the command line. Only this file (and tests) catch exceptions.
#include <cmath>
#include <csignal>
#include <iostream>

#include <CLI/CLI.hpp>

#include "app/model_report.h"
#include "app/rom_commands.h"
#include "app/coupled_compare.h"
#include "fit/train_case.h"
#include "app/run_case.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "render/run_products.h"

namespace {

constexpr const char* kDescription = R"(panto: flow-induced vibration of high-speed pantograph-catenary systems.

A case is a TOML file. `panto run CASE --out RUN` runs it and writes the run directory:
  RUN/case.resolved.toml   every value in effect, defaults included
  RUN/summary.json         headline results (keys documented in docs/summary_keys.md)
  RUN/log.txt              what the terminal showed
  RUN/timeseries/pcs.csv   time histories, units in the header
  RUN/points/NNN/, RUN/sweep.csv   one full run per point of a sweep
`panto render RUN` writes RUN/images/*.png; `panto report RUN` writes RUN/report.html (and
`panto report MODEL`, of a surrogate model directory, MODEL/report.html with the fit plots);
`panto keys` lists every key a case file may hold (`panto run --help` too).
Exit code 0 on success; otherwise one line saying why, and what was written is kept.)";

constexpr const char* kRunHelp = R"(Run a case file into a run directory.

A case file is TOML: [sections] of keys, every one listed below after the options, with its
default, unit and range or choices (a key without a default is required, or derived from other
keys as described; unknown keys are errors). `panto keys --markdown` writes the same list as
docs/case_reference.md; the studies/*/case.toml files are worked examples.)";

constexpr const char* kExampleHead = R"(
The pcs catenary is the stiffness function k(t) of the paper's Eq. 8 with the contact wire's sag
of Eq. 7: docs/catenary.md explains both, the keys, the readings of k0 and which one reproduces
what. Left out, k0 comes from the mid-span stiffness of the wires as taut strings (the reading
that reproduces the paper's Table 2); k0_N_per_m gives it as a value (the paper prints 82300,
which gives 40-65 % loss of contact). A run warns (log, terminal, summary.json warnings[]) of
masses, springs or an uplift outside the range of real pantographs, a time step or output
sampling too coarse for the 0-20 Hz evaluation, and loss of contact above 2 %.

Example (the EN 50318 two-mass pantograph at 300 km/h on a catenary of the EN 50318 geometry):
)";

constexpr const char* kExampleTail = R"(
  panto run case.toml --out runs/en50318_300 --set run.speed_kmh=250)";

constexpr const char* kReportHelp = R"(Write a self-contained HTML report (every image embedded, no scripts).

panto report RUN: RUN/report.html of a run directory: the case, summary tables, EN 50367 checks,
  the images of `panto render RUN` (rendered first when RUN/images/index.json is missing).
panto report MODEL: MODEL/report.html and MODEL/images/*.png of a surrogate model directory
  (one holding surrogate.json): measured vs simulated (free run) output and residual on the
  validation runs (none: the training runs), the residual's Welch PSD with the AR noise model's
  PSD, the poles of each output's ARX and noise models, gain and phase of each input -> output
  (with the measured points of the validation record), the POD energy and first modes, and
  tables of inputs, outputs, orders, coefficients with standard errors, fit %, sigma ratio,
  solver summary and training runs with their case hashes. The free-run data are the files
  `panto rom train` writes in MODEL/fit/.)";

std::string indented(const std::string& text) {
  std::string out = "  ";
  for (char ch : text) {
    out += ch;
    if (ch == '\n') out += "  ";
  }
  return out.substr(0, out.size() - 2);
}

/// The case keys by section, from the key table the readers validate with.
std::string case_keys_help() {
  return std::string("\nCase file keys ([section] (case kinds) what it holds; key = default [unit; range] doc):\n") +
         panto::case_key_table().help_text() + kExampleHead + indented(panto::app::run_help_example_case()) + kExampleTail;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "panto"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "panto 0.1.0");

  auto* run = app.add_subcommand("run", kRunHelp);
  run->footer(case_keys_help());
  std::string case_file, out_dir;
  panto::app::RunOptions opt;
  run->add_option("case", case_file, "case file (TOML)")->required()->check(CLI::ExistingFile);
  run->add_option("--out,-o", out_dir, "run directory to write (created)")->required();
  run->add_option("--set,-s", opt.overrides,
                  "override a case value, e.g. --set run.speed_kmh=350 (repeatable)");
  run->add_option("--jobs,-j", opt.jobs, "parallel sweep points (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--quiet,-q", opt.quiet, "no terminal output (log.txt is still written)");
  run->add_flag("--force", opt.force, "clear an earlier run in --out first (without it such a directory is refused)");

  auto* keys = app.add_subcommand("keys", "List every case-file key: section, type, unit, default, range or choices, "
                                          "doc, source and case kinds.");
  bool markdown = false;
  keys->add_flag("--markdown", markdown, "as Markdown tables, the text of docs/case_reference.md");

  auto* rom = app.add_subcommand("rom", "The aerodynamic surrogate: train it from forced-motion hifi runs, show it, "
                                        "check it against a run.");
  rom->require_subcommand(1);
  auto* rom_train = rom->add_subcommand(
      "train", "Fit the surrogate of a training file (TOML) into a model directory (surrogate.json + .npy files, "
               "train_summary.json). Keys of the training file:\n\n" + panto::app::rom_train_help());
  std::string train_file, model_out;
  bool rom_quiet = false;
  rom_train->add_option("train", train_file, "training file (TOML)")->required()->check(CLI::ExistingFile);
  rom_train->add_option("--out,-o", model_out, "model directory to write")->required();
  rom_train->add_flag("--quiet,-q", rom_quiet, "no progress lines");
  auto* rom_calibrate = rom->add_subcommand(
      "calibrate", "Calibrate a fitted model's loads to another source (e.g. a 3D CFD run of the whole pantograph): "
                   "the dynamics stay the fitted ones, each named output's mean and sigma on its body's span become "
                   "the source's (fit/calibration.h). Keys of the calibration file:\n\n" + panto::app::rom_calibrate_help());
  std::string calibration_file, calibrated_out;
  rom_calibrate->add_option("calibration", calibration_file, "calibration file (TOML)")->required()->check(CLI::ExistingFile);
  rom_calibrate->add_option("--out,-o", calibrated_out, "model directory to write")->required();
  rom_calibrate->add_flag("--quiet,-q", rom_quiet, "no progress lines");
  auto* rom_info = rom->add_subcommand("info", "Show a model directory: inputs, outputs, orders, poles, fit, noise, runs.");
  std::string info_dir;
  rom_info->add_option("model", info_dir, "model directory")->required()->check(CLI::ExistingDirectory);
  auto* rom_check = rom->add_subcommand(
      "check", "The model's free run against a hifi run's own motion: fit % and sigma ratio per output (JSON).");
  std::string check_model, check_run, check_train;
  rom_check->add_option("model", check_model, "model directory")->required()->check(CLI::ExistingDirectory);
  rom_check->add_option("--against", check_run, "hifi run directory")->required()->check(CLI::ExistingDirectory);
  double check_from = NAN;
  rom_check->add_option("--from", check_from, "the samples from this time on, s (default: the training file's start for the run)");
  rom_check->add_option("--train", check_train, "the training file that names the columns")
      ->required()->check(CLI::ExistingFile);

  auto* rom_thin = rom->add_subcommand(
      "thin", "Write a small copy of a hifi run for training files: its motion.csv and forces.csv low-passed and "
              "kept every N-th row, and its case.resolved.toml (the histories a study commits).");
  std::string thin_run, thin_out;
  int thin_every = 1;
  rom_thin->add_option("run", thin_run, "hifi run directory")->required()->check(CLI::ExistingDirectory);
  rom_thin->add_option("--every", thin_every, "keep every N-th row")->required()->check(CLI::PositiveNumber);
  rom_thin->add_option("--out,-o", thin_out, "directory to write")->required();
  double frames_from = NAN, frames_to = 1e300;
  rom_thin->add_option("--frames-from", frames_from, "also copy the sampled frames (POD) from this time, s");
  rom_thin->add_option("--frames-to", frames_to, "... up to this time, s (default: the last)");

  auto* compare = app.add_subcommand(
      "compare", "Two pantograph-coupled runs of one set-up (e.g. surrogate-coupled pcs against hifi-coupled): "
                 "contact-force mean (within 2 %), contact-force and strip-displacement sigma (within 10 % or the "
                 "reference run's half-to-half spread) over a window after the release. Prints a table, writes "
                 "--json, exits 0 when every statistic passes and 3 when one does not.");
  std::string compare_reference, compare_candidate, compare_json;
  panto::app::CoupledCompareSettings compare_settings;
  compare->add_option("reference", compare_reference, "the reference run directory (e.g. the hifi-coupled run)")
      ->required()->check(CLI::ExistingDirectory);
  compare->add_option("candidate", compare_candidate, "the run compared with it")->required()->check(CLI::ExistingDirectory);
  compare->add_option("--from", compare_settings.from_s, "window start, s after the release (default 0)");
  compare->add_option("--to", compare_settings.to_s, "window end, s after the release (default: the end of the shorter run)");
  compare->add_option("--json", compare_json, "write the comparison here (stable keys; see app/coupled_compare.h)");

  auto* render = app.add_subcommand(
      "render", "Write the images a run calls for into RUN/images/ (off-screen, no display needed).");
  std::string render_dir;
  render->add_option("run", render_dir, "run directory written by `panto run`")
      ->required()->check(CLI::ExistingDirectory);
  auto* report = app.add_subcommand("report", kReportHelp);
  std::string report_dir;
  report->add_option("dir", report_dir, "run directory written by `panto run`, or model directory written by `panto rom train`")
      ->required()->check(CLI::ExistingDirectory);

  panto::install_interrupt_handlers();
  // A file-size limit (ulimit -f, a scheduler's) then fails the write with EFBIG, which the
  // writers report by file and error, instead of killing the run without a word.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every command-line error exits 2, as the README says
    // (CLI11's own codes, 105 and 106 for a file or directory that does not exist, are not ours)
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "panto: error: " << e.what() << " (see --help)" << std::endl;  // one line
    return 2;
  }

  try {
    if (*run) panto::app::run_case_file(case_file, out_dir, opt);
    if (*keys) std::cout << (markdown ? panto::case_key_table().markdown() : panto::case_key_table().help_text());
    if (*rom_train) panto::app::rom_train(train_file, model_out, rom_quiet);
    if (*rom_calibrate) panto::app::rom_calibrate(calibration_file, calibrated_out, rom_quiet);
    if (*rom_info) std::cout << panto::app::rom_info(info_dir);
    if (*rom_thin) {
      std::cout << "rom thin: " << panto::fit::thin_run(thin_run, thin_out, thin_every) << " rows into " << thin_out << "\n";
      if (!std::isnan(frames_from))
        std::cout << "rom thin: " << panto::fit::copy_sampled_frames(thin_run, thin_out, frames_from, frames_to)
                  << " sampled frames into " << thin_out << "/sampled\n";
    }
    if (*rom_check) std::cout << panto::app::rom_check(check_model, check_train, check_run, check_from).dump(2) << "\n";
    if (*compare) {
      const panto::Json j = panto::app::compare_coupled_runs(compare_reference, compare_candidate, compare_settings);
      std::cout << j["table"].get<std::string>();
      if (!compare_json.empty()) panto::write_json_atomic(compare_json, j);
      if (!j["pass"].get<bool>()) return 3;
    }
    if (*render)
      for (const auto& image : panto::render::render_run(render_dir)) std::cout << image.string() << "\n";
    if (*report)
      std::cout << (panto::app::is_model_directory(report_dir) ? panto::app::write_model_report(report_dir)
                                                                : panto::render::write_report(report_dir))
                       .string()
                << "\n";
    return 0;
  } catch (const panto::Interrupted& e) {
    std::cerr << "panto: interrupted: " << e.what() << std::endl;
    return 128 + e.signal();
  } catch (const panto::InputError& e) {
    std::cerr << "panto: error: " << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "panto: failed: " << e.what() << std::endl;
    return 1;
  }
}
