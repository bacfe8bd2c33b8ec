#include "app/run_case.h"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "core/csv.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "fit/calibration.h"
#include "fit/train_case.h"

namespace panto::app {
namespace {
namespace fs = std::filesystem;

fs::path write_case(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("panto_app_test_" + name + ".toml");
  std::ofstream(p) << text;
  return p;
}

fs::path out(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("panto_app_test_" + name);
  fs::remove_all(p);
  return p;
}

const char* kShortCase =
    "[case]\nname = \"short\"\n[pantograph]\npreset = \"pombo2012\"\n"
    "[catenary]\nk0_from = \"midspan_string\"\nspan_m = 54\ndropper_spacing_m = 6.75\n"
    "[run]\nspeed_kmh = 300\nwindow_unit = \"span\"\nrun_in = 1\nevaluation = 2\n";

TEST(RunCase, WritesACompleteRunDirectory) {
  const fs::path dir = out("single");
  const Json j = run_case_file(write_case("single", kShortCase), dir, {.quiet = true});
  for (const char* f : {"case.resolved.toml", "summary.json", "log.txt", "timeseries/pcs.csv"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_EQ(j["status"], "ok");
  for (const char* k : {"mean_N", "std_N", "max_N", "min_N", "stat_max_N", "stat_min_N",
                        "loss_of_contact_percent", "longest_loss_ms"}) {
    EXPECT_TRUE(j["contact_force"].contains(k)) << k;
    EXPECT_TRUE(j["contact_force_filtered"].contains(k)) << k;
  }
  EXPECT_TRUE(j["uplift"].contains("max_mm"));
  EXPECT_GT(j["timing"]["simulated_s"].get<double>(), 0);
  EXPECT_GT(j["timing"]["wall_s"].get<double>(), 0);
  const CsvTable t = read_csv(dir / "timeseries" / "pcs.csv");
  EXPECT_TRUE(t.has("contact_force_N"));
  EXPECT_TRUE(t.has("x_pan_head_m"));
  EXPECT_GT(t.rows(), 100u);
  // The resolved case holds the defaults too.
  std::ifstream in(dir / "case.resolved.toml");
  const std::string resolved((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(resolved.find("newmark_beta"), std::string::npos);
}

TEST(RunCase, SweepWritesPointsInParallelAndTheSweepTable) {
  const std::string text = std::string(kShortCase) +
      "[sweep]\n[[sweep.parameter]]\nkey = \"pantograph.pan_head_mass_kg\"\nvalues = [6.5, 9.5]\n"
      "[[sweep.parameter]]\nkey = \"run.speed_kmh\"\nname = \"speed_kmh\"\nstart = 250\nstop = 300\ncount = 2\n";
  const fs::path dir = out("sweep");
  const Json j = run_case_file(write_case("sweep", text), dir, {.jobs = 2, .quiet = true});
  EXPECT_EQ(j["kind"], "sweep");
  ASSERT_EQ(j["points"].size(), 4u);
  const CsvTable t = read_csv(dir / "sweep.csv");
  EXPECT_EQ(t.rows(), 4u);
  EXPECT_EQ(t.column("pan_head_mass_kg")[3], 9.5);
  EXPECT_EQ(t.column("speed_kmh")[3], 300);
  for (int i = 0; i < 4; ++i) {
    const fs::path p = dir / "points" / ("00" + std::to_string(i));
    EXPECT_TRUE(fs::exists(p / "summary.json"));
  }
  // Each point holds its own values, and its mean meets its own speed's target.
  const Json p1 = read_json(dir / "points" / "001" / "summary.json");
  EXPECT_EQ(p1["parameters"]["pan_head_mass_kg"], 6.5);
  EXPECT_EQ(p1["parameters"]["speed_kmh"], 300);
  EXPECT_NEAR(p1["contact_force"]["mean_N"].get<double>(), 157.3, 0.01 * 157.3);
  const Json p0 = read_json(dir / "points" / "000" / "summary.json");
  EXPECT_NEAR(p0["contact_force"]["mean_N"].get<double>(), 130.625, 0.01 * 130.625);
  EXPECT_EQ(t.column("ok"), std::vector<double>(4, 1.0));
  EXPECT_FALSE(j.contains("optimum"));  // none asked for: none named

  // The same command again after a stop: the finished points stay, the others run.
  std::ofstream(dir / "points" / "000" / "kept.txt") << "a finished point is not run again";
  fs::remove(dir / "points" / "002" / "summary.json");  // as a sweep killed while point 2 ran
  const Json again = run_case_file(write_case("sweep", text), dir, {.jobs = 2, .quiet = true});
  EXPECT_TRUE(fs::exists(dir / "points" / "000" / "kept.txt"));
  EXPECT_TRUE(fs::exists(dir / "points" / "002" / "summary.json"));
  EXPECT_EQ(again["points"].size(), 4u);
  EXPECT_EQ(read_csv(dir / "sweep.csv").column("contact_force.mean_N"), t.column("contact_force.mean_N"));
  // SIGTERM before any point: the sweep stops, says so, and the same command runs it all
  fs::remove(dir / "points" / "001" / "summary.json");
  request_interrupt(SIGTERM);
  try {
    run_case_file(write_case("sweep", text), dir, {.jobs = 2, .quiet = true});
    ADD_FAILURE() << "an interrupted sweep returned";
  } catch (const Interrupted& e) {
    EXPECT_EQ(e.signal(), SIGTERM);
    EXPECT_NE(std::string(e.what()).find("3 of 4 points finished; run the same command"), std::string::npos) << e.what();
  }
  clear_interrupt();
  EXPECT_EQ(read_json(dir / "summary.json")["status"], "interrupted");
  run_case_file(write_case("sweep", text), dir, {.jobs = 2, .quiet = true});
  EXPECT_TRUE(fs::exists(dir / "points" / "001" / "summary.json"));
  // another sweep into the directory is refused; --force starts it afresh
  const std::string other = std::string(kShortCase) +
      "[sweep]\n[[sweep.parameter]]\nkey = \"pantograph.pan_head_mass_kg\"\nvalues = [7.5]\n";
  EXPECT_THROW(run_case_file(write_case("sweep_other", other), dir, {.quiet = true}), InputError);
  run_case_file(write_case("sweep_other", other), dir, {.quiet = true, .force = true});
  EXPECT_FALSE(fs::exists(dir / "points" / "003"));
}

// One run per directory: a second run into it refuses by name, --force clears the earlier run
// (its images and report too) and runs, and a directory another live run holds is refused.
TEST(RunCase, ARunDirectoryIsNeverMixed) {
  const fs::path dir = out("never_mixed");
  const fs::path c = write_case("never_mixed", kShortCase);
  run_case_file(c, dir, {.quiet = true});
  EXPECT_FALSE(fs::exists(dir / ".panto.lock"));  // released at the end
  try {
    run_case_file(c, dir, {.quiet = true});
    FAIL() << "a second run into the directory was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--out = \"" + dir.string() + "\""), std::string::npos) << m;
    EXPECT_NE(m.find("--force"), std::string::npos) << m;
  }
  fs::create_directories(dir / "images");
  std::ofstream(dir / "images" / "old_sweep.png") << "old";
  std::ofstream(dir / "notes.txt") << "the user's own file";
  run_case_file(c, dir, {.quiet = true, .force = true});
  EXPECT_FALSE(fs::exists(dir / "images" / "old_sweep.png"));
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));  // not a run's entry: left alone

  const fs::path held = out("held_by_another");
  fs::create_directories(held);
  std::ofstream(held / ".panto.lock") << 1 << "\n";  // pid 1 is alive
  try {
    run_case_file(c, held, {.quiet = true});
    FAIL() << "a directory another process holds was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pid 1 holds"), std::string::npos) << e.what();
  }
  std::ofstream(held / ".panto.lock") << 2147483000 << "\n";  // no such process: stale
  run_case_file(c, held, {.quiet = true});
  EXPECT_TRUE(fs::exists(held / "summary.json"));
  EXPECT_FALSE(fs::exists(held / ".panto.lock"));
}

// A write that fails (here a file-size limit, as a scheduler sets; a full disk or a read-only
// file system take the same path) stops the run with one line naming the file and the OS error.
TEST(RunCase, AFailedWriteNamesTheFileAndTheError) {
  const fs::path dir = out("write_fails");
  const fs::path c = write_case("write_fails", kShortCase);
  const fs::path message = fs::temp_directory_path() / "panto_run_case_write_fails.txt";
  fs::remove(message);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // the child: 20 kB per file, EFBIG instead of SIGXFSZ
    rlimit limit{20000, 20000};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    std::signal(SIGXFSZ, SIG_IGN);
    int code = 0;
    try {
      run_case_file(c, dir, {.quiet = true});
    } catch (const IoError& e) {
      std::ofstream(message) << e.what();
      code = 1;
    } catch (...) {
      code = 3;
    }
    std::_Exit(code);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  std::ifstream in(message);
  const std::string m((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(m.find((dir / "timeseries" / "pcs.csv").string()), std::string::npos) << m;
  EXPECT_NE(m.find("File too large"), std::string::npos) << m;
}

// A case file says what it is: without a [case] table it is refused by name, and no run
// directory is made.
TEST(RunCase, ACaseFileWithoutItsCaseTableIsRefused) {
  const fs::path dir = out("no_case_table");
  try {
    run_case_file(write_case("no_case_table", "[run]\nspeed_kmh = 300\n"), dir, {.quiet = true});
    FAIL() << "a file without [case] ran";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a [case] table"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir));
}

TEST(RunCase, OverrideOfUnknownKeyIsAnError) {
  try {
    run_case_file(write_case("override", kShortCase), out("override"),
                  {.overrides = {"run.sped_kmh=300"}, .quiet = true});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'run.sped_kmh'"), std::string::npos) << e.what();
  }
}

// A case is checked whole before anything is written: a bad value, an unknown key or an
// unknown kind leaves no run directory behind.
TEST(RunCase, BadCaseWritesNothing) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"pantograph.masses_kg=[4.8, 4.63, -1]", "pantograph.masses_kg[2] = -1: must be > 0"},
      {"run.sped_kmh=300", "unknown key 'run.sped_kmh'"},
      {"case.kind=\"cfd\"", "case.kind = \"cfd\": expected one of \"pcs\", \"hifi\""},
  };
  for (const auto& [override, message] : cases) {
    const fs::path dir = out("bad_writes_nothing");
    try {
      run_case_file(write_case("bad_writes_nothing", kShortCase), dir, {.overrides = {override}, .quiet = true});
      FAIL() << override;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir)) << override;
  }
  // a sweep with a bad point
  const fs::path dir = out("bad_sweep_writes_nothing");
  const std::string sweep = std::string(kShortCase) +
                            "[sweep]\n[[sweep.parameter]]\nkey = \"pantograph.pan_head_mass_kg\"\nvalues = [6.5, -1]\n";
  EXPECT_THROW(run_case_file(write_case("bad_sweep_writes_nothing", sweep), dir, {.quiet = true}), InputError);
  EXPECT_FALSE(fs::exists(dir));
}

// Every case file of the studies and of tests/data reads as a run reads it, without running
// (validate_case_file): a key of it missing from the key table would fail its read (an
// InternalError) or stay unread (an unknown-key InputError).
TEST(RunCase, EveryStudyAndTestCaseFileValidatesAgainstTheKeyTable) {
  // replay.toml replays a run's motion.csv, which is not in the repository: a table as long
  const fs::path motion = fs::temp_directory_path() / "panto_app_test_replay_motion.csv";
  std::ofstream(motion) << "time_s,y_m\n0,0\n6,0\n";
  const std::map<std::string, std::vector<std::string>> overrides = {{"replay.toml", {"motion.file=" + motion.string()}}};
  int validated = 0;
  for (const char* dir : {"studies", "tests/data"})
    for (const auto& e : fs::recursive_directory_iterator(fs::path(PANTO_SOURCE_DIR) / dir)) {
      if (e.path().extension() != ".toml") continue;
      if (e.path().filename() == "case.resolved.toml") continue;  // a run's record (committed run data), not a case
      const std::string name = e.path().filename().string();
      const auto it = overrides.find(name);
      try {
        std::ifstream in(e.path());
        const std::string text((std::istreambuf_iterator<char>(in)), {});
        if (text.find("\n[train]") != std::string::npos || text.rfind("[train]", 0) == 0) {
          fit::TrainSpec::from_file(e.path(), /*check_runs=*/false);  // a training file: its own keys
          ++validated;
          continue;
        }
        if (text.find("\n[calibration]") != std::string::npos || text.rfind("[calibration]", 0) == 0) {
          fit::CalibrationSpec::from_file(e.path());  // a calibration file (panto rom calibrate): its own keys
          ++validated;
          continue;
        }
        validate_case_file(e.path(), it == overrides.end() ? std::vector<std::string>{} : it->second);
        EXPECT_NE(name, "bad_negative_mass.toml") << "validates, but its mass is negative";
        ++validated;
      } catch (const InputError& err) {
        const std::string what = err.what();
        if (name == "bad_negative_mass.toml")
          EXPECT_NE(what.find("pantograph.masses_kg[2] = -1: must be > 0"), std::string::npos) << what;
        else
          ADD_FAILURE() << e.path() << ": " << what;
      } catch (const std::exception& err) {
        ADD_FAILURE() << e.path() << ": " << err.what();
      }
    }
  EXPECT_GE(validated, 18);
}

TEST(RunCase, DivergingRunStopsWithAMessageAndKeepsItsFiles) {
  // β = 0.01 makes Newmark conditionally stable (ω Δt < 2.04); with a 10 MN/m contact the
  // head mode has ω Δt ≈ 11.
  const std::string text =
      "[case]\nname = \"diverge\"\n[pantograph]\npreset = \"pombo2012\"\n[catenary]\nk0_N_per_m = 1e7\n"
      "[run]\ntime_step_s = 0.01\nnewmark_beta = 0.01\n";
  const fs::path dir = out("diverge");
  try {
    run_case_file(write_case("diverge", text), dir, {.quiet = true});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("diverged"), std::string::npos) << e.what();
  }
  const Json j = read_json(dir / "summary.json");
  EXPECT_EQ(j["status"], "diverged");
  EXPECT_NE(j["error"].get<std::string>().find("use run.newmark_beta = 0.25"), std::string::npos) << j["error"];
  // Δt = 10 ms is too coarse for the 20 Hz filter: said before the run, kept in the summary.
  ASSERT_FALSE(j["warnings"].empty());
  EXPECT_EQ(j["warnings"][0].get<std::string>().rfind("time_step: ", 0), 0u) << j["warnings"];
  EXPECT_TRUE(fs::exists(dir / "case.resolved.toml"));
  EXPECT_TRUE(fs::exists(dir / "timeseries" / "pcs.csv"));
}

// [sweep] optimum names the point of the smallest statistic among those that pass EN 50367,
// and none when no point passes.
TEST(RunCase, SweepOptimumOnlyWhenAskedAndOnlyOverPassingPoints) {
  const std::string sweep =
      "[sweep]\noptimum = \"contact_force_filtered.std_N\"\n[[sweep.parameter]]\nkey = \"pantograph.pan_head_mass_kg\"\n"
      "values = [6.5, 9.5]\n";
  const fs::path dir = out("sweep_optimum");
  const Json j = run_case_file(write_case("sweep_optimum", std::string(kShortCase) + sweep), dir, {.jobs = 2, .quiet = true});
  ASSERT_TRUE(j.contains("optimum"));
  const Json& o = j["optimum"];
  EXPECT_EQ(o["of"], "contact_force_filtered.std_N");
  ASSERT_TRUE(o["point"].is_number_integer()) << o;
  double best = 1e300;
  long best_point = -1;
  for (long i = 0; i < 2; ++i) {
    const Json p = read_json(dir / "points" / ("00" + std::to_string(i)) / "summary.json");
    if (!p["en50367"]["pass"].get<bool>()) continue;
    if (p["contact_force_filtered"]["std_N"].get<double>() < best)
      best = p["contact_force_filtered"]["std_N"].get<double>(), best_point = i;
  }
  ASSERT_GE(best_point, 0) << "a point that passes";
  EXPECT_EQ(o["point"].get<long>(), best_point);
  EXPECT_DOUBLE_EQ(o["value"].get<double>(), best);
  // A given uplift of 60 N: the mean force is far below the 157 N target, every point fails
  // EN 50367, and no optimum is named.
  std::string low = std::string(kShortCase) + sweep;
  low.replace(low.find("[catenary]"), 0, "uplift = \"given\"\nuplift_N = 60\n");
  const fs::path none = out("sweep_optimum_none");
  const Json k = run_case_file(write_case("sweep_optimum_none", low), none, {.jobs = 2, .quiet = true});
  EXPECT_TRUE(k["optimum"]["point"].is_null()) << k["optimum"];
}

TEST(RunCase, DivergenceHintDoesNotAskForTheBetaInUse) {
  // A given uplift of 10 MN presses the strip ~2 km into the wire at the first step: a
  // "divergence" with average acceleration, which is stable at any step.
  const std::string text = "[case]\nname = \"diverge_beta\"\n[pantograph]\npreset = \"pombo2012\"\nuplift = \"given\"\n"
                           "uplift_N = 1e7\n";
  const fs::path dir = out("diverge_beta");
  EXPECT_THROW(run_case_file(write_case("diverge_beta", text), dir, {.quiet = true}), std::runtime_error);
  const std::string error = read_json(dir / "summary.json")["error"].get<std::string>();
  EXPECT_EQ(error.find("use run.newmark_beta = 0.25"), std::string::npos) << error;
  EXPECT_NE(error.find("is stable at any step, so look at the inputs"), std::string::npos) << error;
}

// The complaint: a case written from `panto run --help` alone ran the paper's printed
// k0 = 82 300 N/m (σ 206 N, 65 % loss of contact, no warning). The help's example now runs the
// Table 2 reading of the catenary and must give a physical result and no warning.
TEST(RunCase, TheHelpExampleGivesAPhysicalResult) {
  const fs::path dir = out("help_example");
  const Json j = run_case_file(write_case("help_example", run_help_example_case()), dir, {.quiet = true});
  EXPECT_EQ(j["status"], "ok");
  EXPECT_TRUE(j["warnings"].empty()) << j["warnings"];
  const Json& f = j["contact_force_filtered"];
  EXPECT_NEAR(f["mean_N"].get<double>(), 157.3, 0.1 * 157.3);  // EN 50367 target at 300 km/h
  EXPECT_LT(f["std_N"].get<double>(), 0.3 * f["mean_N"].get<double>());
  EXPECT_LT(f["max_N"].get<double>(), 350);
  EXPECT_EQ(j["contact_force"]["loss_of_contact_percent"].get<double>(), 0);
  EXPECT_TRUE(j["en50367"]["pass"].get<bool>());
  EXPECT_DOUBLE_EQ(j["window"]["spans"].get<double>(), 8);
  // k(L_s/2) = 4 (T_cw + T_mw) / L_s = 2400 N/m for 60 m spans.
  std::ifstream in(dir / "case.resolved.toml");
  const std::string resolved((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(resolved.find("k0_from = 'midspan_string'"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("output_stride = 10"), std::string::npos) << resolved;
}

TEST(RunCase, WarningsReachTheSummaryAndTheLog) {
  const std::string text = std::string(kShortCase) + "[statistics]\nlowpass_Hz = 20\n";
  std::string with_uplift = text;
  with_uplift.replace(with_uplift.find("[catenary]"), 0, "uplift = \"given\"\nuplift_N = 0.12\n");
  const fs::path dir = out("warnings");
  const Json j = run_case_file(write_case("warnings", with_uplift), dir, {.quiet = true});
  std::vector<std::string> codes;
  for (const auto& w : j["warnings"]) codes.push_back(w.get<std::string>().substr(0, w.get<std::string>().find(':')));
  EXPECT_EQ(codes, (std::vector<std::string>{"static_uplift", "loss_of_contact"}));
  EXPECT_EQ(read_json(dir / "summary.json")["warnings"], j["warnings"]);
  std::ifstream in(dir / "log.txt");
  const std::string log((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(log.find("warning: static_uplift: pantograph.uplift_N = 0.12 N"), std::string::npos) << log;
  EXPECT_NE(log.find("warning: loss_of_contact: "), std::string::npos) << log;
}

}  // namespace
}  // namespace panto::app
