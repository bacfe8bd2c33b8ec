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

// A file whose writer was killed mid-row: read_csv takes a torn row for a row (here 3 for
// 3.5) or refuses it when cells are missing; read_csv_whole_lines reads the rows before it.
TEST(Csv, TornLastRowIsLeftOutOnlyWhenAsked) {
  const auto p = std::filesystem::temp_directory_path() / "panto_csv_torn.csv";
  std::ofstream(p) << "# a: b\ntime_s,F_N\n0,1.5\n0.1,2.5\n0.2,3";
  EXPECT_EQ(read_csv(p).rows(), 3u);
  std::ofstream(p, std::ios::app) << "\n0.3";
  EXPECT_THROW(read_csv(p), InputError);
  std::ofstream(p) << "# a: b\ntime_s,F_N\n0,1.5\n0.1,2.5\n0.2,3";
  const CsvTable t = read_csv_whole_lines(p);
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.column("F_N")[1], 2.5);
  std::ofstream(p) << "time_s,F_N\n0,1.5\n";
  EXPECT_EQ(read_csv_whole_lines(p).rows(), 1u);
}

}  // namespace
}  // namespace panto
