#include "core/case_keys.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/config.h"
#include "core/error.h"

namespace panto {

namespace {

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> out;
  std::string part;
  std::istringstream in(path);
  while (std::getline(in, part, '.')) out.push_back(part);
  return out;
}

bool is_wildcard(const std::string& segment) {
  return segment.size() > 2 && segment.front() == '<' && segment.back() == '>';
}

bool has_wildcard(const std::string& path) {
  const auto segs = split_path(path);
  return std::any_of(segs.begin(), segs.end(), is_wildcard);
}

bool matches(const std::string& pattern, const std::string& path) {
  const auto p = split_path(pattern), q = split_path(path);
  if (p.size() != q.size()) return false;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!(is_wildcard(p[i]) ? q[i].find('[') == std::string::npos : p[i] == q[i])) return false;
  return true;
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : sep) + i;
  return out;
}

std::string value_text(const KeyValue& v) {
  struct Visitor {
    std::string operator()(std::monostate) const { return ""; }
    std::string operator()(double d) const { return format_value(d); }
    std::string operator()(long long i) const { return std::to_string(i); }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(const std::string& s) const { return quoted(s); }
    std::string operator()(const std::vector<double>& a) const {
      std::vector<std::string> items;
      for (double d : a) items.push_back(format_value(d));
      return "[" + join(items, ", ") + "]";
    }
    std::string operator()(const std::vector<std::string>& a) const {
      std::vector<std::string> items;
      for (const auto& s : a) items.push_back(quoted(s));
      return "[" + join(items, ", ") + "]";
    }
  };
  return std::visit(Visitor{}, v);
}

// The top-level section of a path ("grid" of "grid.component[].size_m") and the rest.
std::string section_of(const std::string& path) {
  const auto dot = path.find('.');
  std::string head = dot == std::string::npos ? path : path.substr(0, dot);
  if (head.size() > 2 && head.ends_with("[]")) head.resize(head.size() - 2);
  return head;
}
std::string relative(const std::string& path) {
  const auto dot = path.find('.');
  return dot == std::string::npos ? "" : path.substr(dot + 1);
}

// "[grid.component]" / "[[grid.component]]" for a table entry.
std::string table_heading(const KeySpec& k) {
  if (k.type == KeyType::kTables) return "[[" + k.path.substr(0, k.path.size() - 2) + "]]";
  return "[" + k.path + "]";
}

// `text` as lines of at most 96 characters, each indented by `indent` spaces.
std::string wrap(const std::string& text, std::size_t indent) {
  constexpr std::size_t kWidth = 96;
  std::string out, line, word;
  std::istringstream in(text);
  while (in >> word) {
    if (!line.empty() && indent + line.size() + 1 + word.size() > kWidth) {
      out += std::string(indent, ' ') + line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) out += std::string(indent, ' ') + line + "\n";
  return out;
}

std::string escape_cell(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else out += c;
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------- Range

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min_open ? !(v > min) : !(v >= min)) return false;
  if (max_open ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string Range::describe() const {
  const std::string i = interval();
  if (i.empty()) return "must be a finite number";
  return (i.front() == '[' || i.front() == '(' ? "must be in " : "must be ") + i;
}

std::string Range::interval() const {
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (!has_min && !has_max) return "";
  if (has_min && !has_max) return std::string(min_open ? "> " : ">= ") + format_value(min);
  if (!has_min) return std::string(max_open ? "< " : "<= ") + format_value(max);
  return std::string(min_open ? "(" : "[") + format_value(min) + ", " + format_value(max) + (max_open ? ")" : "]");
}

// ---------------------------------------------------------------- KeySpec

namespace {
KeySpec make(std::string path, KeyType type, std::string unit = "") {
  KeySpec k;
  k.path = std::move(path);
  k.type = type;
  k.unit = std::move(unit);
  return k;
}
}  // namespace

KeySpec KeySpec::number(std::string path, std::string unit) { return make(std::move(path), KeyType::kNumber, std::move(unit)); }
KeySpec KeySpec::integer(std::string path) { return make(std::move(path), KeyType::kInteger); }
KeySpec KeySpec::boolean(std::string path) { return make(std::move(path), KeyType::kBoolean); }
KeySpec KeySpec::string(std::string path, std::string unit) {
  return make(std::move(path), KeyType::kString, std::move(unit));
}
KeySpec KeySpec::choice(std::string path, std::vector<std::string> choices) {
  KeySpec k = make(std::move(path), KeyType::kChoice);
  k.choices = std::move(choices);
  return k;
}
KeySpec KeySpec::numbers(std::string path, std::string unit, std::size_t length, std::string length_expected) {
  KeySpec k = make(std::move(path), KeyType::kNumbers, std::move(unit));
  k.length = length;
  k.length_expected = std::move(length_expected);
  return k;
}
KeySpec KeySpec::strings(std::string path, std::size_t length, std::string length_expected) {
  KeySpec k = make(std::move(path), KeyType::kStrings);
  k.length = length;
  k.length_expected = std::move(length_expected);
  return k;
}
KeySpec KeySpec::table(std::string path) { return make(std::move(path), KeyType::kTable); }
KeySpec KeySpec::tables(std::string path) { return make(std::move(path) + "[]", KeyType::kTables); }

KeySpec&& KeySpec::def(double v) && {
  default_kind = Default::kValue;
  value = v;
  return std::move(*this);
}
KeySpec&& KeySpec::def(int v) && {
  if (type == KeyType::kInteger) return std::move(*this).def(static_cast<long long>(v));
  return std::move(*this).def(static_cast<double>(v));
}
KeySpec&& KeySpec::def(long long v) && {
  default_kind = Default::kValue;
  value = v;
  return std::move(*this);
}
KeySpec&& KeySpec::def(bool v) && {
  default_kind = Default::kValue;
  value = v;
  return std::move(*this);
}
KeySpec&& KeySpec::def(const char* v) && { return std::move(*this).def(std::string(v)); }
KeySpec&& KeySpec::def(std::string v) && {
  default_kind = Default::kValue;
  value = std::move(v);
  return std::move(*this);
}
KeySpec&& KeySpec::def(std::vector<double> v) && {
  default_kind = Default::kValue;
  value = std::move(v);
  return std::move(*this);
}
KeySpec&& KeySpec::def(std::vector<std::string> v) && {
  default_kind = Default::kValue;
  value = std::move(v);
  return std::move(*this);
}
KeySpec&& KeySpec::required(std::string when) && {
  default_kind = Default::kRequired;
  words = std::move(when);
  return std::move(*this);
}
KeySpec&& KeySpec::derived(std::string how) && {
  default_kind = Default::kDerived;
  words = std::move(how);
  return std::move(*this);
}
KeySpec&& KeySpec::optional(std::string when_absent) && {
  default_kind = Default::kOptional;
  words = std::move(when_absent);
  return std::move(*this);
}
KeySpec&& KeySpec::in(Range r) && {
  range = r;
  return std::move(*this);
}
KeySpec&& KeySpec::in(long long lo, long long hi) && {
  min_integer = lo;
  max_integer = hi;
  return std::move(*this);
}
KeySpec&& KeySpec::doc(std::string text) && {
  doc_text = std::move(text);
  return std::move(*this);
}
KeySpec&& KeySpec::source(std::string text) && {
  source_text = std::move(text);
  return std::move(*this);
}
KeySpec&& KeySpec::kinds(unsigned k) && {
  case_kinds = k;
  return std::move(*this);
}

std::string KeySpec::type_text() const {
  const std::string n = length ? std::string("[") + std::to_string(length) + "]" : " array";
  switch (type) {
    case KeyType::kNumber: return "number";
    case KeyType::kInteger: return "integer";
    case KeyType::kBoolean: return "boolean";
    case KeyType::kString: return "string";
    case KeyType::kChoice: return "choice";
    case KeyType::kNumbers: return "number" + n;
    case KeyType::kStrings: return "string" + n;
    case KeyType::kTable: return "table";
    case KeyType::kTables: return "array of tables";
  }
  return "";
}

std::string KeySpec::default_text() const {
  if (is_table()) return "";
  switch (default_kind) {
    case Default::kValue: return value_text(value);
    case Default::kRequired: return words.empty() ? "required" : "required " + words;
    case Default::kDerived: return "derived: " + words;
    case Default::kOptional: return "none: " + words;
  }
  return "";
}

std::string KeySpec::range_text() const {
  switch (type) {
    case KeyType::kNumber:
    case KeyType::kNumbers: return range.interval();
    case KeyType::kInteger:
      if (min_integer == LLONG_MIN && max_integer == LLONG_MAX) return "";
      return std::string("[") + std::to_string(min_integer) + ", " + std::to_string(max_integer) + "]";
    case KeyType::kChoice: {
      std::vector<std::string> q;
      for (const auto& c : choices) q.push_back(quoted(c));
      return join(q, ", ");
    }
    default: return "";
  }
}

std::string KeySpec::kinds_text() const {
  std::vector<std::string> k;
  if (case_kinds & kPcsCases) k.push_back("pcs");
  if (case_kinds & kHifiCases) k.push_back("hifi");
  if (case_kinds & kOptimiseCases) k.push_back("optimise");
  return join(k, ", ");
}

// ---------------------------------------------------------------- KeyTable

std::string key_pattern(const std::string& concrete_path) {
  std::string out;
  for (std::size_t i = 0; i < concrete_path.size(); ++i) {
    out += concrete_path[i];
    if (concrete_path[i] == '[') {
      std::size_t j = i + 1;
      while (j < concrete_path.size() && std::isdigit(static_cast<unsigned char>(concrete_path[j]))) ++j;
      i = j - 1;
    }
  }
  return out;
}

void KeyTable::add(const std::vector<KeySpec>& keys, int rank) {
  if (std::find(added_.begin(), added_.end(), &keys) != added_.end()) return;
  added_.push_back(&keys);
  for (const KeySpec& k : keys) {
    const std::string at = "case key " + k.path + ": ";
    PANTO_CHECK(!k.path.empty(), "a case key without a path");
    PANTO_CHECK(std::none_of(keys_.begin(), keys_.end(), [&](const Entry& e) { return e.spec.path == k.path; }),
                at + "declared twice");
    PANTO_CHECK((k.type == KeyType::kTables) == k.path.ends_with("[]"), at + "arrays of tables, and only they, end in []");
    PANTO_CHECK(!k.doc_text.empty(), at + "has no doc line");
    PANTO_CHECK(k.case_kinds != 0, at + "belongs to no case kind");
    if (!k.is_table()) PANTO_CHECK(!k.source_text.empty(), at + "says nowhere where its value comes from");
    if (k.type == KeyType::kChoice) PANTO_CHECK(!k.choices.empty(), at + "a choice among nothing");
    if (k.default_kind == KeySpec::Default::kValue) {
      const KeyValue& v = k.value;
      switch (k.type) {
        case KeyType::kNumber:
          PANTO_CHECK(std::holds_alternative<double>(v) && k.range.contains(std::get<double>(v)),
                      at + "default not a number in its range");
          break;
        case KeyType::kInteger:
          PANTO_CHECK(std::holds_alternative<long long>(v) && std::get<long long>(v) >= k.min_integer &&
                          std::get<long long>(v) <= k.max_integer,
                      at + "default not an integer in its range");
          break;
        case KeyType::kBoolean: PANTO_CHECK(std::holds_alternative<bool>(v), at + "default not a boolean"); break;
        case KeyType::kString: PANTO_CHECK(std::holds_alternative<std::string>(v), at + "default not a string"); break;
        case KeyType::kChoice:
          PANTO_CHECK(std::holds_alternative<std::string>(v) &&
                          std::count(k.choices.begin(), k.choices.end(), std::get<std::string>(v)) == 1,
                      at + "default not one of its choices");
          break;
        case KeyType::kNumbers: {
          PANTO_CHECK(std::holds_alternative<std::vector<double>>(v), at + "default not an array of numbers");
          const auto& a = std::get<std::vector<double>>(v);
          PANTO_CHECK(k.length == 0 || a.size() == k.length, at + "default of the wrong length");
          for (double d : a) PANTO_CHECK(k.range.contains(d), at + "default outside its range");
          break;
        }
        case KeyType::kStrings:
          PANTO_CHECK(std::holds_alternative<std::vector<std::string>>(v) &&
                          (k.length == 0 || std::get<std::vector<std::string>>(v).size() == k.length),
                      at + "default not an array of strings of its length");
          break;
        case KeyType::kTable:
        case KeyType::kTables: PANTO_CHECK(false, at + "a table has no default value");
      }
    }
    const std::size_t index = keys_.size();
    keys_.push_back({k, rank, index});
    if (has_wildcard(k.path))
      wildcard_.push_back(index);
    else
      exact_[k.path] = index;
  }
}

const KeySpec* KeyTable::find(const std::string& path) const {
  const std::string pattern = key_pattern(path);
  if (const auto it = exact_.find(pattern); it != exact_.end()) return &keys_[it->second].spec;
  for (std::size_t i : wildcard_)
    if (matches(keys_[i].spec.path, pattern)) return &keys_[i].spec;
  return nullptr;
}

std::vector<const KeySpec*> KeyTable::entries() const {
  std::vector<const Entry*> sorted;
  for (const auto& e : keys_) sorted.push_back(&e);
  std::stable_sort(sorted.begin(), sorted.end(), [](const Entry* a, const Entry* b) {
    return a->rank != b->rank ? a->rank < b->rank : a->order < b->order;
  });
  // grouped by top-level section, the sections in the order they first appear
  std::vector<std::string> sections;
  for (const Entry* e : sorted)
    if (std::find(sections.begin(), sections.end(), section_of(e->spec.path)) == sections.end())
      sections.push_back(section_of(e->spec.path));
  std::vector<const KeySpec*> out;
  for (const auto& s : sections)
    for (const Entry* e : sorted)
      if (section_of(e->spec.path) == s) out.push_back(&e->spec);
  return out;
}

std::string KeyTable::help_text() const {
  std::ostringstream s;
  for (const KeySpec* k : entries()) {
    if (k->path.find('.') == std::string::npos) {  // a top-level section
      s << "\n" << table_heading(*k) << "  (" << k->kinds_text() << ")\n" << wrap(k->doc_text, 2);
      continue;
    }
    if (k->is_table()) {
      s << "  " << table_heading(*k) << "\n" << wrap(k->doc_text, 6);
      continue;
    }
    const std::string d = k->default_text();
    std::string line = "  " + relative(k->path) + (k->default_kind == KeySpec::Default::kValue ? " = " + d : "  (" + d + ")");
    std::vector<std::string> what;
    if (!k->unit.empty()) what.push_back(k->unit);
    const std::string r = k->range_text();
    if (!r.empty())
      what.push_back(k->type == KeyType::kChoice          ? "one of " + r
                     : r.front() == '[' || r.front() == '(' ? "in " + r
                                                           : r);
    if (!what.empty()) line += "   " + join(what, ", ");
    s << line << "\n" << wrap(k->doc_text, 6);
  }
  return s.str();
}

std::string KeyTable::markdown() const {
  std::ostringstream s;
  s << "# Case file reference\n\n"
       "Every key a case file may hold, from the key table the readers validate with\n"
       "(`core/case_keys.cpp`, `pcs/case_keys.cpp`, `hifi/run/case_keys.cpp`, `app/case_keys.cpp`).\n"
       "Generated by `panto keys --markdown > docs/case_reference.md`; the ctest\n"
       "`cli.case_reference` fails when this file differs from what the binary writes.\n\n"
       "- `a[].b` is the key `b` of every `[[a]]` table; `<patch>` stands for a name the case\n"
       "  chooses.\n"
       "- default: a value (written into `RUN/case.resolved.toml` when the key is absent);\n"
       "  `required` (absent is an error; \"with ...\" says when); `derived:` computed from other\n"
       "  keys as described; or `none:` optional, its absence meaning what is said.\n"
       "- kinds: the `[case] kind`s that read the key.\n"
       "- Unknown keys are errors.\n";
  std::string section;
  for (const KeySpec* k : entries()) {
    if (k->path.find('.') == std::string::npos) {
      section = k->path;
      s << "\n## " << table_heading(*k) << "\n\n" << k->doc_text << " Read by: " << k->kinds_text() << ".\n\n"
        << "| key | type | unit | default | range / choices | kinds | doc | source |\n"
        << "|---|---|---|---|---|---|---|---|\n";
      continue;
    }
    auto cell = [](const std::string& t) { return t.empty() ? std::string() : escape_cell(t); };
    auto code = [](const std::string& t) { return t.empty() ? std::string() : std::string("`") + escape_cell(t) + "`"; };
    const std::string d = k->default_text();
    s << "| " << code(relative(k->path)) << " | " << k->type_text() << " | " << cell(k->unit) << " | "
      << (k->default_kind == KeySpec::Default::kValue ? code(d) : cell(d)) << " | "
      << (k->type == KeyType::kChoice ? cell(k->range_text()) : code(k->range_text())) << " | " << k->kinds_text()
      << " | " << cell(k->doc_text) << " | " << cell(k->source_text) << " |\n";
  }
  return s.str();
}

// ---------------------------------------------------------------- the process-wide table

namespace {

// [case]: every kind reads its name; its kind picks the reader of the rest.
const std::vector<KeySpec>& core_case_keys() {
  static const std::vector<KeySpec> keys = {
      KeySpec::table("case").doc("The case: its name and which model reads the rest of the file."),
      KeySpec::string("case.name")
          .derived("the kind, \"pcs\", \"hifi\" or \"optimise\"")
          .doc("names the run in the log and in summary.json")
          .source("convention"),
      KeySpec::choice("case.kind", {"pcs", "hifi", "optimise"})
          .def("pcs")
          .doc("\"pcs\": the pantograph-catenary model; \"hifi\": the 2D flow solver (URANS, overset grids); "
               "\"optimise\": a design optimisation of the pcs model's pantograph ([design])")
          .source("convention"),
  };
  return keys;
}

}  // namespace

KeyTable& case_key_table() {
  static KeyTable table = [] {
    KeyTable t;
    t.add(core_case_keys(), 0);
    return t;
  }();
  return table;
}

KeyRegistration::KeyRegistration(int rank, const std::vector<KeySpec>& (*keys)()) {
  case_key_table().add(keys(), rank);
}

}  // namespace panto
