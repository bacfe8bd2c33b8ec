// The surrogate's command line end to end on a small forced hifi run: the two Re-40 cylinders
// of tests/data/two_cylinders_overset.toml, the upper one driven by a periodic multisine, its
// lift identified from the run (`panto rom train`), shown (`rom info`) and checked against the
// run (`rom check`).
#include "app/rom_commands.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "app/run_case.h"
#include "core/csv.h"
#include "core/error.h"
#include "fit/excitation.h"
#include "fit/train_case.h"
#include "rom/surrogate_model.h"

namespace panto::app {
namespace {
namespace fs = std::filesystem;

fs::path tmp(const std::string& name) { return fs::temp_directory_path() / ("panto_rom_test_" + name); }

TEST(RomCommands, TrainInfoAndCheckOnASmallForcedRun) {
  // heave of the upper cylinder on lines 1, 3, 5 of 0.1 Hz (0.05 D each), from t = 1 s
  const fit::Multisine heave = fit::Multisine::schroeder(10.0, {1, 3, 5}, 0.05, 1.0, 0.5);
  write_csv(tmp("upper.csv"), fit::motion_table({heave}, 0.05, 31.0));
  std::ifstream in(fs::path(PANTO_SOURCE_DIR) / "tests/data/two_cylinders_overset.toml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  text += "\n[motion]\ntype = \"prescribed\"\n[[motion.component]]\nbody = \"upper\"\ntype = \"table\"\nfile = \"" +
          tmp("upper.csv").string() + "\"\n";
  std::ofstream(tmp("case.toml")) << text;
  const fs::path run = tmp("run");
  fs::remove_all(run);
  run_case_file(tmp("case.toml"), run, {.overrides = {"solver.end_time_s=31.0", "solver.spin_up_s=1.0", "output.sampled_every=4"}, .quiet = true});

  const std::string train = "[train]\nname = \"upper cylinder, Re 40\"\nsample_time_s = 0.1\nruns = [\"" + run.string() +
                            "\"]\nstart_s = 1.0\n"
                            "[[input]]\nname = \"heave_m\"\nunit = \"m\"\ncolumn = \"y_m\"\n"
                            "[[input]]\nname = \"heave_rate_mps\"\nunit = \"m/s\"\ncolumn = \"v_mps\"\n"
                            "[[output]]\nname = \"upper_lift\"\ncolumn = \"Fy_upper_N_per_m\"\n"
                            "[model]\nna = [1, 2]\nnb = [1, 2]\nnoise_order = 2\n";
  std::ofstream(tmp("train.toml")) << train;
  const fs::path model = tmp("model");
  fs::remove_all(model);
  const Json s = rom_train(tmp("train.toml"), model, true);
  EXPECT_TRUE(fs::exists(model / "surrogate.json"));
  EXPECT_TRUE(fs::exists(model / "train_summary.json"));
  // a steady Re-40 flow follows the slow heave closely: the free run explains most of the lift
  const auto fit_of = [](const Json& summary) {
    return summary["outputs"]["upper_lift"]["checks"][0]["fit_percent"].get<double>();
  };
  EXPECT_GT(fit_of(s), 80.0) << s.dump();
  const std::string info = rom_info(model);
  EXPECT_NE(info.find("output upper_lift (N/m)"), std::string::npos) << info;
  EXPECT_NE(info.find("fnv1a64:"), std::string::npos) << info;
  const Json c = rom_check(model, tmp("train.toml"), run);
  EXPECT_NEAR(c["outputs"]["upper_lift"]["fit_percent"].get<double>(), fit_of(s), 1e-6);

  // POD-ARX of the velocity on the run's composite frames (every 0.2 s): trained on 1-21 s, its
  // field error measured on the unseen 21-31 s
  const std::string pod = train + "[pod]\nruns = [\"" + run.string() + "\"]\nwindow_s = [1.0, 21.0]\nvalidation_runs = [\"" +
                          run.string() + "\"]\nvalidation_window_s = [21.0, 31.0]\nmodes = 4\nna = [1, 2]\nnb = [1, 2]\n";
  std::ofstream(tmp("pod.toml")) << pod;
  fs::remove_all(tmp("pod_model"));
  const Json sp = rom_train(tmp("pod.toml"), tmp("pod_model"), true);
  ASSERT_TRUE(sp.contains("pod")) << sp.dump();
  EXPECT_EQ(sp["pod"]["modes_kept"].get<int>(), 4);
  EXPECT_EQ(sp["pod"]["frames"].get<long>(), 101);
  const double field_error = sp["pod"]["field_error"].get<double>(), projection = sp["pod"]["projection_error"].get<double>();
  EXPECT_LE(projection, field_error + 1e-12);
  EXPECT_LT(field_error, 0.5) << sp["pod"].dump();
  const rom::SurrogateModel pm = rom::read_surrogate(tmp("pod_model"));
  ASSERT_EQ(pm.pod.size(), 1u);
  EXPECT_EQ(pm.pod[0].arx.coefficients.size(), 4u);
  EXPECT_GT(pm.pod[0].raster.nx, 0);
  // the frame set a study ships: the frames of a window, with their own index, read as the run's
  fs::remove_all(tmp("frames"));
  EXPECT_EQ(fit::copy_sampled_frames(run, tmp("frames"), 1.0, 21.0), 101u);
  const fit::SampledFrames copied = fit::load_sampled_frames(tmp("frames"), {"u_mps"});
  const fit::SampledFrames original = fit::load_sampled_frames(run, {"u_mps"}, 1.0, 1, 21.0);
  EXPECT_EQ(copied.frames(), 101);
  EXPECT_EQ(copied.snapshots, original.snapshots);
  EXPECT_THROW(fit::copy_sampled_frames(run, tmp("frames"), 40.0, 50.0), InputError);

  // a dimensionless model cannot carry it (its frames are of one speed), refused by name
  std::string pod_dimless = pod;
  pod_dimless.replace(pod_dimless.find("sample_time_s = 0.1"), 19, "form = \"dimensionless\"\nreduced_sample_time = 0.1");
  std::ofstream(tmp("pod_dimless.toml")) << pod_dimless;
  try {
    fit::TrainSpec::from_file(tmp("pod_dimless.toml"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pod.runs"), std::string::npos) << e.what();
  }

  // a thinned copy of the run (every 2nd row, the sample time's step) trains the same model
  fs::remove_all(tmp("thin"));
  EXPECT_EQ(fit::thin_run(run, tmp("thin"), 2), 310u);  // 620 steps of 0.05 s
  std::string thin = train;
  thin.replace(thin.find(run.string()), run.string().size(), tmp("thin").string());
  std::ofstream(tmp("thin.toml")) << thin;
  const Json st = rom_train(tmp("thin.toml"), tmp("thin_model"), true);
  EXPECT_NEAR(fit_of(st), fit_of(s), 2.0);

  // a column the runs do not have is refused before anything is written
  std::string bad = train;
  bad.replace(bad.find("Fy_upper_N_per_m"), 16, "Fy_middle_N_per_m");
  std::ofstream(tmp("bad.toml")) << bad;
  fs::remove_all(tmp("bad_model"));
  try {
    rom_train(tmp("bad.toml"), tmp("bad_model"), true);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Fy_middle_N_per_m"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(tmp("bad_model")));
}

}  // namespace
}  // namespace panto::app
