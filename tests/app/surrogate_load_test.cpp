// [aero] model = "surrogate" in a pcs case: the rom model bound to the pantograph's masses by
// the case's [aero] keys (app/surrogate_load.h).
#include "app/run_case.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/error.h"
#include "rom/surrogate_model.h"
#include "tests/rom/test_models.h"

namespace panto::app {
namespace {
namespace fs = std::filesystem;

std::string file_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// The two-body test model (strip heave and velocity in, strip and support lift out) on the
// Table 1 pantograph at 300 km/h, over one period of its catenary.
std::string surrogate_case(const fs::path& model, const std::string& more = "") {
  return "[case]\nname = \"surrogate\"\n[pantograph]\npreset = \"li2025_table1\"\n[catenary]\nk0_from = \"midspan_string\"\n"
         "[run]\nspeed_kmh = 300\nevaluation = 1\n[aero]\nmodel = \"surrogate\"\nsurrogate = \"" + model.string() +
         "\"\n" + more +
         "[[aero.input]]\nmass = \"contact_strip\"\n[[aero.input]]\nquantity = \"velocity\"\nmass = \"contact_strip\"\n"
         "[[aero.output]]\nmass = \"contact_strip\"\nspan_m = 1.2\n[[aero.output]]\nmass = \"pan_head\"\nspan_m = 1.94\n";
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("panto_surrogate_test_" + name + ".toml");
  std::ofstream(p) << text;
  return p;
}

fs::path run_dir(const std::string& name) { return fs::temp_directory_path() / ("panto_surrogate_test_" + name); }

fs::path out(const std::string& name) {
  fs::remove_all(run_dir(name));
  return run_dir(name);
}

TEST(SurrogateLoad, RunsAPcsCaseAndTheSameSeedGivesTheSameRun) {
  const fs::path model = fs::temp_directory_path() / "panto_surrogate_test_model";
  fs::remove_all(model);
  rom::write_surrogate(model, rom::testing::two_body_model());
  const Json a = run_case_file(write("a", surrogate_case(model, "seed = 7\n")), out("a"), {.quiet = true});
  const Json b = run_case_file(write("b", surrogate_case(model, "seed = 7\n")), out("b"), {.quiet = true});
  const Json c = run_case_file(write("c", surrogate_case(model, "seed = 8\n")), out("c"), {.quiet = true});
  const Json d = run_case_file(write("d", surrogate_case(model, "noise = false\n")), out("d"), {.quiet = true});
  ASSERT_EQ(a["status"], "ok");
  EXPECT_TRUE(file_text(run_dir("a") / "timeseries" / "pcs.csv") == file_text(run_dir("b") / "timeseries" / "pcs.csv"));
  EXPECT_FALSE(file_text(run_dir("a") / "timeseries" / "pcs.csv") == file_text(run_dir("c") / "timeseries" / "pcs.csv"));
  // the two lifts load the strip and the pan head only; the noise has zero mean and adds to σ
  EXPECT_EQ(a["masses"]["lower_arm"]["aero_mean_N"].get<double>(), 0.0);
  EXPECT_EQ(a["masses"]["upper_frame"]["aero_mean_N"].get<double>(), 0.0);
  EXPECT_GT(d["masses"]["pan_head"]["aero_mean_N"].get<double>(), 0.0);
  EXPECT_NEAR(a["masses"]["contact_strip"]["aero_mean_N"].get<double>(),
              d["masses"]["contact_strip"]["aero_mean_N"].get<double>(), 2.0);
  EXPECT_GT(a["masses"]["contact_strip"]["aero_std_N"].get<double>(), d["masses"]["contact_strip"]["aero_std_N"].get<double>());
}

TEST(SurrogateLoad, BadBindingNamesTheField) {
  const fs::path model = fs::temp_directory_path() / "panto_surrogate_test_model_bad";
  fs::remove_all(model);
  rom::write_surrogate(model, rom::testing::two_body_model());
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"aero.input[0].mass=\"strip\"", "aero.input[0].mass = \"strip\": one of the pantograph's masses: \"lower_arm\""},
      {"aero.output[1].span_m=0", "aero.output[1].span_m = 0: must be > 0"},
      {"aero.surrogate=\"no_such_model\"", "no_such_model"},
  };
  for (const auto& [override, message] : cases) {
    try {
      run_case_file(write("bad", surrogate_case(model)), out("bad"), {.overrides = {override}, .quiet = true});
      ADD_FAILURE() << override;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
  std::string one_input = surrogate_case(model);
  one_input.erase(one_input.find("[[aero.input]]\nquantity"), std::string("[[aero.input]]\nquantity = \"velocity\"\nmass = \"contact_strip\"\n").size());
  EXPECT_THROW(run_case_file(write("bad_count", one_input), out("bad_count"), {.quiet = true}), InputError);
}

}  // namespace
}  // namespace panto::app
