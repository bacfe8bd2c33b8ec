// Typed access to a TOML case file (toml++), parsed once and validated once (STYLE.md §7).
//
// Each component reads its own struct from a `ConfigSection`. A read takes the key's type,
// range or choices and default from the key table (core/case_keys.h), so that the call site
// names only the key: `run.number("speed_kmh")`. Every read records the key as used and, when
// the key is absent, writes the default into the document, so that `Config::resolved_toml()`
// is every value in effect. After all components have read their sections,
// `Config::check_all_keys_used()` turns any key nobody read into an error that names the key
// and its file position.
#pragma once

#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/case_keys.h"

namespace panto {

class Config;

/// A view of one table of the document, e.g. `[pantograph]`.
class ConfigSection {
 public:
  // Reads of the key's entry in the table (`key_path(key)`; core/case_keys.h). A key the table
  // does not hold, or holds as another type, is an InternalError: a bug, caught by the tests.
  // When the key is absent, a value default is used and written into the document; a
  // required key is an InputError; a derived default is computed by the reader, which passes
  // it (the two-argument forms, which only keys with a derived default take); an optional key
  // is read only when present (`optional_*`, or after `has`).

  double number(const std::string& key) const;
  double number(const std::string& key, double derived_default) const;
  /// A key without a value default (required, derived or optional): nullopt when absent.
  std::optional<double> optional_number(const std::string& key) const;
  long long integer(const std::string& key) const;
  long long integer(const std::string& key, long long derived_default) const;
  bool boolean(const std::string& key) const;
  /// A string or a choice (checked against the table's choices).
  std::string string(const std::string& key) const;
  std::string string(const std::string& key, const std::string& derived_default) const;
  /// A choice as the enum whose `enum_names` the table's entry lists.
  template <NamedEnum E>
  E choice(const std::string& key) const {
    static const std::vector<std::string> names = enum_name_list<E>();
    return static_cast<E>(choice_index(key, names, nullptr));
  }
  template <NamedEnum E>
  E choice(const std::string& key, E derived_default) const {
    static const std::vector<std::string> names = enum_name_list<E>();
    const std::string d = to_string(derived_default);
    return static_cast<E>(choice_index(key, names, &d));
  }
  std::vector<double> numbers(const std::string& key) const;
  std::vector<double> numbers(const std::string& key, const std::vector<double>& derived_default) const;
  std::optional<std::vector<double>> optional_numbers(const std::string& key) const;
  std::vector<std::string> strings(const std::string& key) const;

  /// Forms that repeat the table's default and choices or bounds at the call site (the [case]
  /// and [sweep] reads of app/run_case.cpp); they must agree with the table (InternalError
  /// otherwise). Prefer the forms above.
  std::string string(const std::string& key, const std::string& default_value,
                     const std::vector<std::string>& allowed) const;
  long long integer(const std::string& key, long long default_value, long long min, long long max) const;

  /// Names of the keys of this section (sub-tables included), in file order.
  std::vector<std::string> keys() const;

  /// Whether the document holds the key (which the table must know).
  bool has(const std::string& key) const;
  /// Sub-table; created (empty) when absent so its defaults land in the resolved file.
  ConfigSection section(const std::string& key) const;
  /// `[[key]]` array of tables; empty when absent.
  std::vector<ConfigSection> sections(const std::string& key) const;
  /// Marks a whole sub-tree as used without reading it (e.g. a sweep table read elsewhere).
  void mark_used(const std::string& key) const;

  /// Dotted path of this section ("pantograph"); "" for the root.
  const std::string& path() const { return path_; }
  std::string key_path(const std::string& key) const;
  /// "file:line:col: " of a key, or "file: " when it has no position.
  std::string where(const std::string& key) const;
  /// Error for a key of this section: "file:line:col: a.b = v: expected".
  [[noreturn]] void fail(const std::string& key, const std::string& expected) const;

 private:
  friend class Config;
  ConfigSection(Config* config, std::string path) : config_(config), path_(std::move(path)) {}
  const KeySpec& spec(const std::string& key, std::initializer_list<KeyType> types) const;
  /// The key's node after applying its default (`derived`: the reader's, or nullptr).
  const void* value_node(const std::string& key, const KeySpec& k, const KeyValue* derived,
                         const std::string& required_expected) const;
  double read_number(const std::string& key, const KeySpec& k, const KeyValue* derived) const;
  long long read_integer(const std::string& key, const KeySpec& k, const KeyValue* derived) const;
  std::string read_string(const std::string& key, const KeySpec& k, const KeyValue* derived) const;
  std::vector<double> read_numbers(const std::string& key, const KeySpec& k, const KeyValue* derived) const;
  std::size_t choice_index(const std::string& key, const std::vector<std::string>& names,
                           const std::string* derived_default) const;
  Config* config_;
  std::string path_;
};

/// The parsed case document.
class Config {
 public:
  /// `keys`: the table the reads validate with (tests use their own).
  static Config from_file(const std::filesystem::path& path, const KeyTable& keys = case_key_table());
  static Config from_string(const std::string& text, const std::string& source_name = "string",
                            const KeyTable& keys = case_key_table());
  Config(Config&&) noexcept;
  Config& operator=(Config&&) noexcept;
  ~Config();
  /// A deep copy (a sweep point starts from the case and sets its own values).
  Config clone() const;

  /// Applies `a.b.c=value` or `a.b[2]=value`; value is TOML (numbers, booleans, strings,
  /// arrays) and a bare word is taken as a string.
  void apply_override(const std::string& assignment);
  /// Sets a value at a dotted path (with optional [i] index) from TOML text.
  void set(const std::string& dotted_key, const std::string& toml_value);
  /// Removes a top-level table or key (a sweep point drops the [sweep] that made it).
  void erase(const std::string& top_level_key);

  ConfigSection root();
  /// Throws InputError naming the first key that no component read.
  void check_all_keys_used() const;
  /// The whole document, defaults included, as TOML text.
  std::string resolved_toml() const;
  const std::string& source_name() const { return source_; }
  /// The directory of the case file, against which relative paths in the case resolve.
  std::filesystem::path base_dir() const { return base_dir_; }
  std::filesystem::path resolve_path(const std::string& p) const;

 private:
  friend class ConfigSection;
  Config();
  struct Doc;
  std::unique_ptr<Doc> doc_;
  std::set<std::string> used_;
  /// key path → the --set assignment that wrote it: errors about it name the --set, not the file
  std::map<std::string, std::string> overrides_;
  const KeyTable* keys_ = nullptr;
  std::string source_;
  std::filesystem::path base_dir_;
};

/// Formats a double the way TOML would write it ("1e-4", "8.5").
std::string format_value(double v);

}  // namespace panto
