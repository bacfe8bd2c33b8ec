// A seeded fuzz of the case reader: thousands of mutations of every study's case file
// (deleted lines, swapped values, random bytes, huge and tiny numbers, NaN and inf) through the
// parser and the validation `panto run` does before it writes anything (docs/VALIDATION.md
// has the counts). None may crash or
// escape as anything but an InputError of one line (exit 2 on the command line; a file the
// mutation named and that does not exist is one too).
#include "app/run_case.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <typeinfo>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"

namespace panto::app {
namespace {
namespace fs = std::filesystem;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// The value part of "key = value" lines (comments left), or npos.
std::size_t value_start(const std::string& line) {
  if (line.empty() || line[0] == '#' || line[0] == '[') return std::string::npos;
  const auto eq = line.find('=');
  return eq == std::string::npos ? eq : eq + 1;
}

std::string mutate(const std::string& text, std::mt19937_64& rng) {
  std::vector<std::string> lines = lines_of(text);
  if (lines.empty()) return text;
  auto pick = [&](std::size_t n) { return std::size_t(std::uniform_int_distribution<std::size_t>(0, n - 1)(rng)); };
  static const std::vector<std::string> values = {"nan", "inf", "-inf", "1e308", "-1e308", "1e-308", "0", "-1", "1e9",
                                                  "\"\"", "[]", "[1e300, -1e300]", "true", "\"x\"", "[nan]", "{}"};
  const int kind = int(pick(5));
  std::size_t i = pick(lines.size());
  switch (kind) {
    case 0:  // delete a line
      lines.erase(lines.begin() + long(i));
      break;
    case 1: {  // swap the values of two lines
      const std::size_t j = pick(lines.size());
      const auto a = value_start(lines[i]), b = value_start(lines[j]);
      if (a != std::string::npos && b != std::string::npos) {
        const std::string va = lines[i].substr(a), vb = lines[j].substr(b);
        lines[i] = lines[i].substr(0, a) + vb;
        lines[j] = lines[j].substr(0, b) + va;
      }
      break;
    }
    case 2: {  // random bytes in a line
      std::string& l = lines[i];
      const int n = 1 + int(pick(4));
      for (int k = 0; k < n; ++k) {
        const char c = char(std::uniform_int_distribution<int>(1, 255)(rng));
        l.insert(l.empty() ? 0 : pick(l.size() + 1), 1, c);
      }
      break;
    }
    default: {  // a huge, tiny, non-finite or ill-typed value
      for (int tries = 0; tries < 20 && value_start(lines[i]) == std::string::npos; ++tries) i = pick(lines.size());
      const auto a = value_start(lines[i]);
      if (a != std::string::npos) lines[i] = lines[i].substr(0, a) + " " + values[pick(values.size())];
      break;
    }
  }
  return join(lines);
}

TEST(CaseFuzz, MutatedStudyCasesAreRejectedInOneLineOrAccepted) {
  std::vector<fs::path> cases;
  for (const auto& d : fs::directory_iterator(fs::path(PANTO_SOURCE_DIR) / "studies"))
    if (d.is_directory())
      for (const auto& f : fs::directory_iterator(d.path()))
        if (f.path().extension() == ".toml" && f.path().filename().string().rfind("surrogate", 0) != 0) cases.push_back(f.path());
  std::sort(cases.begin(), cases.end());
  ASSERT_GT(cases.size(), 15u);
  std::mt19937_64 rng(20261224);
  constexpr int kPerCase = 120;
  long tried = 0, rejected = 0, io = 0;
  for (const auto& c : cases) {
    std::ifstream in(c);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    // the mutated file sits in a scratch copy of the study's own files, so relative paths
    // (motion tables) resolve and nothing is written into the source tree
    const fs::path scratch = fs::temp_directory_path() / "panto_case_fuzz" / c.parent_path().filename();
    fs::create_directories(scratch);
    for (const auto& f : fs::directory_iterator(c.parent_path()))
      if (f.is_regular_file() && f.path().extension() != ".toml")
        fs::copy_file(f.path(), scratch / f.path().filename(), fs::copy_options::skip_existing);
    const fs::path mutated = scratch / c.filename();
    for (int k = 0; k < kPerCase; ++k) {
      std::ofstream(mutated, std::ios::binary) << mutate(text, rng);
      ++tried;
      try {
        validate_case_file(mutated);
      } catch (const InputError& e) {
        ++rejected;
        const std::string m = e.what();
        EXPECT_EQ(m.find('\n'), std::string::npos) << c.filename() << " mutation " << k << ": " << m;
        EXPECT_FALSE(m.empty());
      } catch (const IoError&) {
        ++io;  // a file the mutated case names does not exist
      } catch (const std::exception& e) {
        ADD_FAILURE() << c.filename() << " mutation " << k << ": escaped as " << typeid(e).name() << ": " << e.what();
      }
    }
    fs::remove(mutated);
  }
  std::printf("case fuzz: %ld mutated case files tried, %ld rejected (InputError), %ld missing files (IoError), %ld accepted\n",
              tried, rejected, io, tried - rejected - io);
  EXPECT_GT(rejected, tried / 3);
}

}  // namespace
}  // namespace panto::app
