// The table of case-file keys: per key its dotted path, type, unit, default, range or choices,
// a one-line doc, where its value comes from, and the case kinds that read it. The readers
// (`ConfigSection::number("speed_kmh")`, ...) take type, range, choices and default from here,
// so the call sites do not repeat them; `panto run --help` and docs/case_reference.md list it.
//
// Each layer declares its keys beside its reader (pcs/case_keys.cpp, hifi/run/case_keys.cpp,
// app/case_keys.cpp) and registers them into the process-wide `case_key_table()` with a
// `KeyRegistration` defined inline in the layer's keys header, which the reader's header
// includes: whatever can read a layer's keys has registered them before `main`. [case] is
// declared here: every kind reads it.
//
// Paths: "run.speed_kmh"; "grid.component[].size_m" for a key of every table of an array of
// tables ([[grid.component]]); "boundary.<patch>.type" for a key of every sub-table of a table
// whose keys are names the case chooses ([boundary.inlet], [boundary.wall], ...).
#pragma once

#include <array>
#include <climits>
#include <cstddef>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

namespace panto {

/// Allowed interval for a number, with the wording used in error messages.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;  ///< true: value must be > min (not >=)
  bool max_open = false;

  static Range any() { return {}; }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
  static Range between(double lo, double hi) { return {lo, hi, false, false}; }
  bool contains(double v) const;
  std::string describe() const;  ///< "must be > 0", "must be in [0, 1]"
  std::string interval() const;  ///< "> 0", "[0, 1]", "" for any finite number
  bool operator==(const Range&) const = default;
};

/// The names a case file spells the values of an enum option with, in the enum's order:
/// `constexpr std::array<std::string_view, 3> enum_names(GridType) { return {...}; }` beside
/// the enum, found by argument-dependent lookup.
template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) { enum_names(e); };

/// The case-file spelling of an option ("overset" for GridType::kOverset).
template <NamedEnum E>
std::string to_string(E e) {
  return std::string(enum_names(e)[static_cast<std::size_t>(e)]);
}

template <NamedEnum E>
std::vector<std::string> enum_name_list() {
  std::vector<std::string> out;
  for (std::string_view n : enum_names(E{})) out.emplace_back(n);
  return out;
}

enum class KeyType {
  kNumber,   ///< TOML integer or float, read as a double
  kInteger,  ///< TOML integer
  kBoolean,
  kString,
  kChoice,   ///< a string, one of `choices`
  kNumbers,  ///< array of numbers (of `length` when > 0)
  kStrings,  ///< array of strings (of `length` when > 0)
  kTable,    ///< [a.b] or an inline table
  kTables,   ///< [[a.b]], an array of tables; its path ends in "[]"
};

/// The case kinds ([case] kind) whose reading reaches a key (bits).
enum CaseKinds : unsigned { kPcsCases = 1u, kHifiCases = 2u, kOptimiseCases = 4u, kAllCases = 7u };

/// A default as the reader gets it and the resolved file shows it.
using KeyValue = std::variant<std::monostate, double, long long, bool, std::string, std::vector<double>,
                              std::vector<std::string>>;

/// One key of the case file. Built with the factories and setters below:
///   KeySpec::number("run.speed_kmh", "km/h").def(300).in({0, 1000, true, false})
///       .doc("train speed").source("paper Table 2")
struct KeySpec {
  enum class Default {
    kValue,     ///< `value`, written into the resolved file when the key is absent
    kRequired,  ///< absent is an error (`words`: when, e.g. "with model = \"table\"")
    kDerived,   ///< the reader computes it from other keys (`words` say how)
    kOptional,  ///< read only when present; `words` say what its absence means
  };

  std::string path;
  KeyType type = KeyType::kNumber;
  std::string unit;                  ///< "" for none
  Default default_kind = Default::kRequired;
  KeyValue value;                    ///< Default::kValue
  std::string words;                 ///< Default::kRequired / kDerived / kOptional
  Range range;                       ///< kNumber, and each element of kNumbers
  long long min_integer = LLONG_MIN, max_integer = LLONG_MAX;  ///< kInteger
  std::vector<std::string> choices;  ///< kChoice
  std::size_t length = 0;            ///< kNumbers, kStrings: required length (0: any)
  std::string length_expected;       ///< the error's wording when the length differs
  std::string doc_text;              ///< one line
  std::string source_text;           ///< where the value comes from: "paper Eq. 8", "EN 50367", "assumed"
  unsigned case_kinds = kAllCases;   ///< CaseKinds bits

  static KeySpec number(std::string path, std::string unit = "");
  static KeySpec integer(std::string path);
  static KeySpec boolean(std::string path);
  static KeySpec string(std::string path, std::string unit = "");
  static KeySpec choice(std::string path, std::vector<std::string> choices);
  /// A choice among an enum's names (its `enum_names`), read with `ConfigSection::choice<E>`.
  template <NamedEnum E>
  static KeySpec choice(std::string path) { return choice(std::move(path), enum_name_list<E>()); }
  static KeySpec numbers(std::string path, std::string unit = "", std::size_t length = 0,
                         std::string length_expected = "");
  static KeySpec strings(std::string path, std::size_t length = 0, std::string length_expected = "");
  static KeySpec table(std::string path);
  static KeySpec tables(std::string path);  ///< path without the "[]"

  KeySpec&& def(double v) &&;
  KeySpec&& def(int v) &&;  ///< a number or an integer key
  KeySpec&& def(long long v) &&;
  KeySpec&& def(bool v) &&;
  KeySpec&& def(const char* v) &&;
  KeySpec&& def(std::string v) &&;
  KeySpec&& def(std::vector<double> v) &&;
  KeySpec&& def(std::vector<std::string> v) &&;
  template <NamedEnum E>
  KeySpec&& def(E v) && { return std::move(*this).def(to_string(v)); }
  KeySpec&& required(std::string when = "") &&;
  KeySpec&& derived(std::string how) &&;
  KeySpec&& optional(std::string when_absent) &&;
  KeySpec&& in(Range r) &&;
  KeySpec&& in(long long min, long long max) &&;  ///< integer keys
  KeySpec&& doc(std::string text) &&;
  KeySpec&& source(std::string text) &&;
  KeySpec&& kinds(unsigned k) &&;

  bool is_table() const { return type == KeyType::kTable || type == KeyType::kTables; }
  /// "number", "integer", "number[2]", "string array", "table", ...
  std::string type_text() const;
  /// The default as written in a case file ("300", "\"period\"", "[0.5, 50]"), "required ...",
  /// "derived: ..." or "none: ..."; "" for tables.
  std::string default_text() const;
  /// "> 0", "[1, 1000]", "\"none\", \"table\"", "" when anything of the type goes.
  std::string range_text() const;
  std::string kinds_text() const;  ///< "pcs, hifi"
};

/// All keys of the case files, in the order of their sections.
class KeyTable {
 public:
  /// Adds a layer's keys; `rank` orders the layers' sections in the listings. Throws
  /// InternalError for a duplicate path or an entry that contradicts itself (a default its
  /// range refuses, a choice default not among the choices, a value key without a source).
  void add(const std::vector<KeySpec>& keys, int rank);
  /// The entry of a concrete path ("grid.component[2].size_m", "boundary.inlet.type") or of a
  /// pattern ("grid.component[].size_m"); nullptr when none.
  const KeySpec* find(const std::string& path) const;
  /// Entries ordered by rank, then as declared.
  std::vector<const KeySpec*> entries() const;
  std::size_t size() const { return keys_.size(); }

  /// `panto run --help`: the keys grouped by top-level section, one line each.
  std::string help_text() const;
  /// docs/case_reference.md: a Markdown table per section.
  std::string markdown() const;

 private:
  struct Entry {
    KeySpec spec;
    int rank;
    std::size_t order;
  };
  std::vector<Entry> keys_;
  std::map<std::string, std::size_t> exact_;   ///< pattern path → index, paths without <name>
  std::vector<std::size_t> wildcard_;          ///< indices of paths with a <name> segment
  std::vector<const std::vector<KeySpec>*> added_;
};

/// The process-wide table the layers register into (starts with [case]).
KeyTable& case_key_table();

/// Registers a layer's keys at static initialisation: `inline const KeyRegistration
/// kPcsKeys{10, &pcs::case_keys};` in the layer's keys header.
struct KeyRegistration {
  KeyRegistration(int rank, const std::vector<KeySpec>& (*keys)());
};

/// The path a concrete key path matches in the table: indices dropped ("a.b[2].c" → "a.b[].c").
std::string key_pattern(const std::string& concrete_path);

}  // namespace panto
