#include "app/run_case.h"

#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/csv.h"
#include "core/error.h"
#include "core/json.h"
#include "core/interrupt.h"
#include "core/npy.h"
#include "core/units.h"
#include "hifi/run/sampled_field.h"
#include "hifi/run/snapshot_io.h"
#include "tests/app/killed_run.h"

namespace panto::app {
namespace {
namespace fs = std::filesystem;

fs::path write_case(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("panto_hifi_test_" + name + ".toml");
  std::ofstream(p) << text;
  return p;
}

fs::path out(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("panto_hifi_test_" + name);
  fs::remove_all(p);
  return p;
}

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

const char* kSmall =
    "[case]\nname = \"small\"\nkind = \"hifi\"\n"
    "[flow]\nspeed_mps = 1.0\ndensity_kg_per_m3 = 1.0\nreynolds_number = 100\nturbulence = \"%s\"\n"
    "[grid]\nbody = \"square\"\nsize_m = 1.0\ncells_around = 32\ncells_radial = 20\n"
    "first_cell_height_m = 0.02\nouter_radius_m = 10\n"
    "[solver]\ntime_step_s = 0.05\nend_time_s = 1.0\nspin_up_s = 0.5\n"
    "[output]\nfields_every = 10\nsnapshots_every = 5\ncheckpoint_every = 10\nkeep_checkpoints = 3\n";

std::string small_case(const char* turbulence) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, kSmall, turbulence);
  return buf;
}

TEST(RunHifi, WritesForcesFieldsSnapshotsAndCheckpoints) {
  const fs::path dir = out("outputs");
  const Json j = run_case_file(write_case("outputs", small_case("sst")), dir, {.quiet = true});
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["timing"]["steps"], 20);
  EXPECT_EQ(j["timing"]["cells"], 640);
  EXPECT_GT(j["timing"]["us_per_cell_step"].get<double>(), 0);
  for (const char* k : {"mean_N", "std_N", "cd_mean", "cl_mean", "cl_rms", "strouhal"})
    EXPECT_TRUE(j["forces"]["body"].contains(k)) << k;
  const CsvTable f = read_csv(dir / "timeseries" / "forces.csv");
  EXPECT_EQ(f.rows(), 20u);
  EXPECT_TRUE(f.has("Cd"));
  EXPECT_TRUE(fs::exists(dir / "timeseries" / "surface_cp.csv"));
  EXPECT_TRUE(fs::exists(dir / "fields" / "fields.pvd"));
  EXPECT_TRUE(fs::exists(dir / "fields" / "fields_00000010.vts"));
  EXPECT_NE(bytes(dir / "fields" / "fields_00000020.vts").find("Name=\"omega\""), std::string::npos);
  std::vector<std::size_t> shape;
  const auto snap = read_npy(dir / "snapshots" / "snapshot_00000005.npy", shape);
  ASSERT_EQ(shape.size(), 2u);
  EXPECT_EQ(shape[0], 640u);
  EXPECT_EQ(shape[1], 3u);
  EXPECT_TRUE(fs::exists(dir / "snapshots" / "index.json"));
  EXPECT_TRUE(fs::exists(dir / "checkpoint" / "state_00000020.bin"));
  EXPECT_TRUE(fs::exists(dir / "checkpoint" / "state_00000010.bin"));
}

// A run continued from its step-10 checkpoint ends in exactly the state of the uninterrupted
// run: the final checkpoints are byte-identical.
TEST(RunHifi, RestartContinuesBitIdentically) {
  const fs::path a = out("restart_a");
  run_case_file(write_case("restart_a", small_case("sst")), a, {.quiet = true});
  const fs::path b = out("restart_b");
  fs::create_directories(b / "checkpoint");
  fs::copy_file(a / "checkpoint" / "state_00000010.bin", b / "checkpoint" / "state_00000010.bin");
  run_case_file(write_case("restart_b", small_case("sst")), b,
                {.overrides = {"output.restart=\"latest\""}, .quiet = true});
  const std::string sa = bytes(a / "checkpoint" / "state_00000020.bin");
  const std::string sb = bytes(b / "checkpoint" / "state_00000020.bin");
  ASSERT_FALSE(sa.empty());
  EXPECT_TRUE(sa == sb) << "restarted state differs";
}

// SIGTERM (here asked for in-process, as the handler would) stops a run after the step it is
// in, with a checkpoint there and summary.json saying so; the continued run ends as the
// uninterrupted one, byte for byte.
TEST(RunHifi, InterruptedRunCheckpointsAndContinues) {
  const fs::path a = out("interrupt_a"), b = out("interrupt_b");
  run_case_file(write_case("interrupt", small_case("sst")), a, {.quiet = true});
  request_interrupt(SIGTERM);
  try {
    run_case_file(write_case("interrupt", small_case("sst")), b, {.quiet = true});
    clear_interrupt();
    FAIL() << "expected the run to stop";
  } catch (const Interrupted& e) {
    clear_interrupt();
    EXPECT_EQ(e.signal(), SIGTERM);
    EXPECT_NE(std::string(e.what()).find("--set output.restart=latest"), std::string::npos) << e.what();
  }
  EXPECT_NE(bytes(b / "summary.json").find("\"interrupted\""), std::string::npos);
  ASSERT_TRUE(fs::exists(b / "checkpoint" / "state_00000001.bin"));
  run_case_file(write_case("interrupt", small_case("sst")), b, {.overrides = {"output.restart=\"latest\""}, .quiet = true});
  EXPECT_TRUE(bytes(a / "checkpoint" / "state_00000020.bin") == bytes(b / "checkpoint" / "state_00000020.bin"));
  EXPECT_TRUE(bytes(a / "timeseries" / "forces.csv") == bytes(b / "timeseries" / "forces.csv"));
}

// A kill at any moment (SIGKILL, a power cut: here the test-only fault switches of
// hifi/run/checkpoint.h in a child process) loses nothing the latest complete checkpoint holds:
// the same command with output.restart=latest finishes the run byte for byte as the
// uninterrupted one, from rest when the kill came before the first checkpoint, from step 10
// when it came between the checkpoints or in the middle of writing the second.
TEST(RunHifi, AKilledRunContinuesFromItsLatestCompleteCheckpoint) {
  const fs::path a = out("kill_reference");
  run_case_file(write_case("kill", small_case("sst")), a, {.quiet = true});
  const std::vector<std::pair<const char*, const char*>> kills = {
      {"PANTO_FAULT_KILL_AFTER_STEP", "5"}, {"PANTO_FAULT_KILL_AFTER_STEP", "15"}, {"PANTO_FAULT_KILL_IN_CHECKPOINT", "20"}};
  for (const auto& [variable, value] : kills) {
    SCOPED_TRACE(std::string(variable) + "=" + value);
    const fs::path b = out(std::string("killed_") + value);
    const auto run = [&] { run_case_file(write_case("kill", small_case("sst")), b, {.quiet = true}); };
    ASSERT_EQ(testing::run_killed(run, variable, value), 137) << "the fault did not stop the run";
    EXPECT_FALSE(fs::exists(b / "summary.json"));
    run_case_file(write_case("kill", small_case("sst")), b, {.overrides = {"output.restart=\"latest\""}, .quiet = true});
    EXPECT_TRUE(bytes(a / "checkpoint" / "state_00000020.bin") == bytes(b / "checkpoint" / "state_00000020.bin"));
    EXPECT_TRUE(bytes(a / "timeseries" / "forces.csv") == bytes(b / "timeseries" / "forces.csv"));
  }
}

// A sweep of flow runs killed inside its first point, between points and midway through a
// point's checkpoint write: the same command keeps the points that finished, runs the others,
// and every point ends as in the uninterrupted sweep.
TEST(RunHifi, AKilledSweepContinuesWithTheSameCommand) {
  const std::string text = small_case("sst") + "[sweep]\n[[sweep.parameter]]\nkey = \"flow.speed_mps\"\nvalues = [1.0, 1.2, 1.4]\n";
  const fs::path c = write_case("sweep_kill", text);
  const fs::path a = out("sweep_kill_reference");
  run_case_file(c, a, {.jobs = 1, .quiet = true});
  const std::vector<std::pair<const char*, const char*>> kills = {
      {"PANTO_FAULT_KILL_AFTER_STEP", "5"}, {"PANTO_FAULT_KILL_BEFORE_POINT", "1"}, {"PANTO_FAULT_KILL_IN_CHECKPOINT", "20"}};
  for (const auto& [variable, value] : kills) {
    SCOPED_TRACE(std::string(variable) + "=" + value);
    const fs::path b = out(std::string("sweep_killed_") + value);
    const auto run = [&] { run_case_file(c, b, {.jobs = 1, .quiet = true}); };
    ASSERT_EQ(testing::run_killed(run, variable, value), 137) << "the fault did not stop the sweep";
    run_case_file(c, b, {.jobs = 1, .quiet = true});
    for (const char* p : {"000", "001", "002"}) {
      const std::string fa = bytes(a / "points" / p / "timeseries" / "forces.csv");
      EXPECT_TRUE(!fa.empty() && fa == bytes(b / "points" / p / "timeseries" / "forces.csv")) << p;
    }
    EXPECT_EQ(read_json(b / "summary.json")["points"].size(), 3u);
  }
}

TEST(RunHifi, DivergenceStopsWithAMessageAndKeepsTheFiles) {
  const fs::path dir = out("diverge");
  try {
    run_case_file(write_case("diverge", small_case("laminar")), dir,
                  {.overrides = {"solver.max_courant=0.01"}, .quiet = true});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("Courant number"), std::string::npos) << e.what();
  }
  const Json j = read_json(dir / "summary.json");
  EXPECT_EQ(j["status"], "diverged");
  EXPECT_TRUE(fs::exists(dir / "case.resolved.toml"));
  EXPECT_TRUE(fs::exists(dir / "timeseries" / "forces.csv"));
}

TEST(RunHifi, BadGridInputNamesTheField) {
  try {
    run_case_file(write_case("bad", small_case("sst")), out("bad"),
                  {.overrides = {"grid.outer_radius_m=0.5"}, .quiet = true});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grid.outer_radius_m = 0.5: must exceed the body size"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace panto::app

namespace panto::app {
namespace {

// A case built from two Cartesian blocks joined at x = 2 m, with inlet, outlet and wall
// patches named in [boundary.*]: each block writes its own field file; the wall drag is
// the developed channel's 2 walls × 6 μU/H per length plus the entrance excess.
TEST(RunHifi, CartesianBlocksFromTheCaseFile) {
  const fs::path dir = out("blocks");
  const Json j = run_case_file(fs::path(PANTO_SOURCE_DIR) / "tests/data/channel_blocks.toml", dir, {.quiet = true});
  EXPECT_EQ(j["grid"]["blocks"], 2);
  EXPECT_EQ(j["timing"]["cells"], 1600);
  EXPECT_TRUE(fs::exists(dir / "fields" / "fields_00000400_upstream.vts"));
  EXPECT_TRUE(fs::exists(dir / "fields" / "fields_00000400_downstream.vts"));
  const double drag = j["forces"]["wall"]["mean_N"].get<double>();
  EXPECT_GT(drag, 2 * 4 * 6 * 0.1 * 1.0);  // developed flow alone: 4.8 N
  EXPECT_LT(drag, 1.3 * 4.8);
}

TEST(RunHifi, PatchWithoutBoundaryConditionIsNamed) {
  try {
    run_case_file(fs::path(PANTO_SOURCE_DIR) / "tests/data/channel_blocks.toml", out("nobc"),
                  {.overrides = {"grid.block[1].patches=[\"\", \"exit\", \"wall\", \"wall\"]"}, .quiet = true});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("patch 'exit' of block 'downstream' needs a [boundary.exit]"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace panto::app

namespace panto::app {
namespace {

// Two bodies, each on its own overset grid ([[grid.component]]): both get their wall patch,
// their force columns and summary entries, and the mirror-symmetric pair carries equal drags
// and opposite lifts.
TEST(RunHifi, TwoBodyGridsOverOneBackground) {
  const fs::path dir = out("two_bodies");
  const Json j = run_case_file(fs::path(PANTO_SOURCE_DIR) / "tests/data/two_cylinders_overset.toml", dir, {.quiet = true});
  ASSERT_EQ(j["status"], "ok");
  ASSERT_EQ(j["grid"]["components"].size(), 2u);
  EXPECT_EQ(j["grid"]["components"][0]["name"], "upper");
  EXPECT_GT(j["overset"]["hole_cells"].get<int>(), 0);
  const double du = j["forces"]["upper"]["mean_N"], dl = j["forces"]["lower"]["mean_N"];
  const double lu = j["forces"]["upper"]["lift_mean_N"], ll = j["forces"]["lower"]["lift_mean_N"];
  EXPECT_GT(du, 0.5);  // a cylinder at Re 40 alone: Cd ≈ 1.5
  EXPECT_NEAR(du, dl, 0.01 * du);
  EXPECT_NEAR(lu, -ll, 0.01 * du);
  EXPECT_GT(std::abs(lu), 0.01 * du);  // side by side at this gap they push apart
  const CsvTable f = read_csv(dir / "timeseries" / "forces.csv");
  ASSERT_TRUE(f.has("Fx_upper_N_per_m") && f.has("Fy_lower_N_per_m"));
  const std::size_t last = f.rows() - 1;
  EXPECT_NEAR(f.column("Fx_N_per_m")[last], f.column("Fx_upper_N_per_m")[last] + f.column("Fx_lower_N_per_m")[last],
              1e-12 * du);
}

// The two bodies each on its own motion table ([motion] type = "prescribed", one
// [[motion.component]] per body; the tables of surrogate training): every step's motion row is
// the linear interpolation of that body's own table (hifi::TableMotion), the grids move with
// them (the lower body's lift changes against the fixed pair), and a body's table may carry
// its name in its columns (a two-body run's motion.csv).
TEST(RunHifi, EachBodyOnItsOwnMotionTable) {
  const fs::path base = fs::path(PANTO_SOURCE_DIR) / "tests/data/two_cylinders_overset.toml";
  const fs::path upper = fs::temp_directory_path() / "panto_hifi_test_upper_motion.csv";
  const fs::path lower = fs::temp_directory_path() / "panto_hifi_test_lower_motion.csv";
  CsvTable tu, tl;
  std::vector<double> t, yu, xl, yl, vl;
  for (int k = 0; k <= 40; ++k) {
    t.push_back(0.025 * k);
    yu.push_back(0.1 * std::sin(2 * kPi * 1.0 * t.back()));
    xl.push_back(-0.05 * t.back());
    yl.push_back(-0.08 * std::sin(2 * kPi * 0.7 * t.back()));
    vl.push_back(-0.08 * 2 * kPi * 0.7 * std::cos(2 * kPi * 0.7 * t.back()));
  }
  tu.add_column("time_s", t);
  tu.add_column("y_m", yu);
  tl.add_column("time_s", t);
  tl.add_column("x_lower_m", xl);
  tl.add_column("y_lower_m", yl);
  tl.add_column("v_lower_mps", vl);
  write_csv(upper, tu);
  write_csv(lower, tl);
  std::ifstream in(base);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  text += "\n[motion]\ntype = \"prescribed\"\n[[motion.component]]\nbody = \"upper\"\ntype = \"table\"\nfile = \"" +
          upper.string() + "\"\n[[motion.component]]\nbody = \"lower\"\ntype = \"table\"\nfile = \"" + lower.string() +
          "\"\n";
  const std::vector<std::string> o = {"solver.end_time_s=1.0", "solver.spin_up_s=0.5"};
  const fs::path moving = out("two_tables"), fixed = out("two_tables_fixed");
  const Json j = run_case_file(write_case("two_tables", text), moving, {.overrides = o, .quiet = true});
  run_case_file(base, fixed, {.overrides = o, .quiet = true});
  ASSERT_EQ(j["status"], "ok");
  EXPECT_EQ(j["overset"]["motion"], "prescribed");
  const CsvTable m = read_csv(moving / "timeseries" / "motion.csv");
  ASSERT_EQ(m.rows(), 20u);
  for (std::size_t r = 0; r < m.rows(); ++r) {
    const double tr = m.column("time_s")[r];
    const std::size_t k = std::size_t(std::floor(tr / 0.025 + 1e-9));
    const double w = (tr - t[k]) / 0.025;
    auto lerp = [&](const std::vector<double>& v) { return k + 1 < v.size() ? (1 - w) * v[k] + w * v[k + 1] : v[k]; };
    EXPECT_NEAR(m.column("y_upper_m")[r], lerp(yu), 1e-14) << "t = " << tr;
    EXPECT_EQ(m.column("x_upper_m")[r], 0.0);
    EXPECT_NEAR(m.column("x_lower_m")[r], lerp(xl), 1e-14);
    EXPECT_NEAR(m.column("y_lower_m")[r], lerp(yl), 1e-14);
    EXPECT_NEAR(m.column("v_lower_mps")[r], lerp(vl), 1e-13);
  }
  const CsvTable fm = read_csv(moving / "timeseries" / "forces.csv"), ff = read_csv(fixed / "timeseries" / "forces.csv");
  EXPECT_GT(std::abs(fm.column("Fy_lower_N_per_m").back() - ff.column("Fy_lower_N_per_m").back()), 1e-3);
  // a restart continues the two tables from the checkpoint's time
  const Json jr = run_case_file(write_case("two_tables", text), moving,
                                {.overrides = {"solver.end_time_s=1.0", "solver.spin_up_s=0.5", "output.restart=latest"},
                                 .quiet = true});
  EXPECT_EQ(jr["timing"]["steps"].get<long>(), 0);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"motion.component[1].body=\"upper\"", "motion.component[1].body = \"upper\": another [[motion.component]] moves"},
      {"motion.component[0].body=\"middle\"", "motion.component[0].body = \"middle\": expected the name of a"},
      {"motion.component[0].type=\"spring\"", "motion.component[0].type = \"spring\": expected one of"},
      {"solver.end_time_s=2.0", "solver.end_time_s = 2.0: expected a last step (2 s) at most at 1 s, where the table of "
                                "motion.component[0].file"},
      // 0.99 s is 16.5 steps of 0.06 s: the run's last step, the 17th, is at 1.02 s, past the tables
      {"solver.time_step_s=0.06", "solver.end_time_s = 1.0: expected a last step (1.02 s) at most at 1 s"},
  };
  for (const auto& [override, message] : bad) {
    try {
      std::vector<std::string> ob = o;
      ob.push_back(override);
      run_case_file(write_case("two_tables", text), out("two_tables_bad"), {.overrides = ob, .quiet = true});
      ADD_FAILURE() << override;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

// A moving overset run writes the composite raster (RUN/sampled/*.vti, sampled.pvd) at its own
// cadence and snapshots with their geometry and poses: the bodies' points are masked where
// the bodies stand at that step, the flow points hold finite values, and the snapshot index
// lists each component's pose as the motion table put it.
TEST(RunHifi, WritesCompositeSampledFieldsAndSnapshotGeometry) {
  const fs::path file = fs::path(PANTO_SOURCE_DIR) / "tests/data/two_cylinders_overset.toml";
  const fs::path dir = out("sampled");
  const Json j = run_case_file(file, dir,
                               {.overrides = {"solver.end_time_s=0.5", "solver.spin_up_s=0.25", "motion.type=\"harmonic\"",
                                              "motion.body=\"upper\"", "motion.amplitude_m=[0.0, 0.2]", "motion.frequency_Hz=1.0",
                                              "output.sampled_every=5", "output.sampled_window_m=[-2.0, 4.0, -3.0, 3.0]",
                                              "output.sampled_points=[60, 60]", "output.snapshots_every=5"},
                                .quiet = true});
  ASSERT_EQ(j["status"], "ok");
  EXPECT_TRUE(fs::exists(dir / "sampled" / "sampled.pvd"));
  const hifi::SampledFrame f = hifi::read_sampled_frame(dir / "sampled" / "sampled_00000010.vti");
  EXPECT_EQ(f.step, 10);
  EXPECT_NEAR(f.time_s, 0.5, 1e-12);
  ASSERT_EQ(f.mask.size(), 3600u);
  // the upper cylinder's centre at t = 0.5 s: (0, 1.2 + 0.2 sin(π)) = (0, 1.2)
  const hifi::RasterSpec& r = f.spec;
  auto at = [&](double x, double y) { return r.index(int((x - r.x0_m) / r.dx_m()), int((y - r.y0_m) / r.dy_m())); };
  EXPECT_EQ(f.mask[std::size_t(at(0.0, 1.2))], hifi::SampleMask::body);
  EXPECT_EQ(f.mask[std::size_t(at(0.0, -1.2))], hifi::SampleMask::body);
  EXPECT_EQ(f.mask[std::size_t(at(3.0, 0.0))], hifi::SampleMask::flow);
  const hifi::SampledField* u = f.field("u_mps");
  ASSERT_NE(u, nullptr);
  EXPECT_GT(u->values[std::size_t(at(3.0, 0.0))], 0.1);  // the wake still flows downstream
  const hifi::SnapshotIndex s = hifi::read_snapshot_index(dir / "snapshots");
  ASSERT_EQ(s.snapshots.size(), 2u);
  ASSERT_EQ(s.components.size(), 3u);  // background, upper, lower
  EXPECT_NEAR(s.snapshots[0].poses[1].translation_m.y(), 0.2 * std::sin(2 * kPi * 0.25), 1e-12);
  EXPECT_EQ(s.snapshots[0].poses[2].translation_m.y(), 0.0);
  EXPECT_EQ(s.n_cells, j["grid"]["cells"].get<int>());
}

// Each (override, message): running `file` with the override is refused with an InputError
// whose text contains the message.
void expect_input_errors(const fs::path& file, const std::vector<std::pair<std::string, std::string>>& cases,
                         const std::string& run_name) {
  for (const auto& [override, message] : cases) {
    try {
      run_case_file(file, out(run_name), {.overrides = {override}, .quiet = true});
      ADD_FAILURE() << override;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

TEST(RunHifi, BadComponentInputNamesTheField) {
  const fs::path file = fs::path(PANTO_SOURCE_DIR) / "tests/data/two_cylinders_overset.toml";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"grid.component[1].name=\"upper\"", "grid.component[1].name = \"upper\": another [[grid.component]] has the name"},
      {"motion.body=\"middle\"", "motion.body = \"middle\": expected the name of a [[grid.component]]"},
      {"grid.size_m=1.0", "grid.size_m = 1.0: with [[grid.component]] sections each body's grid is given in its own"},
  };
  expect_input_errors(file, cases, "bad_component");
}

// The pcs pantograph drives the strip and pan-head grids (motion.type = "pantograph"): the
// sectional lifts times the spans load its masses, the masses' displacements move the grids,
// and the contact force answers the change of the total lift since the hold, quasi-statically
// F_c ≈ F_target + Δ(ΣL) (the static balance F_c = F_t + ΣL − K₁x₁, K₁x₁ changing by ~2 N).
TEST(RunHifi, PantographDrivesTheStripAndPanHeadGrids) {
  const fs::path dir = out("pantograph");
  const Json j = run_case_file(fs::path(PANTO_SOURCE_DIR) / "tests/data/pantograph_overset.toml", dir, {.quiet = true});
  ASSERT_EQ(j["status"], "ok");
  const Json& p = j["pantograph"];
  ASSERT_GT(p["samples"].get<int>(), 16);
  EXPECT_EQ(j["contact_force"]["loss_of_contact_percent"].get<double>(), 0.0);
  const CsvTable m = read_csv(dir / "timeseries" / "motion.csv");
  const CsvTable pc = read_csv(dir / "timeseries" / "pantograph.csv");
  ASSERT_EQ(m.rows(), pc.rows());
  EXPECT_GE(m.column("time_s")[0], 1.0);  // held until motion.start_s
  for (std::size_t r = 0; r < m.rows(); ++r) {
    EXPECT_NEAR(pc.column("lift_strip_N")[r], 1.2 * m.column("Fy_strip_N_per_m")[r], 1e-9);
    EXPECT_NEAR(pc.column("lift_head_N")[r], 1.94 * m.column("Fy_head_N_per_m")[r], 1e-9);
    EXPECT_EQ(pc.column("y_strip_m")[r], m.column("y_strip_m")[r]);
    EXPECT_NEAR(pc.column("gap_m")[r], m.column("y_strip_m")[r] - m.column("y_head_m")[r], 1e-15);
  }
  EXPECT_GT(p["strip_displacement_std_m"].get<double>(), 1e-4);  // the grids moved
  // the load path
  const CsvTable f = read_csv(dir / "timeseries" / "forces.csv");
  double hold = 0;
  int n = 0;
  for (std::size_t r = 0; r < f.rows(); ++r)
    if (f.column("time_s")[r] >= 0.5 - 1e-9 && f.column("time_s")[r] <= 1.0 + 1e-9) {
      hold += 1.2 * f.column("Fy_strip_N_per_m")[r] + 1.94 * f.column("Fy_head_N_per_m")[r];
      ++n;
    }
  hold /= n;
  const double coupled = p["strip_lift_mean_N"].get<double>() + p["pan_head_lift_mean_N"].get<double>();
  const double target = 0.00097 * 3.6 * 3.6 + 70;  // EN 50367 at the run's 3.6 km/h
  EXPECT_GT(std::abs(coupled - hold), 5.0);         // the lift did change
  EXPECT_NEAR(j["contact_force"]["mean_N"].get<double>(), target + (coupled - hold), 3.0);
}

TEST(RunHifi, BadPantographInputNamesTheField) {
  const fs::path file = fs::path(PANTO_SOURCE_DIR) / "tests/data/pantograph_overset.toml";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"motion.bodies=[\"strip\", \"frame\"]", "\"frame\" is not the name of a [[grid.component]]"},
      {"run.time_step_s=0.0078125", "run.time_step_s = 0.0078125: expected solver.time_step_s / run.substeps = 0.005 s"},
      {"run.speed_kmh=300", "run.speed_kmh = 300: expected the flow's speed, 3.6 km/h"},
  };
  expect_input_errors(file, cases, "bad_pantograph");
}

}  // namespace
}  // namespace panto::app
