#include "core/config.h"

#include <cerrno>
#include <cstring>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <type_traits>
#include <variant>

#include <toml++/toml.h>

#include "core/error.h"

namespace panto {

struct Config::Doc {
  toml::table table;
};

namespace {

struct PathSegment {
  std::string key;
  int index = -1;  ///< array index, or -1
};

std::vector<PathSegment> parse_path(const std::string& dotted) {
  std::vector<PathSegment> out;
  std::string part;
  std::istringstream in(dotted);
  while (std::getline(in, part, '.')) {
    PathSegment seg;
    const auto br = part.find('[');
    if (br != std::string::npos) {
      const auto close = part.find(']', br);
      if (close == std::string::npos || close != part.size() - 1)
        throw InputError("key '" + dotted + "': malformed index, expected name[i]");
      seg.key = part.substr(0, br);
      try {
        seg.index = std::stoi(part.substr(br + 1, close - br - 1));
      } catch (const std::exception&) {
        throw InputError("key '" + dotted + "': index '" + part.substr(br + 1, close - br - 1) +
                         "' is not an integer");
      }
      if (seg.index < 0) throw InputError("key '" + dotted + "': index must be >= 0");
    } else {
      seg.key = part;
    }
    if (seg.key.empty()) throw InputError("key '" + dotted + "': empty name in dotted key");
    out.push_back(seg);
  }
  return out;
}

toml::node* find_node(toml::table& root, const std::string& path) {
  if (path.empty()) return &root;
  toml::node* cur = &root;
  for (const auto& seg : parse_path(path)) {
    auto* tbl = cur->as_table();
    if (!tbl) return nullptr;
    cur = tbl->get(seg.key);
    if (!cur) return nullptr;
    if (seg.index >= 0) {
      auto* arr = cur->as_array();
      if (!arr || seg.index >= static_cast<int>(arr->size())) return nullptr;
      cur = arr->get(static_cast<std::size_t>(seg.index));
    }
  }
  return cur;
}

std::string position(const toml::node* n, const std::string& source) {
  if (n && n->source().begin) {
    const auto& b = n->source().begin;
    return source + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) + ": ";
  }
  return source + ": ";
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}

std::string node_text(const toml::node& n) {
  std::ostringstream s;
  n.visit([&](auto&& v) {
    if constexpr (toml::is_string<decltype(v)>)
      s << '"' << v.get() << '"';
    else
      s << v;
  });
  // one line, as every message: an array or table prints over several, a string may hold
  // control characters
  std::string out;
  for (const char c : s.str()) {
    const bool space = c == '\n' || c == '\r' || c == '\t' || (static_cast<unsigned char>(c) < 0x20);
    if (space) {
      if (!out.empty() && out.back() != ' ') out += ' ';
    } else if (!(c == ' ' && !out.empty() && out.back() == ' ')) {
      out += c;
    }
  }
  return out;
}

std::optional<double> as_number(const toml::node& n) {
  if (auto v = n.value_exact<double>()) return *v;
  if (auto v = n.value_exact<int64_t>()) return static_cast<double>(*v);
  return std::nullopt;
}

toml::table parse_text(const std::string& text, const std::string& source) {
  try {
    return toml::parse(std::string_view(text), std::string_view(source));
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(source + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                     ": TOML syntax error: " + std::string(e.description()));
  }
}

}  // namespace

std::string format_value(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// ---------------------------------------------------------------- ConfigSection

std::string ConfigSection::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

std::string ConfigSection::where(const std::string& key) const {
  const auto o = config_->overrides_.find(key_path(key));
  if (o != config_->overrides_.end()) return "--set " + o->second + ": ";
  const toml::node* n = find_node(config_->doc_->table, key_path(key));
  if (!n) n = find_node(config_->doc_->table, path_);
  return position(n, config_->source_);
}

void ConfigSection::fail(const std::string& key, const std::string& expected) const {
  const toml::node* n = find_node(config_->doc_->table, key_path(key));
  const std::string value = n ? node_text(*n) : "(missing)";
  throw InputError(where(key) + key_path(key) + " = " + value + ": " + expected);
}

bool ConfigSection::has(const std::string& key) const {
  const std::string kp = key_path(key);
  PANTO_CHECK(config_->keys_->find(kp) || config_->keys_->find(kp + "[]"),
              "case key " + kp + " is looked for but the key table has no entry " + key_pattern(kp));
  return find_node(config_->doc_->table, kp) != nullptr;
}

void ConfigSection::mark_used(const std::string& key) const { config_->used_.insert(key_path(key)); }

const KeySpec& ConfigSection::spec(const std::string& key, std::initializer_list<KeyType> types) const {
  const std::string kp = key_path(key);
  const KeySpec* k = config_->keys_->find(kp);
  PANTO_CHECK(k, "case key " + kp + " is read but the key table has no entry " + key_pattern(kp) +
                     " (declare it beside its reader)");
  PANTO_CHECK(std::find(types.begin(), types.end(), k->type) != types.end(),
              "case key " + kp + " is read as another type than its table entry's, " + k->type_text());
  return *k;
}

const void* ConfigSection::value_node(const std::string& key, const KeySpec& k, const KeyValue* derived,
                                      const std::string& required_expected) const {
  const std::string kp = key_path(key);
  PANTO_CHECK(!derived || k.default_kind == KeySpec::Default::kDerived,
              "case key " + kp + ": the reader passes a default, but the table's is " + k.default_text());
  if (const toml::node* n = find_node(config_->doc_->table, kp)) return n;
  const KeyValue* v = derived;
  if (!v) {
    if (k.default_kind == KeySpec::Default::kRequired) fail(key, required_expected);
    PANTO_CHECK(k.default_kind != KeySpec::Default::kDerived,
                "case key " + kp + " has a derived default (" + k.words + "): its reader must pass it");
    PANTO_CHECK(k.default_kind != KeySpec::Default::kOptional,
                "case key " + kp + " is optional (" + k.words + "): its reader reads it only when present");
    v = &k.value;
  }
  toml::table* t = find_node(config_->doc_->table, path_)->as_table();
  PANTO_CHECK(t, "section " + path_ + " is not a table");
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          PANTO_CHECK(false, "case key " + kp + ": no default value");
        } else if constexpr (std::is_same_v<T, long long>) {
          t->insert(key, int64_t{x});
        } else if constexpr (std::is_same_v<T, std::vector<double>> || std::is_same_v<T, std::vector<std::string>>) {
          toml::array arr;
          for (const auto& e : x) arr.push_back(e);
          t->insert(key, std::move(arr));
        } else {
          t->insert(key, x);
        }
      },
      *v);
  return find_node(config_->doc_->table, kp);
}

double ConfigSection::read_number(const std::string& key, const KeySpec& k, const KeyValue* derived) const {
  const auto* n = static_cast<const toml::node*>(
      value_node(key, k, derived, "required, expected a number (" + k.range.describe() + ")"));
  mark_used(key);
  auto v = as_number(*n);
  if (!v) fail(key, "expected a number, got " + type_name(*n));
  if (!k.range.contains(*v)) fail(key, k.range.describe());
  return *v;
}

double ConfigSection::number(const std::string& key) const {
  return read_number(key, spec(key, {KeyType::kNumber}), nullptr);
}

double ConfigSection::number(const std::string& key, double derived_default) const {
  const KeyValue d = derived_default;
  return read_number(key, spec(key, {KeyType::kNumber}), &d);
}

std::optional<double> ConfigSection::optional_number(const std::string& key) const {
  const KeySpec& k = spec(key, {KeyType::kNumber});
  PANTO_CHECK(k.default_kind != KeySpec::Default::kValue,
              "case key " + key_path(key) + " has a default value: read it with number()");
  if (!has(key)) return std::nullopt;
  return read_number(key, k, nullptr);
}

long long ConfigSection::read_integer(const std::string& key, const KeySpec& k, const KeyValue* derived) const {
  const std::string bounds = "[" + std::to_string(k.min_integer) + ", " + std::to_string(k.max_integer) + "]";
  const auto* n =
      static_cast<const toml::node*>(value_node(key, k, derived, "required, expected an integer in " + bounds));
  mark_used(key);
  auto v = n->value_exact<int64_t>();
  if (!v) fail(key, "expected an integer, got " + type_name(*n));
  if (*v < k.min_integer || *v > k.max_integer) fail(key, "must be an integer in " + bounds);
  return *v;
}

long long ConfigSection::integer(const std::string& key) const {
  return read_integer(key, spec(key, {KeyType::kInteger}), nullptr);
}

long long ConfigSection::integer(const std::string& key, long long derived_default) const {
  const KeyValue d = derived_default;
  return read_integer(key, spec(key, {KeyType::kInteger}), &d);
}

long long ConfigSection::integer(const std::string& key, long long default_value, long long min,
                                 long long max) const {
  const KeySpec& k = spec(key, {KeyType::kInteger});
  PANTO_CHECK(min == k.min_integer && max == k.max_integer,
              "case key " + key_path(key) + ": the reader's bounds differ from the table's " + k.range_text());
  if (k.default_kind == KeySpec::Default::kDerived) return integer(key, default_value);
  PANTO_CHECK(k.default_kind == KeySpec::Default::kValue && std::get<long long>(k.value) == default_value,
              "case key " + key_path(key) + ": the reader's default differs from the table's " + k.default_text());
  return integer(key);
}

bool ConfigSection::boolean(const std::string& key) const {
  const KeySpec& k = spec(key, {KeyType::kBoolean});
  const auto* n = static_cast<const toml::node*>(value_node(key, k, nullptr, "required, expected true or false"));
  mark_used(key);
  auto v = n->value_exact<bool>();
  if (!v) fail(key, "expected true or false, got " + type_name(*n));
  return *v;
}

std::string ConfigSection::read_string(const std::string& key, const KeySpec& k, const KeyValue* derived) const {
  const auto* n = static_cast<const toml::node*>(value_node(key, k, derived, "required, expected a string"));
  mark_used(key);
  auto v = n->value_exact<std::string>();
  if (!v) fail(key, "expected a string, got " + type_name(*n));
  if (k.type == KeyType::kChoice && std::find(k.choices.begin(), k.choices.end(), *v) == k.choices.end()) {
    std::string list;
    for (const auto& a : k.choices) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
    fail(key, "expected one of " + list);
  }
  return *v;
}

std::string ConfigSection::string(const std::string& key) const {
  return read_string(key, spec(key, {KeyType::kString, KeyType::kChoice}), nullptr);
}

std::string ConfigSection::string(const std::string& key, const std::string& derived_default) const {
  const KeyValue d = derived_default;
  return read_string(key, spec(key, {KeyType::kString, KeyType::kChoice}), &d);
}

std::string ConfigSection::string(const std::string& key, const std::string& default_value,
                                  const std::vector<std::string>& allowed) const {
  const KeySpec& k = spec(key, {KeyType::kString, KeyType::kChoice});
  PANTO_CHECK(allowed == k.choices,
              "case key " + key_path(key) + ": the reader's choices differ from the table's " + k.range_text());
  if (k.default_kind == KeySpec::Default::kDerived) return string(key, default_value);
  PANTO_CHECK(k.default_kind == KeySpec::Default::kValue && std::get<std::string>(k.value) == default_value,
              "case key " + key_path(key) + ": the reader's default differs from the table's " + k.default_text());
  return string(key);
}

std::size_t ConfigSection::choice_index(const std::string& key, const std::vector<std::string>& names,
                                        const std::string* derived_default) const {
  const KeySpec& k = spec(key, {KeyType::kChoice});
  PANTO_CHECK(k.choices == names, "case key " + key_path(key) + ": the table's choices " + k.range_text() +
                                      " are not the names of the enum it is read as");
  const KeyValue d = derived_default ? KeyValue(*derived_default) : KeyValue();
  const std::string v = read_string(key, k, derived_default ? &d : nullptr);
  return std::size_t(std::find(names.begin(), names.end(), v) - names.begin());
}

std::vector<std::string> ConfigSection::strings(const std::string& key) const {
  const KeySpec& k = spec(key, {KeyType::kStrings});
  const auto* n = static_cast<const toml::node*>(value_node(key, k, nullptr, "required, expected an array of strings"));
  mark_used(key);
  const toml::array* arr = n->as_array();
  if (!arr) fail(key, "expected an array of strings, got " + type_name(*n));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    auto v = arr->get(i)->value_exact<std::string>();
    if (!v) fail(key + "[" + std::to_string(i) + "]", "expected a string, got " + type_name(*arr->get(i)));
    out.push_back(*v);
  }
  if (k.length && out.size() != k.length)
    fail(key, k.length_expected.empty() ? "expected " + std::to_string(k.length) + " strings" : k.length_expected);
  return out;
}

std::vector<std::string> ConfigSection::keys() const {
  std::vector<std::string> out;
  const toml::node* n = find_node(config_->doc_->table, path_);
  if (n && n->is_table())
    for (const auto& [k, v] : *n->as_table()) out.emplace_back(k.str());
  return out;
}

std::vector<double> ConfigSection::read_numbers(const std::string& key, const KeySpec& k,
                                                const KeyValue* derived) const {
  const auto* n = static_cast<const toml::node*>(value_node(key, k, derived, "required, expected an array of numbers"));
  mark_used(key);
  const toml::array* arr = n->as_array();
  if (!arr) fail(key, "expected an array of numbers, got " + type_name(*n));
  std::vector<double> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    auto v = as_number(*arr->get(i));
    const std::string ik = key + "[" + std::to_string(i) + "]";
    if (!v) fail(ik, "expected a number, got " + type_name(*arr->get(i)));
    if (!k.range.contains(*v)) fail(ik, k.range.describe());
    out.push_back(*v);
  }
  if (k.length && out.size() != k.length)
    fail(key, k.length_expected.empty() ? "expected " + std::to_string(k.length) + " values" : k.length_expected);
  return out;
}

std::vector<double> ConfigSection::numbers(const std::string& key) const {
  return read_numbers(key, spec(key, {KeyType::kNumbers}), nullptr);
}

std::vector<double> ConfigSection::numbers(const std::string& key, const std::vector<double>& derived_default) const {
  const KeyValue d = derived_default;
  return read_numbers(key, spec(key, {KeyType::kNumbers}), &d);
}

std::optional<std::vector<double>> ConfigSection::optional_numbers(const std::string& key) const {
  const KeySpec& k = spec(key, {KeyType::kNumbers});
  PANTO_CHECK(k.default_kind != KeySpec::Default::kValue,
              "case key " + key_path(key) + " has a default value: read it with numbers()");
  if (!has(key)) return std::nullopt;
  return read_numbers(key, k, nullptr);
}

ConfigSection ConfigSection::section(const std::string& key) const {
  spec(key, {KeyType::kTable});
  toml::node* n = find_node(config_->doc_->table, key_path(key));
  if (!n) {
    find_node(config_->doc_->table, path_)->as_table()->insert(key, toml::table{});
  } else if (!n->is_table()) {
    fail(key, "expected a table [" + key_path(key) + "], got " + type_name(*n));
  }
  config_->used_.insert(key_path(key) + ".");  // the table itself is known; its keys are checked
  return ConfigSection(config_, key_path(key));
}

std::vector<ConfigSection> ConfigSection::sections(const std::string& key) const {
  spec(key + "[]", {KeyType::kTables});
  std::vector<ConfigSection> out;
  toml::node* n = find_node(config_->doc_->table, key_path(key));
  if (!n) return out;
  const toml::array* arr = n->as_array();
  if (!arr || !arr->is_array_of_tables())
    fail(key, "expected an array of tables [[" + key_path(key) + "]]");
  config_->used_.insert(key_path(key) + ".");
  for (std::size_t i = 0; i < arr->size(); ++i)
    out.push_back(ConfigSection(config_, key_path(key) + "[" + std::to_string(i) + "]"));
  return out;
}

// ---------------------------------------------------------------- Config

Config::Config() : doc_(std::make_unique<Doc>()) {}
Config::Config(Config&&) noexcept = default;
Config& Config::operator=(Config&&) noexcept = default;
Config::~Config() = default;

Config Config::from_file(const std::filesystem::path& path, const KeyTable& keys) {
  if (std::filesystem::is_directory(path))
    throw InputError("case file", "'" + path.string() + "'", "a TOML file, not a directory");
  std::ifstream in(path);
  if (!in) throw InputError("file", "'" + path.string() + "'", std::string("a readable file (") + std::strerror(errno) + ")");
  std::stringstream ss;
  ss << in.rdbuf();
  Config c = from_string(ss.str(), path.string(), keys);
  if (c.doc_->table.empty())
    throw InputError("case file", "'" + path.string() + "'",
                     "at least one section (the file is empty or holds only comments; `panto run --help` lists the keys)");
  c.base_dir_ = std::filesystem::absolute(path).parent_path();
  return c;
}

Config Config::from_string(const std::string& text, const std::string& source_name, const KeyTable& keys) {
  Config c;
  c.keys_ = &keys;
  c.doc_->table = parse_text(text, source_name);
  c.source_ = source_name;
  c.base_dir_ = std::filesystem::current_path();
  return c;
}

Config Config::clone() const {
  Config c;
  c.doc_->table = doc_->table;  // toml++ copies deeply, keeping source positions
  c.keys_ = keys_;
  c.source_ = source_;
  c.base_dir_ = base_dir_;
  c.overrides_ = overrides_;
  return c;
}

ConfigSection Config::root() { return ConfigSection(this, ""); }

std::filesystem::path Config::resolve_path(const std::string& p) const {
  std::filesystem::path path(p);
  return path.is_absolute() ? path : base_dir_ / path;
}

void Config::set(const std::string& dotted_key, const std::string& toml_value) {
  const auto segs = parse_path(dotted_key);
  // Parse the value as TOML; a bare word that is not TOML is a string.
  toml::table holder;
  try {
    holder = toml::parse(std::string_view("v = " + toml_value), std::string_view("--set"));
  } catch (const toml::parse_error&) {
    holder = toml::table{};
    holder.insert("v", toml_value);
  }
  toml::node* value = holder.get("v");
  toml::table* tbl = &doc_->table;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const auto& seg = segs[i];
    const bool last = i + 1 == segs.size();
    if (seg.index >= 0) {
      toml::node* n = tbl->get(seg.key);
      toml::array* arr = n ? n->as_array() : nullptr;
      if (!arr || seg.index >= static_cast<int>(arr->size()))
        throw InputError("--set " + dotted_key + ": '" + seg.key + "' has no element " +
                         std::to_string(seg.index));
      if (last) {
        arr->replace(arr->begin() + seg.index, *value);
        return;
      }
      toml::node* el = arr->get(static_cast<std::size_t>(seg.index));
      if (!el->is_table())
        throw InputError("--set " + dotted_key + ": element " + std::to_string(seg.index) +
                         " of '" + seg.key + "' is not a table");
      tbl = el->as_table();
      continue;
    }
    if (last) {
      tbl->insert_or_assign(seg.key, *value);
      return;
    }
    toml::node* n = tbl->get(seg.key);
    if (!n) {
      tbl->insert(seg.key, toml::table{});
      n = tbl->get(seg.key);
    }
    if (!n->is_table())
      throw InputError("--set " + dotted_key + ": '" + seg.key + "' is not a table");
    tbl = n->as_table();
  }
}

void Config::erase(const std::string& key) { doc_->table.erase(key); }

void Config::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set '" + assignment + "': expected key=value, e.g. --set run.speed_kmh=350");
  std::string key = assignment.substr(0, eq);
  while (!key.empty() && key.back() == ' ') key.pop_back();
  set(key, assignment.substr(eq + 1));
  overrides_[key] = assignment;
}

void Config::check_all_keys_used() const {
  // Depth-first over the document; a key is known if it was read, or if an ancestor was
  // marked used as a whole (mark_used), tables being checked key by key.
  std::function<void(const toml::table&, const std::string&)> walk =
      [&](const toml::table& t, const std::string& prefix) {
        for (const auto& [k, node] : t) {
          const std::string path = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
          if (used_.count(path)) continue;
          if (node.is_table() && used_.count(path + ".")) {
            walk(*node.as_table(), path);
            continue;
          }
          if (node.is_array_of_tables() && used_.count(path + ".")) {
            const auto& arr = *node.as_array();
            for (std::size_t i = 0; i < arr.size(); ++i)
              walk(*arr.get(i)->as_table(), path + "[" + std::to_string(i) + "]");
            continue;
          }
          const std::string parent = prefix.empty() ? "the top level" : "[" + prefix + "]";
          const auto o = overrides_.find(path);
          throw InputError((o != overrides_.end() ? "--set " + o->second + ": " : position(&node, source_)) + "unknown key '" + path + "' in " + parent +
                           ": check the spelling against `panto run --help`");
        }
      };
  walk(doc_->table, "");
}

std::string Config::resolved_toml() const {
  std::ostringstream s;
  s << toml::toml_formatter(doc_->table);
  return s.str();
}

}  // namespace panto
