// write_json_atomic / read_json: nlohmann's ordered_json written pretty-printed through a
// temporary file and a rename. What the tests pin down is what summaries rely on: values and
// key order come back, strings are escaped per RFC 8259, non-finite numbers become null.
#include "core/json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "core/error.h"

namespace panto {
namespace {

namespace fs = std::filesystem;

fs::path temp(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "panto_json_test";
  fs::create_directories(dir);
  return dir / name;
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Json, RoundTripKeepsValuesTypesAndKeyOrder) {
  Json j;
  j["zeta"] = 1;  // inserted first: ordered_json keeps it first
  j["alpha"] = {{"mean_N", 130.625}, {"third", 1.0 / 3.0}, {"tiny", 1e-300}, {"huge", 1.7976931348623157e308}};
  j["steps"] = 100000L;
  j["negative"] = -42;
  j["ok"] = false;
  j["nothing"] = nullptr;
  j["list"] = {0.1, 0.2, -0.0};
  j["name"] = "en50367_250kmh";
  const fs::path p = temp("round_trip.json");
  write_json_atomic(p, j);
  const Json r = read_json(p);
  EXPECT_EQ(r, j);
  EXPECT_EQ(r.begin().key(), "zeta");
  // doubles are written with enough digits to come back bit for bit
  EXPECT_EQ(r["alpha"]["third"].get<double>(), 1.0 / 3.0);
  EXPECT_EQ(r["alpha"]["huge"].get<double>(), 1.7976931348623157e308);
  EXPECT_TRUE(r["steps"].is_number_integer());
  EXPECT_TRUE(std::signbit(r["list"][2].get<double>()));
  // pretty-printed, two spaces, a final newline
  const std::string text = text_of(p);
  EXPECT_EQ(text.substr(0, 14), "{\n  \"zeta\": 1,");
  EXPECT_EQ(text.back(), '\n');
}

// RFC 8259 §7: quotation mark, reverse solidus and control characters below U+0020 are
// escaped; other UTF-8 text (σ, Δ, °) passes unchanged.
TEST(Json, StringsAreEscapedAndUtf8PassesThrough) {
  const std::string tricky = "a\"b\\c\nd\te\x01 f/g";
  const std::string unicode = "σ = 18.51 N, Δt = 1e-4 s, 20 °C";
  const Json j = {{"tricky", tricky}, {"unicode", unicode}, {"key \"quoted\"", 1}};
  const fs::path p = temp("escape.json");
  write_json_atomic(p, j);
  const std::string text = text_of(p);
  EXPECT_NE(text.find(R"("a\"b\\c\nd\te\u0001 f/g")"), std::string::npos) << text;
  EXPECT_NE(text.find("\"" + unicode + "\""), std::string::npos) << text;
  EXPECT_NE(text.find(R"("key \"quoted\"": 1)"), std::string::npos) << text;
  const Json r = read_json(p);
  EXPECT_EQ(r["tricky"].get<std::string>(), tricky);
  EXPECT_EQ(r["unicode"].get<std::string>(), unicode);
  EXPECT_EQ(r["key \"quoted\""], 1);
}

// JSON has no NaN or infinity: nlohmann's dump writes them as null, and null is what a
// reader gets back (a summary's diverged statistic reads as missing, never as a number).
TEST(Json, NonFiniteNumbersAreWrittenAsNull) {
  const Json j = {{"nan", std::nan("")},
                  {"inf", std::numeric_limits<double>::infinity()},
                  {"minus_inf", -std::numeric_limits<double>::infinity()},
                  {"finite", 1.5}};
  const fs::path p = temp("non_finite.json");
  write_json_atomic(p, j);
  EXPECT_NE(text_of(p).find("\"nan\": null"), std::string::npos);
  const Json r = read_json(p);
  EXPECT_TRUE(r["nan"].is_null());
  EXPECT_TRUE(r["inf"].is_null());
  EXPECT_TRUE(r["minus_inf"].is_null());
  EXPECT_EQ(r["finite"].get<double>(), 1.5);
}

// The write goes to PATH.tmp and is renamed over PATH: an existing file is replaced whole,
// no temporary is left behind, missing parent folders are created.
TEST(Json, WriteReplacesTheFileAndLeavesNoTemporary) {
  const fs::path dir = temp("atomic");
  fs::remove_all(dir);
  const fs::path p = dir / "deeper" / "summary.json";
  write_json_atomic(p, Json{{"status", "running"}, {"long_field", std::string(1000, 'x')}});
  write_json_atomic(p, Json{{"status", "ok"}});
  EXPECT_EQ(read_json(p), (Json{{"status", "ok"}}));
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(p.parent_path())) ++files;
  EXPECT_EQ(files, 1);
  write_text_atomic(dir / "note.txt", "two\nlines\n");
  EXPECT_EQ(text_of(dir / "note.txt"), "two\nlines\n");
}

TEST(Json, ReadErrorsNameTheFile) {
  const fs::path bad = temp("bad.json");
  std::ofstream(bad) << "{\"a\": 1,,}";
  try {
    read_json(bad);
    FAIL() << "no error for invalid JSON";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string() + ": invalid JSON"), std::string::npos) << e.what();
  }
  const fs::path missing = temp("no_such_file.json");
  fs::remove(missing);
  try {
    read_json(missing);
    FAIL() << "no error for a missing file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace panto
