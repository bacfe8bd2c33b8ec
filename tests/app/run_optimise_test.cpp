#include "app/run_optimise.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "app/run_case.h"
#include "core/csv.h"
#include "core/interrupt.h"
#include "core/json.h"

namespace panto::app {
namespace {
namespace fs = std::filesystem;

const fs::path kStudy = fs::path(PANTO_SOURCE_DIR) / "studies" / "design_450kmh" / "case.toml";

fs::path out(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("panto_optimise_" + name);
  fs::remove_all(p);
  return p;
}

Json read_json(const fs::path& p) {
  std::ifstream in(p);
  return Json::parse(in);
}

int csv_rows(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  int n = 0;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') ++n;
  return n - 1;  // the header
}

// studies/design_450kmh in a short form (fewer evaluations): the files of an optimise run, the
// optimum never worse than the baseline, and the baseline's full pcs run under points/000 the
// same run as the optimiser's baseline evaluation (one code path: the same σ to the last bit).
TEST(RunOptimise, Design450kmhShortForm) {
  const fs::path dir = out("short");
  const Json j = run_case_file(kStudy, dir, {.overrides = {"design.global_maxeval=30", "design.local_maxeval=20"},
                                             .quiet = true});
  const Json& d = j["design"];
  EXPECT_EQ(d["global"]["algorithm"], "GN_DIRECT_L");
  EXPECT_EQ(d["local"]["algorithm"], "LN_COBYLA");
  EXPECT_EQ(d["global"]["result"], "MAXEVAL_REACHED");
  const double base = d["baseline"]["objective"].get<double>(), best = d["optimum"]["objective"].get<double>();
  EXPECT_LE(best, base);
  EXPECT_GE(d["improvement_percent"].get<double>(), 0.0);
  EXPECT_EQ(d["evaluations"].get<int>(), 1 + d["global"]["evaluations"].get<int>() + d["local"]["evaluations"].get<int>());
  EXPECT_EQ(d["sensitivity"]["d_ln_objective_d_ln_x"].size(), 4u);
  // every evaluation and the 2 × 4 sensitivity points
  EXPECT_EQ(csv_rows(dir / "optimisation.csv"), d["evaluations"].get<int>() + 8);
  const Json p0 = read_json(dir / "points" / "000" / "summary.json");
  const Json p1 = read_json(dir / "points" / "001" / "summary.json");
  EXPECT_EQ(p0["contact_force_filtered"]["std_N"].get<double>(), d["baseline"]["outputs"]["std_N@450kmh"].get<double>());
  EXPECT_EQ(p1["contact_force_filtered"]["std_N"].get<double>(), d["optimum"]["outputs"]["std_N@450kmh"].get<double>());
  EXPECT_EQ(p1["parameters"], d["optimum"]["variables"]);
  EXPECT_TRUE(fs::exists(dir / "case.resolved.toml"));
}

// A stop request (Ctrl-C) ends the optimisation with what it had written: summary.json says
// interrupted, optimisation.csv holds the evaluations made.
TEST(RunOptimise, AStopRequestWritesTheBestPointSoFar) {
  const fs::path dir = out("stop");
  request_interrupt(2);
  EXPECT_THROW(run_case_file(kStudy, dir, {.quiet = true}), Interrupted);
  clear_interrupt();
  const Json j = read_json(dir / "summary.json");
  EXPECT_EQ(j["status"], "interrupted");
  EXPECT_EQ(j["design"]["result"], "FORCED_STOP");
  EXPECT_TRUE(fs::exists(dir / "optimisation.csv"));
}

}  // namespace
}  // namespace panto::app
