#include "core/config.h"

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "core/error.h"

namespace panto {
namespace {

enum class Model { kNone, kTable };
constexpr std::array<std::string_view, 2> enum_names(Model) { return {"none", "table"}; }

// The keys these tests read: a table of their own, not the case files' (core/case_keys.h).
const KeyTable& test_keys() {
  static const std::vector<KeySpec> keys = {
      KeySpec::table("run").doc("the run"),
      KeySpec::number("run.speed_kmh", "km/h").def(250).in(Range::positive()).doc("speed").source("test"),
      KeySpec::number("run.time_step_s", "s").def(1e-4).in(Range::positive()).doc("step").source("test"),
      KeySpec::integer("run.substeps").def(1).in(1, 10).doc("substeps").source("test"),
      KeySpec::boolean("run.repeat").def(true).doc("repeat").source("test"),
      KeySpec::number("run.start_s", "s").derived("half the speed").doc("start").source("test"),
      KeySpec::table("p").doc("a pantograph"),
      KeySpec::numbers("p.masses_kg", "kg").derived("the preset's").in(Range::positive()).doc("masses").source("test"),
      KeySpec::numbers("p.m").required().doc("m").source("test"),
      KeySpec::numbers("p.centre_m", "m", 2, "expected [x, y] in m").def(std::vector<double>{0.0, 0.0})
          .doc("centre").source("test"),
      KeySpec::table("a").doc("aero"),
      KeySpec::choice<Model>("a.model").def(Model::kNone).doc("model").source("test"),
      KeySpec::choice("a.mode", {"grid", "zip"}).def("grid").doc("mode").source("test"),
      KeySpec::table("case").doc("the case"),
      KeySpec::string("case.name").required().doc("name").source("test"),
      KeySpec::table("x").doc("x"),
      KeySpec::number("x.v").required().doc("v").source("test"),
      KeySpec::tables("c").doc("components"),
      KeySpec::string("c[].name").required().doc("name").source("test"),
      KeySpec::table("b").doc("boundaries"),
      KeySpec::table("b.<patch>").doc("one patch"),
      KeySpec::choice("b.<patch>.type", {"wall", "inlet"}).def("wall").doc("type").source("test"),
  };
  static const KeyTable table = [] {
    KeyTable t;
    t.add(keys, 0);
    return t;
  }();
  return table;
}

Config parse(const std::string& text) { return Config::from_string(text, "case.toml", test_keys()); }

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Config, ReadsTypedValuesAndRecordsDefaults) {
  Config c = parse("[run]\nspeed_kmh = 300\n");
  ConfigSection run = c.root().section("run");
  EXPECT_EQ(run.number("speed_kmh"), 300);
  EXPECT_EQ(run.number("time_step_s"), 1e-4);  // the table's default
  EXPECT_EQ(run.integer("substeps"), 1);
  EXPECT_TRUE(run.boolean("repeat"));
  EXPECT_EQ(run.number("start_s", 150.0), 150.0);  // derived by the reader
  c.check_all_keys_used();
  const std::string resolved = c.resolved_toml();
  EXPECT_NE(resolved.find("time_step_s = 0.0001"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("substeps = 1"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("start_s = 150.0"), std::string::npos) << resolved;
}

TEST(Config, ReadingAKeyTheTableDoesNotHoldIsAnInternalError) {
  Config c = parse("[run]\nspeed_kmh = 300\n");
  ConfigSection run = c.root().section("run");
  EXPECT_THROW(run.number("speeed_kmh"), InternalError);
  EXPECT_THROW(run.has("speeed_kmh"), InternalError);
  EXPECT_THROW(c.root().section("runn"), InternalError);
  EXPECT_THROW(run.string("speed_kmh"), InternalError);             // a number in the table
  EXPECT_THROW(run.number("speed_kmh", 300.0), InternalError);      // its default is the table's
  EXPECT_THROW(run.number("start_s"), InternalError);               // absent, derived: the reader passes it
  EXPECT_THROW(run.optional_number("time_step_s"), InternalError);  // has a default: never absent
}

TEST(Config, CallSitesThatRepeatTheTableMustAgreeWithIt) {
  Config c = parse("");
  ConfigSection a = c.root().section("a"), run = c.root().section("run");
  EXPECT_EQ(a.string("mode", "grid", {"grid", "zip"}), "grid");
  EXPECT_EQ(run.integer("substeps", 1, 1, 10), 1);
  EXPECT_THROW(a.string("mode", "zip", {"grid", "zip"}), InternalError);
  EXPECT_THROW(a.string("mode", "grid", {"grid"}), InternalError);
  EXPECT_THROW(run.integer("substeps", 1, 1, 100), InternalError);
}

TEST(Config, RequiredKeyIsNamed) {
  Config c = parse("[x]\n");
  const std::string msg = error_of([&] { c.root().section("x").number("v"); });
  EXPECT_NE(msg.find("x.v = (missing): required, expected a number (must be a finite number)"), std::string::npos)
      << msg;
}

TEST(Config, ChoiceReadsAsItsEnum) {
  Config c = parse("[a]\nmodel = \"table\"\n");
  EXPECT_EQ(c.root().section("a").choice<Model>("model"), Model::kTable);
  EXPECT_EQ(to_string(Model::kTable), "table");
  Config d = parse("");
  EXPECT_EQ(d.root().section("a").choice<Model>("model"), Model::kNone);
  EXPECT_THROW(d.root().section("a").choice<Model>("mode"), InternalError);  // not Model's names
}

TEST(Config, ArrayLengthComesFromTheTable) {
  Config c = parse("[p]\ncentre_m = [1.0, 2.0, 3.0]\n");
  const std::string msg = error_of([&] { c.root().section("p").numbers("centre_m"); });
  EXPECT_NE(msg.find("p.centre_m = [ 1.0, 2.0, 3.0 ]: expected [x, y] in m"), std::string::npos) << msg;
}

TEST(Config, PatternsCoverArraysOfTablesAndNamedTables) {
  Config c = parse("[[c]]\nname = \"one\"\n[[c]]\nname = \"two\"\n[b.inlet]\ntype = \"inlet\"\n[b.top]\n");
  const auto cs = c.root().sections("c");
  ASSERT_EQ(cs.size(), 2u);
  EXPECT_EQ(cs[1].string("name"), "two");
  EXPECT_EQ(cs[0].string("name"), "one");
  ConfigSection b = c.root().section("b");
  EXPECT_EQ(b.section("inlet").string("type"), "inlet");
  EXPECT_EQ(b.section("top").string("type"), "wall");
  c.check_all_keys_used();
}

TEST(Config, UnknownKeyNamesKeyAndPosition) {
  Config c = parse("[run]\nspeed_kmh = 300\nspeeed = 1\n");
  c.root().section("run").number("speed_kmh");
  const std::string msg = error_of([&] { c.check_all_keys_used(); });
  EXPECT_NE(msg.find("case.toml:3:1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'run.speeed'"), std::string::npos) << msg;
}

TEST(Config, RangeErrorNamesFieldValueAndRange) {
  Config c = parse("[run]\ntime_step_s = 0\n");
  const std::string msg = error_of([&] { c.root().section("run").number("time_step_s"); });
  EXPECT_NE(msg.find("run.time_step_s = 0: must be > 0"), std::string::npos) << msg;
}

TEST(Config, ArrayElementErrorNamesIndex) {
  Config c = parse("[p]\nmasses_kg = [1.0, 2.0, -1]\n");
  const std::string msg = error_of([&] { c.root().section("p").optional_numbers("masses_kg"); });
  EXPECT_NE(msg.find("p.masses_kg[2] = -1: must be > 0"), std::string::npos) << msg;
}

TEST(Config, WrongTypeIsNamed) {
  Config c = parse("[run]\nspeed_kmh = \"fast\"\n");
  const std::string msg = error_of([&] { c.root().section("run").number("speed_kmh"); });
  EXPECT_NE(msg.find("run.speed_kmh = \"fast\": expected a number, got a string"), std::string::npos)
      << msg;
}

TEST(Config, StringChoicesAreListed) {
  Config c = parse("[a]\nmodel = \"bogus\"\n");
  const std::string msg = error_of([&] { c.root().section("a").choice<Model>("model"); });
  EXPECT_NE(msg.find("expected one of \"none\", \"table\""), std::string::npos) << msg;
}

TEST(Config, OverridesSetNestedAndIndexedValues) {
  Config c = parse("[p]\nm = [1.0, 2.0]\n");
  c.apply_override("run.speed_kmh=350");
  c.apply_override("p.m[1]=5.5");
  c.apply_override("case.name=my_case");
  EXPECT_EQ(c.root().section("run").number("speed_kmh"), 350);
  EXPECT_EQ(c.root().section("p").numbers("m")[1], 5.5);
  EXPECT_EQ(c.root().section("case").string("name"), "my_case");
  EXPECT_NE(error_of([&] { c.apply_override("p.m[7]=1"); }).find("no element 7"), std::string::npos);
  EXPECT_NE(error_of([&] { c.apply_override("novalue"); }).find("expected key=value"), std::string::npos);
}

// An error about a value a --set wrote names the --set, not the case file it was not in.
TEST(Config, ErrorsAboutOverriddenValuesNameTheSet) {
  Config c = parse("[run]\nspeed_kmh = 300\n");
  c.apply_override("run.speed_kmh=abc");
  const std::string msg = error_of([&] { c.root().section("run").number("speed_kmh"); });
  EXPECT_EQ(msg.find("--set run.speed_kmh=abc: run.speed_kmh = \"abc\""), 0u) << msg;
  Config d = parse("[run]\nspeed_kmh = 300\n");
  d.apply_override("run.speedy=3");
  d.root().section("run").number("speed_kmh");
  const std::string unknown = error_of([&] { d.check_all_keys_used(); });
  EXPECT_EQ(unknown.find("--set run.speedy=3: unknown key 'run.speedy'"), 0u) << unknown;
  EXPECT_NE(error_of([&] { c.apply_override("novalue"); }).find("e.g. --set run.speed_kmh=350"), std::string::npos);
}

// An empty case file (or one of comments alone) and a directory are refused by name.
TEST(Config, AnEmptyFileOrADirectoryIsNotACase) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "panto_config_test_empty";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "empty.toml") << "# nothing but a comment\n";
  const std::string empty = error_of([&] { Config::from_file(dir / "empty.toml", test_keys()); });
  EXPECT_NE(empty.find("empty.toml': at least one section"), std::string::npos) << empty;
  const std::string directory = error_of([&] { Config::from_file(dir, test_keys()); });
  EXPECT_NE(directory.find("a TOML file, not a directory"), std::string::npos) << directory;
}

TEST(Config, SyntaxErrorHasPosition) {
  const std::string msg = error_of([] { Config::from_string("[run\n", "case.toml"); });
  EXPECT_NE(msg.find("case.toml:1:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("TOML syntax error"), std::string::npos) << msg;
}

TEST(Config, CloneIsDeep) {
  Config a = parse("[x]\nv = 1\n");
  Config b = a.clone();
  b.set("x.v", "2");
  EXPECT_EQ(a.root().section("x").number("v"), 1);
  EXPECT_EQ(b.root().section("x").number("v"), 2);
}

}  // namespace
}  // namespace panto
