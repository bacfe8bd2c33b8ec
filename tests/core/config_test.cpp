#include "core/config.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace panto {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Config, ReadsTypedValuesAndRecordsDefaults) {
  Config c = Config::from_string("[run]\nspeed_kmh = 300\n", "case.toml");
  ConfigSection run = c.root().section("run");
  EXPECT_EQ(run.number("speed_kmh", 250, Range::positive()), 300);
  EXPECT_EQ(run.number("time_step_s", 1e-4, Range::positive()), 1e-4);  // default
  c.check_all_keys_used();
  const std::string resolved = c.resolved_toml();
  EXPECT_NE(resolved.find("time_step_s"), std::string::npos) << resolved;
}

TEST(Config, UnknownKeyNamesKeyAndPosition) {
  Config c = Config::from_string("[run]\nspeed_kmh = 300\nspeeed = 1\n", "case.toml");
  c.root().section("run").number("speed_kmh", 250);
  const std::string msg = error_of([&] { c.check_all_keys_used(); });
  EXPECT_NE(msg.find("case.toml:3:1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'run.speeed'"), std::string::npos) << msg;
}

TEST(Config, RangeErrorNamesFieldValueAndRange) {
  Config c = Config::from_string("[run]\ntime_step_s = 0\n", "case.toml");
  const std::string msg =
      error_of([&] { c.root().section("run").number("time_step_s", 1e-4, Range::positive()); });
  EXPECT_NE(msg.find("run.time_step_s = 0: must be > 0"), std::string::npos) << msg;
}

TEST(Config, ArrayElementErrorNamesIndex) {
  Config c = Config::from_string("[p]\nmasses_kg = [1.0, 2.0, -1]\n", "case.toml");
  const std::string msg =
      error_of([&] { c.root().section("p").optional_numbers("masses_kg", Range::positive()); });
  EXPECT_NE(msg.find("p.masses_kg[2] = -1: must be > 0"), std::string::npos) << msg;
}

TEST(Config, WrongTypeIsNamed) {
  Config c = Config::from_string("[run]\nspeed_kmh = \"fast\"\n", "case.toml");
  const std::string msg = error_of([&] { c.root().section("run").number("speed_kmh", 300); });
  EXPECT_NE(msg.find("run.speed_kmh = \"fast\": expected a number, got a string"), std::string::npos)
      << msg;
}

TEST(Config, StringChoicesAreListed) {
  Config c = Config::from_string("[a]\nmodel = \"bogus\"\n", "case.toml");
  const std::string msg = error_of([&] { c.root().section("a").string("model", "none", {"none", "table"}); });
  EXPECT_NE(msg.find("expected one of \"none\", \"table\""), std::string::npos) << msg;
}

TEST(Config, OverridesSetNestedAndIndexedValues) {
  Config c = Config::from_string("[p]\nm = [1.0, 2.0]\n", "case.toml");
  c.apply_override("run.speed_kmh=350");
  c.apply_override("p.m[1]=5.5");
  c.apply_override("case.name=my_case");
  EXPECT_EQ(c.root().section("run").number("speed_kmh"), 350);
  EXPECT_EQ(c.root().section("p").numbers("m")[1], 5.5);
  EXPECT_EQ(c.root().section("case").string("name"), "my_case");
  EXPECT_NE(error_of([&] { c.apply_override("p.m[7]=1"); }).find("no element 7"), std::string::npos);
  EXPECT_NE(error_of([&] { c.apply_override("novalue"); }).find("expected key=value"), std::string::npos);
}

TEST(Config, SyntaxErrorHasPosition) {
  const std::string msg = error_of([] { Config::from_string("[run\n", "case.toml"); });
  EXPECT_NE(msg.find("case.toml:1:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("TOML syntax error"), std::string::npos) << msg;
}

TEST(Config, CloneIsDeep) {
  Config a = Config::from_string("[x]\nv = 1\n", "case.toml");
  Config b = a.clone();
  b.set("x.v", "2");
  EXPECT_EQ(a.root().section("x").number("v"), 1);
  EXPECT_EQ(b.root().section("x").number("v"), 2);
}

}  // namespace
}  // namespace panto
