#include "core/case_keys.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace panto {
namespace {

const std::vector<KeySpec>& sample_keys() {
  static const std::vector<KeySpec> keys = {
      KeySpec::table("grid").doc("The grid."),
      KeySpec::number("grid.size_m", "m").def(1.0).in(Range::positive()).doc("body size").source("assumed"),
      KeySpec::tables("grid.component").doc("one body grid per table"),
      KeySpec::integer("grid.component[].cells").def(160).in(8, 100000).doc("cells").source("numerical choice"),
      KeySpec::table("boundary").doc("Boundary conditions."),
      KeySpec::table("boundary.<patch>").doc("one patch"),
      KeySpec::choice("boundary.<patch>.type", {"wall", "inlet"}).def("wall").doc("kind").source("convention"),
      KeySpec::numbers("boundary.<patch>.velocity_mps", "m/s", 2).derived("[0, 0] on a wall").doc("U").source("x"),
  };
  return keys;
}

TEST(KeyTable, FindsConcretePathsByTheirPattern) {
  KeyTable t;
  t.add(sample_keys(), 0);
  ASSERT_NE(t.find("grid.size_m"), nullptr);
  EXPECT_EQ(t.find("grid.component[3].cells")->path, "grid.component[].cells");
  EXPECT_EQ(t.find("grid.component[]")->type, KeyType::kTables);
  EXPECT_EQ(t.find("boundary.inlet.type")->path, "boundary.<patch>.type");
  EXPECT_EQ(t.find("boundary.inlet")->path, "boundary.<patch>");
  EXPECT_EQ(t.find("grid.sizee_m"), nullptr);
  EXPECT_EQ(t.find("boundary.inlet.typo"), nullptr);
  EXPECT_EQ(key_pattern("a.b[12].c[0]"), "a.b[].c[]");
}

TEST(KeyTable, AddingTheSameListTwiceIsOneAdd) {
  KeyTable t;
  t.add(sample_keys(), 0);
  t.add(sample_keys(), 0);
  EXPECT_EQ(t.size(), sample_keys().size());
}

TEST(KeyTable, RefusesEntriesThatContradictThemselves) {
  auto refuses = [](std::vector<KeySpec> keys) {
    static std::vector<std::vector<KeySpec>> kept;  // the table keeps the lists' addresses
    kept.push_back(std::move(keys));
    KeyTable t;
    EXPECT_THROW(t.add(kept.back(), 0), InternalError) << kept.back().back().path;
  };
  refuses({KeySpec::number("a.x").def(-1.0).in(Range::positive()).doc("x").source("s")});
  refuses({KeySpec::integer("a.n").def(0).in(1, 10).doc("n").source("s")});
  refuses({KeySpec::choice("a.c", {"p", "q"}).def("r").doc("c").source("s")});
  refuses({KeySpec::numbers("a.v", "", 2).def(std::vector<double>{1.0}).doc("v").source("s")});
  refuses({KeySpec::number("a.x").def(1.0).doc("x")});    // no source
  refuses({KeySpec::number("a.x").def(1.0).source("s")});  // no doc
  refuses({KeySpec::number("a.x").def(1.0).doc("x").source("s"), KeySpec::number("a.x").def(1.0).doc("x").source("s")});
}

TEST(KeySpec, DescribesItselfForTheListings) {
  const KeySpec n = KeySpec::number("run.speed_kmh", "km/h").def(300).in({0, 1000, true, false}).doc("d").source("s");
  EXPECT_EQ(n.type_text(), "number");
  EXPECT_EQ(n.default_text(), "300");
  EXPECT_EQ(n.range_text(), "(0, 1000]");
  const KeySpec v = KeySpec::numbers("a.band_Hz", "Hz", 2).def(std::vector<double>{0.5, 50}).doc("d").source("s");
  EXPECT_EQ(v.type_text(), "number[2]");
  EXPECT_EQ(v.default_text(), "[0.5, 50]");
  const KeySpec c = KeySpec::choice("a.m", {"none", "table"}).def("none").doc("d").source("s");
  EXPECT_EQ(c.default_text(), "\"none\"");
  EXPECT_EQ(c.range_text(), "\"none\", \"table\"");
  EXPECT_EQ(KeySpec::number("a.r").required("with m = \"table\"").default_text(), "required with m = \"table\"");
  EXPECT_EQ(KeySpec::number("a.d").derived("0.1 D").default_text(), "derived: 0.1 D");
  EXPECT_EQ(KeySpec::integer("a.i").in(1, 20).range_text(), "[1, 20]");
  EXPECT_EQ(n.kinds_text(), "pcs, hifi, optimise");
}

TEST(KeyTable, ListsEveryKeyGroupedBySection) {
  KeyTable t;
  t.add(sample_keys(), 0);
  const std::string md = t.markdown();
  EXPECT_NE(md.find("## [grid]"), std::string::npos) << md;
  EXPECT_NE(md.find("| `size_m` | number | m | `1` | `> 0` | pcs, hifi, optimise | body size | assumed |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `component[].cells` | integer |  | `160` | `[8, 100000]` |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `<patch>.velocity_mps` | number[2] | m/s | derived: [0, 0] on a wall |"), std::string::npos)
      << md;
  const std::string help = t.help_text();
  EXPECT_NE(help.find("[boundary]"), std::string::npos) << help;
  EXPECT_NE(help.find("  size_m = 1"), std::string::npos) << help;
  EXPECT_NE(help.find("[[grid.component]]"), std::string::npos) << help;
  EXPECT_LT(help.find("[grid]"), help.find("[boundary]"));
}

}  // namespace
}  // namespace panto
