#include "core/config.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>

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
  return s.str();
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
  return find_node(config_->doc_->table, key_path(key)) != nullptr;
}

void ConfigSection::mark_used(const std::string& key) const { config_->used_.insert(key_path(key)); }

double ConfigSection::number(const std::string& key, double default_value, Range range) const {
  if (!has(key)) {
    toml::table* t = find_node(config_->doc_->table, path_)->as_table();
    PANTO_CHECK(t, "section " + path_ + " is not a table");
    t->insert(key, default_value);
  }
  return number(key, range);
}

double ConfigSection::number(const std::string& key, Range range) const {
  auto v = optional_number(key, range);
  if (!v) fail(key, "required, expected a number (" + range.describe() + ")");
  return *v;
}

std::optional<double> ConfigSection::optional_number(const std::string& key, Range range) const {
  const toml::node* n = find_node(config_->doc_->table, key_path(key));
  if (!n) return std::nullopt;
  mark_used(key);
  auto v = as_number(*n);
  if (!v) fail(key, "expected a number, got " + type_name(*n));
  if (!range.contains(*v)) fail(key, range.describe());
  return v;
}

long long ConfigSection::integer(const std::string& key, long long default_value, long long min,
                                 long long max) const {
  if (!has(key)) find_node(config_->doc_->table, path_)->as_table()->insert(key, int64_t{default_value});
  const toml::node* n = find_node(config_->doc_->table, key_path(key));
  mark_used(key);
  auto v = n->value_exact<int64_t>();
  if (!v) fail(key, "expected an integer, got " + type_name(*n));
  if (*v < min || *v > max)
    fail(key, "must be an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return *v;
}

bool ConfigSection::boolean(const std::string& key, bool default_value) const {
  if (!has(key)) find_node(config_->doc_->table, path_)->as_table()->insert(key, default_value);
  const toml::node* n = find_node(config_->doc_->table, key_path(key));
  mark_used(key);
  auto v = n->value_exact<bool>();
  if (!v) fail(key, "expected true or false, got " + type_name(*n));
  return *v;
}

std::string ConfigSection::string(const std::string& key, const std::string& default_value,
                                  const std::vector<std::string>& allowed) const {
  if (!has(key)) find_node(config_->doc_->table, path_)->as_table()->insert(key, default_value);
  const toml::node* n = find_node(config_->doc_->table, key_path(key));
  mark_used(key);
  auto v = n->value_exact<std::string>();
  if (!v) fail(key, "expected a string, got " + type_name(*n));
  if (!allowed.empty()) {
    bool ok = false;
    std::string list;
    for (const auto& a : allowed) {
      ok = ok || a == *v;
      list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
    }
    if (!ok) fail(key, "expected one of " + list);
  }
  return *v;
}

std::string ConfigSection::string(const std::string& key) const {
  if (!has(key)) fail(key, "required, expected a string");
  return string(key, "");
}

std::vector<std::string> ConfigSection::strings(const std::string& key,
                                               const std::vector<std::string>& default_value) const {
  if (!has(key)) {
    toml::array arr;
    for (const auto& d : default_value) arr.push_back(d);
    find_node(config_->doc_->table, path_)->as_table()->insert(key, std::move(arr));
  }
  const toml::node* n = find_node(config_->doc_->table, key_path(key));
  mark_used(key);
  const toml::array* arr = n->as_array();
  if (!arr) fail(key, "expected an array of strings, got " + type_name(*n));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    auto v = arr->get(i)->value_exact<std::string>();
    if (!v) fail(key + "[" + std::to_string(i) + "]", "expected a string, got " + type_name(*arr->get(i)));
    out.push_back(*v);
  }
  return out;
}

std::vector<std::string> ConfigSection::keys() const {
  std::vector<std::string> out;
  const toml::node* n = find_node(config_->doc_->table, path_);
  if (n && n->is_table())
    for (const auto& [k, v] : *n->as_table()) out.emplace_back(k.str());
  return out;
}

std::optional<std::vector<double>> ConfigSection::optional_numbers(const std::string& key,
                                                                   Range range) const {
  const toml::node* n = find_node(config_->doc_->table, key_path(key));
  if (!n) return std::nullopt;
  mark_used(key);
  const toml::array* arr = n->as_array();
  if (!arr) fail(key, "expected an array of numbers, got " + type_name(*n));
  std::vector<double> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    auto v = as_number(*arr->get(i));
    const std::string ik = key + "[" + std::to_string(i) + "]";
    if (!v) fail(ik, "expected a number, got " + type_name(*arr->get(i)));
    if (!range.contains(*v)) fail(ik, range.describe());
    out.push_back(*v);
  }
  return out;
}

std::vector<double> ConfigSection::numbers(const std::string& key, Range range) const {
  auto v = optional_numbers(key, range);
  if (!v) fail(key, "required, expected an array of numbers");
  return *v;
}

std::vector<double> ConfigSection::numbers(const std::string& key,
                                           const std::vector<double>& default_value,
                                           Range range) const {
  if (!has(key)) {
    toml::array arr;
    for (double d : default_value) arr.push_back(d);
    find_node(config_->doc_->table, path_)->as_table()->insert(key, std::move(arr));
  }
  return numbers(key, range);
}

ConfigSection ConfigSection::section(const std::string& key) const {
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

Config Config::from_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw IoError("cannot open case file '" + path.string() + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  Config c = from_string(ss.str(), path.string());
  c.base_dir_ = std::filesystem::absolute(path).parent_path();
  return c;
}

Config Config::from_string(const std::string& text, const std::string& source_name) {
  Config c;
  c.doc_->table = parse_text(text, source_name);
  c.source_ = source_name;
  c.base_dir_ = std::filesystem::current_path();
  return c;
}

Config Config::clone() const {
  Config c;
  c.doc_->table = doc_->table;  // toml++ copies deeply, keeping source positions
  c.source_ = source_;
  c.base_dir_ = base_dir_;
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
    throw InputError("--set '" + assignment + "': expected key=value, e.g. --set run.duration_s=5");
  std::string key = assignment.substr(0, eq);
  while (!key.empty() && key.back() == ' ') key.pop_back();
  set(key, assignment.substr(eq + 1));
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
          throw InputError(position(&node, source_) + "unknown key '" + path + "' in " + parent +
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
