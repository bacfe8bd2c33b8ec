#include "core/csv.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace panto {
namespace {

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("panto_csv_test_" + name);
}

TEST(Csv, RoundTripIsExact) {
  CsvTable t;
  t.metadata = {{"source", "test"}};
  t.add_column("time_s", {0.0, 0.1, 1.0 / 3.0});
  t.add_column("force_N", {157.3, -1e-300, 2.5e10});
  write_csv(temp("rt.csv"), t);
  const CsvTable r = read_csv(temp("rt.csv"));
  ASSERT_EQ(r.names, t.names);
  ASSERT_EQ(r.metadata, t.metadata);
  for (std::size_t j = 0; j < 2; ++j)
    for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(r.columns[j][i], t.columns[j][i]);
}

TEST(Csv, BadNumberNamesLineAndColumn) {
  std::ofstream(temp("bad.csv")) << "time_s,lift_N\n0,1\n0.1,abc\n";
  try {
    read_csv(temp("bad.csv"));
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(":3: column 'lift_N' = 'abc': expected a number"), std::string::npos) << m;
  }
}

TEST(Csv, MissingColumnListsColumns) {
  std::ofstream(temp("cols.csv")) << "time_s,lift_N\n0,1\n";
  const CsvTable t = read_csv(temp("cols.csv"));
  try {
    t.column("drag_N");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("time_s, lift_N"), std::string::npos);
  }
}

}  // namespace
}  // namespace panto
