#include "fit/force_import.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/config.h"
#include "core/csv.h"
#include "core/error.h"

namespace panto::fit {
namespace fs = std::filesystem;

namespace {

constexpr const char* kUnitForce = "N";
constexpr const char* kUnitMoment = "N*m";
constexpr const char* kUnitCoefficient = "1";
// Rows of one table closer than this, relative to the mean step, count as uniformly spaced:
// times printed with 6 significant digits (OpenFOAM's default timePrecision) carry 5e-7.
constexpr double kUniformStepTolerance = 1e-6;

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

std::string at(const fs::path& file, int line) { return file.string() + ":" + std::to_string(line); }

std::vector<std::string> split_ws(std::string_view s) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    const std::size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t' && s[i] != '\r') ++i;
    if (i > b) out.emplace_back(s.substr(b, i - b));
  }
  return out;
}

// OpenFOAM writes vectors as "(x y z)": the numbers are the tokens once parentheses are blanks.
std::vector<std::string> split_ws_no_parens(std::string s) {
  std::replace(s.begin(), s.end(), '(', ' ');
  std::replace(s.begin(), s.end(), ')', ' ');
  return split_ws(s);
}

bool parse_number(const std::string& s, double& v) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;  // from_chars takes no leading '+'; Fluent and CSVs may write one
  const auto [p, ec] = std::from_chars(b, e, v);
  return ec == std::errc() && p == e && std::isfinite(v);
}

double number_or_throw(const fs::path& file, int line, const std::string& column, const std::string& cell) {
  double v = 0;
  if (!parse_number(cell, v))
    throw InputError(at(file, line) + ": column '" + column + "' = '" + cell + "': expected a finite number");
  return v;
}

std::vector<std::string> read_lines(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw IoError("cannot open '" + file.string() + "'");
  std::vector<std::string> lines;
  std::string s;
  while (std::getline(in, s)) lines.push_back(s);
  return lines;
}

std::string join(const std::vector<std::string>& v, const std::string& sep = ", ") {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::string files_of(const ForceTable& t) {
  std::vector<std::string> f;
  for (const auto& p : t.files) f.push_back(p.string());
  return f.empty() ? std::string("(no file)") : join(f);
}

// A table's rows so far; appends a row after checking that time increases.
struct RowSink {
  ForceTable& t;
  void add(double time, const std::vector<double>& values, int line) {
    const int file = int(t.files.size()) - 1;
    if (!t.time_s.empty() && !(time > t.time_s.back()))
      throw InputError(at(t.files[std::size_t(file)], line) + ": time = " + format_value(time) +
                       ": expected more than " + format_value(t.time_s.back()) + " (the time at " +
                       t.where(t.rows() - 1) + ")");
    t.time_s.push_back(time);
    for (std::size_t j = 0; j < values.size(); ++j) t.columns[j].push_back(values[j]);
    t.row_file.push_back(file);
    t.row_line.push_back(line);
  }
};

void set_channels(ForceTable& t, std::vector<Channel> channels) {
  t.channels = std::move(channels);
  t.columns.assign(t.channels.size(), {});
}

// ---- OpenFOAM ------------------------------------------------------------------------------

// "# key : value" lines of a function object's header (writeFile::writeHeaderValue).
void read_header_value(const std::string& body, ForceTable& t) {
  const auto colon = body.find(':');
  if (colon == std::string::npos) return;
  const std::string key = trim(body.substr(0, colon));
  if (key.empty() || key.find_first_of(" \t") != std::string::npos) return;
  t.metadata.emplace_back(key, trim(body.substr(colon + 1)));
}

// The names inside "<word>(" … ")" of an OpenFOAM.org header: forces(pressure viscous porous)
// or localForces(pressure,viscous,porous); empty if the word is absent.
std::vector<std::string> group_names(const std::string& header, const std::string& word) {
  auto p = header.find(word + "(");
  if (p == std::string::npos) return {};
  p += word.size() + 1;
  const auto e = header.find(')', p);
  std::string inside = header.substr(p, e == std::string::npos ? std::string::npos : e - p);
  std::replace(inside.begin(), inside.end(), ',', ' ');
  return split_ws(inside);
}

ForceTable read_openfoam_file(const fs::path& file) {
  const std::vector<std::string> lines = read_lines(file);
  ForceTable t;
  t.files = {file};
  std::string title, time_header;
  int time_header_line = 0, first_data_line = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string s = trim(lines[i]);
    if (s.empty()) continue;
    if (s[0] != '#') {
      first_data_line = int(i) + 1;
      break;
    }
    const std::string body = trim(s.substr(1));
    if (title.empty() && !body.empty()) title = body;
    const auto tok = split_ws(body);
    if (!tok.empty() && tok[0] == "Time") {
      time_header = body.substr(4);
      time_header_line = int(i) + 1;
    } else {
      read_header_value(body, t);
    }
  }
  const std::string stem = file.stem().string();
  if (time_header_line == 0)
    throw InputError(at(file, 1) + ": no '# Time ...' header line: expected an OpenFOAM forces or forceCoeffs "
                     ".dat file (force.dat, moment.dat, forces.dat, coefficient.dat, forceCoeffs.dat)");
  for (const auto& [k, v] : t.metadata)
    if (k == "bins")
      throw InputError(at(file, time_header_line) + ": a binned output (bins : " + v +
                       "): expected the integrated force.dat, moment.dat, forces.dat or coefficient file");

  // The layout, and the columns each row holds after its time.
  std::vector<Channel> read_channels;  // in the order of the row's numbers
  enum class Kind { kComVectors, kOrgGroups, kCoefficients } kind = Kind::kCoefficients;
  std::vector<std::string> org_parts;  // pressure viscous [porous]
  bool org_local = false;
  if (time_header.find("forces(") != std::string::npos) {
    kind = Kind::kOrgGroups;
    org_parts = group_names(time_header, "forces");
    org_local = time_header.find("localForces(") != std::string::npos;
    for (const auto& p : org_parts)
      if (p != "pressure" && p != "viscous" && p != "porous")
        throw InputError(at(file, time_header_line) + ": force part '" + p +
                         "': expected pressure, viscous and porous in forces(...)");
    if (org_parts.size() < 2)
      throw InputError(at(file, time_header_line) + ": forces(" + join(org_parts, " ") +
                       "): expected at least pressure and viscous");
    for (const char* frame : {"", "local_"})
      for (const char* what : {"force", "moment"}) {
        if (*frame && !org_local) continue;
        for (const auto& p : org_parts)
          for (const char* c : {"x", "y", "z"})
            read_channels.push_back({std::string(frame) + what + "_" + p + "_" + c,
                                     std::string(what) == "force" ? kUnitForce : kUnitMoment});
      }
    t.format = "OpenFOAM forces, forces.dat (OpenFOAM.org; openfoam.com before v1706)";
  } else if (time_header.find("total_x") != std::string::npos) {
    kind = Kind::kComVectors;
    const bool moment = title.rfind("Moment", 0) == 0 || stem.rfind("moment", 0) == 0;
    for (const auto& n : split_ws_no_parens(time_header))
      read_channels.push_back({(moment ? "moment_" : "force_") + n, moment ? kUnitMoment : kUnitForce});
    const bool parenthesised = time_header.find("(total_x") != std::string::npos;
    t.format = std::string("OpenFOAM forces, ") + (moment ? "moment.dat" : "force.dat") +
               (parenthesised ? " (openfoam.com v1706-v2112)" : " (openfoam.com v2206+)");
  } else if (title.find("oefficients") != std::string::npos || stem.rfind("coefficient", 0) == 0 ||
             stem.rfind("forceCoeffs", 0) == 0) {
    kind = Kind::kCoefficients;
    for (const auto& n : split_ws(time_header)) read_channels.push_back({n, kUnitCoefficient});
    if (read_channels.empty())
      throw InputError(at(file, time_header_line) + ": no coefficient names after '# Time': expected e.g. Cd Cl");
    t.format = stem.rfind("forceCoeffs", 0) == 0 ? "OpenFOAM forceCoeffs, forceCoeffs.dat (OpenFOAM.org)"
                                                 : "OpenFOAM forceCoeffs, coefficient.dat (openfoam.com)";
  } else {
    throw InputError(at(file, time_header_line) + ": header '# Time" + time_header +
                     "': expected the columns of a forces (total_x ... or forces(pressure viscous)) or a "
                     "forceCoeffs file");
  }

  // The table's columns: as read, and for OpenFOAM.org's parts their total first.
  std::vector<Channel> channels;
  if (kind == Kind::kOrgGroups) {
    for (const char* what : {"force", "moment"}) {
      for (const char* c : {"x", "y", "z"})
        channels.push_back({std::string(what) + "_total_" + c, std::string(what) == "force" ? kUnitForce : kUnitMoment});
      for (const auto& ch : read_channels)
        if (ch.name.rfind(std::string(what) + "_", 0) == 0) channels.push_back(ch);
    }
    for (const auto& ch : read_channels)
      if (ch.name.rfind("local_", 0) == 0) channels.push_back(ch);
  } else {
    channels = read_channels;
  }
  set_channels(t, channels);
  RowSink sink{t};
  if (first_data_line == 0) return t;
  const std::size_t n_read = read_channels.size();
  std::vector<double> read(n_read), row(channels.size());
  for (std::size_t i = std::size_t(first_data_line - 1); i < lines.size(); ++i) {
    const int line = int(i) + 1;
    const std::string s = trim(lines[i]);
    if (s.empty() || s[0] == '#') continue;
    const auto tok = split_ws_no_parens(s);
    if (tok.empty()) throw InputError(at(file, line) + ": '" + s + "': expected a time and " + std::to_string(n_read) + " values");
    const double time = number_or_throw(file, line, "Time", tok[0]);
    if (tok.size() - 1 != n_read)
      throw InputError(at(file, line) + ": " + std::to_string(tok.size() - 1) + " values after the time: expected " +
                       std::to_string(n_read) + " (the columns of the header at line " +
                       std::to_string(time_header_line) + ")");
    for (std::size_t j = 0; j < n_read; ++j) read[j] = number_or_throw(file, line, read_channels[j].name, tok[j + 1]);
    if (kind == Kind::kOrgGroups) {
      // read: force parts (3 each), moment parts, [local ...]; row: force total, parts, moment total, parts, [local].
      const std::size_t np = org_parts.size();
      std::size_t r = 0;
      for (std::size_t w = 0; w < 2; ++w) {
        const std::size_t base = w * 3 * np;
        for (std::size_t c = 0; c < 3; ++c) {
          double sum = 0;
          for (std::size_t p = 0; p < np; ++p) sum += read[base + 3 * p + c];
          row[r++] = sum;
        }
        for (std::size_t k = 0; k < 3 * np; ++k) row[r++] = read[base + k];
      }
      for (std::size_t k = 6 * np; k < n_read; ++k) row[r++] = read[k];
    } else {
      row = read;
    }
    sink.add(time, row, line);
  }
  return t;
}

// force.dat and moment.dat of one start time, side by side.
ForceTable join_columns(ForceTable a, const ForceTable& b) {
  if (a.time_s != b.time_s) {
    std::size_t i = 0;
    while (i < a.rows() && i < b.rows() && a.time_s[i] == b.time_s[i]) ++i;
    const std::string where_b = i < b.rows() ? b.where(i) : b.files.front().string() + ": (end)";
    throw InputError(where_b + ": times differ from those of " + a.files.front().string() + " from row " +
                     std::to_string(i + 1) + ": expected the force and moment files of one run");
  }
  a.files.push_back(b.files.front());
  a.format += " + " + b.format.substr(b.format.find(", ") + 2);
  for (std::size_t j = 0; j < b.channels.size(); ++j) {
    a.channels.push_back(b.channels[j]);
    a.columns.push_back(b.columns[j]);
  }
  return a;
}

// The .dat files of one start-time directory for `base`: base.dat, then base_<time>.dat, which
// OpenFOAM (openfoam.com's writeFile::newFileAtTime) writes when a second run starts at the
// same time and base.dat exists: it is the later run.
std::vector<fs::path> dat_files(const fs::path& dir, const std::string& base) {
  std::vector<fs::path> out;
  if (fs::is_regular_file(dir / (base + ".dat"))) out.push_back(dir / (base + ".dat"));
  const fs::path again = dir / (base + "_" + dir.filename().string() + ".dat");
  if (fs::is_regular_file(again)) out.push_back(again);
  return out;
}

ForceTable read_openfoam_directory(const fs::path& dir) {
  std::vector<std::pair<double, fs::path>> times;
  for (const auto& e : fs::directory_iterator(dir)) {
    double v = 0;
    if (e.is_directory() && parse_number(e.path().filename().string(), v)) times.emplace_back(v, e.path());
  }
  if (times.empty()) times.emplace_back(0.0, dir);  // a start-time directory itself
  std::sort(times.begin(), times.end());
  static const std::vector<std::string> kBases = {"force", "forces", "coefficient", "forceCoeffs"};
  std::string base;
  for (const auto& b : kBases)
    for (const auto& [t, d] : times)
      if (base.empty() && !dat_files(d, b).empty()) base = b;
  if (base.empty()) {
    std::vector<std::string> names;
    for (const auto& [t, d] : times) names.push_back(d.filename().string());
    throw InputError(dir.string() + ": no force.dat, moment.dat, forces.dat, coefficient.dat or forceCoeffs.dat in " +
                     (times.size() == 1 && times.front().second == dir ? std::string("it")
                                                                       : "its start-time directories " + join(names)) +
                     ": expected the output of a forces or forceCoeffs function object");
  }
  std::vector<ForceTable> parts;
  for (const auto& [t, d] : times) {
    const auto files = dat_files(d, base);
    if (files.empty())
      throw InputError(d.string() + ": no " + base + ".dat: expected one in every start-time directory of " +
                       dir.string() + " (another holds one)");
    const auto moments = base == "force" ? dat_files(d, "moment") : std::vector<fs::path>{};
    for (std::size_t k = 0; k < files.size(); ++k) {
      ForceTable part = read_openfoam_file(files[k]);
      if (k < moments.size()) part = join_columns(std::move(part), read_openfoam_file(moments[k]));
      parts.push_back(std::move(part));
    }
  }
  return merge_restarts(std::move(parts));
}

// ---- Fluent ----------------------------------------------------------------------------------

std::vector<std::string> quoted_strings(const std::string& s) {
  std::vector<std::string> out;
  std::size_t p = 0;
  while ((p = s.find('"', p)) != std::string::npos) {
    const auto e = s.find('"', p + 1);
    if (e == std::string::npos) break;
    out.push_back(s.substr(p + 1, e - p - 1));
    p = e + 1;
  }
  return out;
}

// ---- CSV -------------------------------------------------------------------------------------

struct NameUnit {
  std::string name, unit, base;  // base: the name less its unit, for recognising the time
};

NameUnit split_unit(const std::string& header) {
  const std::string h = trim(header);
  // "lift [N]", "lift[N]", "y (m)": a bracketed unit ends the name; "Cl(f)" (no blank) is a name.
  if (!h.empty() && h.back() == ']') {
    const auto b = h.rfind('[');
    if (b != std::string::npos) {
      const std::string name = trim(h.substr(0, b));
      return {name, trim(h.substr(b + 1, h.size() - b - 2)), name};
    }
  }
  if (!h.empty() && h.back() == ')') {
    const auto b = h.rfind('(');
    if (b != std::string::npos && b > 0 && (h[b - 1] == ' ' || h[b - 1] == '\t')) {
      const std::string name = trim(h.substr(0, b));
      return {name, trim(h.substr(b + 1, h.size() - b - 2)), name};
    }
  }
  // panto's suffixes, longest first.
  static const std::vector<std::pair<std::string, std::string>> kSuffixes = {
      {"_Nm_per_m", "N*m/m"}, {"_N_per_m", "N/m"}, {"_mps2", "m/s^2"}, {"_mps", "m/s"}, {"_rad", "rad"},
      {"_deg", "deg"},        {"_Nm", "N*m"},      {"_ms", "ms"},      {"_mm", "mm"},   {"_Pa", "Pa"},
      {"_Hz", "Hz"},          {"_N", "N"},         {"_m", "m"},        {"_s", "s"}};
  for (const auto& [suffix, unit] : kSuffixes)
    if (h.size() > suffix.size() && h.compare(h.size() - suffix.size(), suffix.size(), suffix) == 0)
      return {h, unit, h.substr(0, h.size() - suffix.size())};
  return {h, "", h};
}

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

// ---- ForceTable ------------------------------------------------------------------------------

bool ForceTable::has(const std::string& name) const {
  return std::any_of(channels.begin(), channels.end(), [&](const Channel& c) { return c.name == name; });
}

std::size_t ForceTable::index(const std::string& name) const {
  for (std::size_t j = 0; j < channels.size(); ++j)
    if (channels[j].name == name) return j;
  std::vector<std::string> names;
  for (const auto& c : channels) names.push_back(c.name);
  throw InputError(files_of(*this) + ": no column '" + name + "': expected one of " + join(names));
}

const std::string& ForceTable::meta(const std::string& key) const {
  for (const auto& [k, v] : metadata)
    if (k == key) return v;
  throw InputError(files_of(*this) + ": no header value '" + key + "': expected one (as OpenFOAM's forceCoeffs writes)");
}

std::string ForceTable::where(std::size_t row) const {
  if (row >= rows() || row_file[row] < 0 || std::size_t(row_file[row]) >= files.size()) return files_of(*this);
  return at(files[std::size_t(row_file[row])], row_line[row]);
}

void ForceTable::add_column(Channel channel, std::vector<double> values) {
  PANTO_CHECK(values.size() == rows(), "column '" + channel.name + "' of another length than the table");
  PANTO_CHECK(!has(channel.name), "a second column '" + channel.name + "'");
  channels.push_back(std::move(channel));
  columns.push_back(std::move(values));
}

// ---- readers ---------------------------------------------------------------------------------

ForceTable read_openfoam(const fs::path& path) {
  if (fs::is_directory(path)) return read_openfoam_directory(path);
  if (!fs::is_regular_file(path)) throw IoError("cannot open '" + path.string() + "': no such file or directory");
  return read_openfoam_file(path);
}

ForceTable read_fluent_report(const fs::path& file, const FluentReportOptions& options) {
  const std::vector<std::string> lines = read_lines(file);
  std::vector<ForceTable> parts;
  std::vector<std::string> names;
  int names_line = 0;
  std::size_t time_col = 0, step_col = 0;
  bool has_time = false, has_step = false;
  std::vector<std::size_t> value_cols;
  const auto new_part = [&] {
    ForceTable t;
    t.files = {file};
    t.format = "Fluent report file";
    std::vector<Channel> ch;
    for (std::size_t j : value_cols) {
      const auto u = options.units.find(names[j]);
      ch.push_back({names[j], u != options.units.end() ? u->second : names[j] == "delta-time" ? "s" : ""});
    }
    set_channels(t, ch);
    parts.push_back(std::move(t));
  };
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int line = int(i) + 1;
    const std::string s = trim(lines[i]);
    if (s.empty()) continue;
    if (s[0] == '"') continue;  // the title, and the description line some versions add
    if (s[0] == '(') {
      const auto q = quoted_strings(s);
      if (q.empty())
        throw InputError(at(file, line) + ": '" + s + "': expected the quoted column names (\"Time Step\" ...)");
      if (!names.empty()) {  // the header again: a restart appended to the file
        if (q != names)
          throw InputError(at(file, line) + ": columns (" + join(q, " ") + ") differ from those at line " +
                           std::to_string(names_line) + ": expected one report's columns throughout");
        new_part();
        continue;
      }
      names = q;
      names_line = line;
      for (std::size_t j = 0; j < names.size(); ++j) {
        if (names[j] == "flow-time") {
          time_col = j;
          has_time = true;
        } else if (names[j] == "Time Step") {
          step_col = j;
          has_step = true;
        } else if (names[j] != "Iteration") {
          value_cols.push_back(j);
        }
      }
      if (!has_time && !(has_step && options.time_step_s > 0))
        throw InputError(at(file, line) + ": columns (" + join(names, " ") +
                         "): expected \"flow-time\" (or \"Time Step\" with FluentReportOptions::time_step_s); a steady "
                         "report has no time");
      new_part();
      continue;
    }
    if (names.empty())
      throw InputError(at(file, line) + ": '" + s.substr(0, 40) +
                       "': expected a Fluent report file (a quoted title, then (\"Time Step\" ... \"flow-time\"))");
    const auto tok = split_ws(s);
    if (tok.size() != names.size())
      throw InputError(at(file, line) + ": " + std::to_string(tok.size()) + " values: expected " +
                       std::to_string(names.size()) + " (the columns at line " + std::to_string(names_line) + ")");
    const double time = has_time ? number_or_throw(file, line, names[time_col], tok[time_col])
                                 : number_or_throw(file, line, names[step_col], tok[step_col]) * options.time_step_s;
    std::vector<double> row;
    for (std::size_t j : value_cols) row.push_back(number_or_throw(file, line, names[j], tok[j]));
    ForceTable& t = parts.back();
    if (!t.time_s.empty() && time == t.time_s.back()) {  // another iteration of the same time step
      for (std::size_t k = 0; k < row.size(); ++k) t.columns[k].back() = row[k];
      t.row_line.back() = line;
      continue;
    }
    RowSink{t}.add(time, row, line);
  }
  if (names.empty())
    throw InputError(at(file, 1) + ": no column line: expected a Fluent report file (a quoted title, then "
                     "(\"Time Step\" ... \"flow-time\"))");
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string s = trim(lines[i]);
    if (!s.empty() && s[0] == '"') {
      const auto q = quoted_strings(s);
      for (auto& p : parts) p.metadata.emplace_back("title", q.empty() ? s : q.front());
      break;
    }
  }
  return merge_restarts(std::move(parts));
}

ForceTable read_force_csv(const fs::path& file) {
  const CsvTable csv = read_csv(file);
  // The lines of the header and of each row, as read_csv reads them (blank and '#' lines skipped).
  std::vector<int> line_of;
  {
    const auto lines = read_lines(file);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const std::string s = trim(lines[i]);
      if (!s.empty() && s[0] != '#') line_of.push_back(int(i) + 1);
    }
  }
  const int header_line = line_of.empty() ? 1 : line_of.front();
  ForceTable t;
  t.files = {file};
  t.format = "CSV";
  t.metadata = csv.metadata;
  std::size_t time_col = csv.names.size();
  double time_scale = 1;
  std::vector<Channel> ch;
  std::vector<std::size_t> cols;
  for (std::size_t j = 0; j < csv.names.size(); ++j) {
    const NameUnit nu = split_unit(csv.names[j]);
    const std::string b = lower(nu.base);
    if (time_col == csv.names.size() && (b == "time" || b == "t" || b == "flow-time")) {
      if (nu.unit != "s" && nu.unit != "ms")
        throw InputError(at(file, header_line) + ": column '" + csv.names[j] + "' = time in '" + nu.unit +
                         "': expected seconds (time_s, 'time [s]', or ms)");
      time_col = j;
      time_scale = nu.unit == "ms" ? 1e-3 : 1.0;
      continue;
    }
    ch.push_back({nu.name, nu.unit});
    cols.push_back(j);
  }
  if (time_col == csv.names.size())
    throw InputError(at(file, header_line) + ": columns " + join(csv.names) +
                     ": expected a time column (time_s, 'time [s]', 'time (s)')");
  set_channels(t, ch);
  RowSink sink{t};
  std::vector<double> row(cols.size());
  for (std::size_t i = 0; i < csv.rows(); ++i) {
    for (std::size_t k = 0; k < cols.size(); ++k) row[k] = csv.columns[cols[k]][i];
    const int line = i + 1 < line_of.size() ? line_of[i + 1] : 0;
    if (!std::isfinite(csv.columns[time_col][i]))
      throw InputError(at(file, line) + ": column '" + csv.names[time_col] + "' = " +
                       format_value(csv.columns[time_col][i]) + ": expected a finite time");
    for (std::size_t k = 0; k < cols.size(); ++k)
      if (!std::isfinite(row[k]))
        throw InputError(at(file, line) + ": column '" + csv.names[cols[k]] + "' = " + format_value(row[k]) +
                         ": expected a finite number");
    sink.add(csv.columns[time_col][i] * time_scale, row, line);
  }
  return t;
}

ForceTable read_force_history(const fs::path& path, const FluentReportOptions& fluent) {
  if (fs::is_directory(path) || path.extension() == ".dat") return read_openfoam(path);
  if (!fs::is_regular_file(path)) throw IoError("cannot open '" + path.string() + "': no such file or directory");
  const auto lines = read_lines(path);
  std::size_t i = 0;
  while (i < lines.size() && trim(lines[i]).empty()) ++i;
  const std::string first = i < lines.size() ? trim(lines[i]) : "";
  if (!first.empty() && (first[0] == '"' || first[0] == '(')) return read_fluent_report(path, fluent);
  if (path.extension() == ".csv") return read_force_csv(path);
  throw InputError(at(path, int(i) + 1) + ": '" + first.substr(0, 40) +
                   "': unknown format: expected an OpenFOAM postProcessing directory or .dat file, a Fluent report "
                   "file (a quoted title line) or a .csv with a header row");
}

// ---- merging, pairing, resampling -------------------------------------------------------------

ForceTable merge_restarts(std::vector<ForceTable> parts) {
  PANTO_CHECK(!parts.empty(), "merge of no tables");
  ForceTable out = std::move(parts.front());
  for (std::size_t k = 1; k < parts.size(); ++k) {
    ForceTable& p = parts[k];
    const std::string pf = p.files.empty() ? "(no file)" : p.files.front().string();
    if (p.channels.size() != out.channels.size() ||
        !std::equal(p.channels.begin(), p.channels.end(), out.channels.begin(),
                    [](const Channel& a, const Channel& b) { return a.name == b.name && a.unit == b.unit; })) {
      std::vector<std::string> here, there;
      for (const auto& c : p.channels)
        if (!out.has(c.name) || out.unit(c.name) != c.unit) here.push_back(c.name + " [" + c.unit + "]");
      for (const auto& c : out.channels)
        if (!p.has(c.name) || p.unit(c.name) != c.unit) there.push_back(c.name + " [" + c.unit + "]");
      std::vector<std::string> clauses;
      if (!here.empty()) clauses.push_back(join(here) + " only here");
      if (!there.empty()) clauses.push_back(join(there) + " only in " + out.files.front().string());
      if (clauses.empty()) clauses.push_back("in another order");
      throw InputError(pf + ": columns " + join(clauses, "; ") + ": expected the same columns in the restarts of one run");
    }
    for (const auto& [key, value] : p.metadata)
      for (const auto& [k0, v0] : out.metadata)
        if (key == k0 && value != v0)
          throw InputError(pf + ": header " + key + " = " + value + ": expected " + v0 + " as in " +
                           out.files.front().string() + " (restarts of one run)");
    if (!p.time_s.empty()) {
      // Later wins: the earlier rows from the later part's first time on are dropped.
      const auto cut = std::size_t(std::lower_bound(out.time_s.begin(), out.time_s.end(), p.time_s.front()) -
                                   out.time_s.begin());
      out.time_s.resize(cut);
      out.row_file.resize(cut);
      out.row_line.resize(cut);
      for (auto& c : out.columns) c.resize(cut);
    }
    for (const auto& f : p.files)
      if (std::find(out.files.begin(), out.files.end(), f) == out.files.end()) out.files.push_back(f);
    for (std::size_t i = 0; i < p.rows(); ++i) {
      const auto& f = p.files[std::size_t(p.row_file[i])];
      const int fi = int(std::find(out.files.begin(), out.files.end(), f) - out.files.begin());
      out.time_s.push_back(p.time_s[i]);
      out.row_file.push_back(fi);
      out.row_line.push_back(p.row_line[i]);
      for (std::size_t j = 0; j < out.columns.size(); ++j) out.columns[j].push_back(p.columns[j][i]);
    }
  }
  for (std::size_t i = 1; i < out.rows(); ++i)
    if (!(out.time_s[i] > out.time_s[i - 1]))
      throw InputError(out.where(i) + ": time = " + format_value(out.time_s[i]) + ": expected more than " +
                       format_value(out.time_s[i - 1]) + " (the time at " + out.where(i - 1) + ") after merging restarts");
  return out;
}

double reference_force_N(const ForceTable& t, double density_kg_per_m3) {
  if (!(density_kg_per_m3 > 0)) throw InputError("density_kg_per_m3", format_value(density_kg_per_m3), "must be > 0");
  auto number = [&](const std::string& key) {
    double v = 0;
    const std::string& s = t.meta(key);
    if (!parse_number(s, v) || !(v > 0))
      throw InputError(files_of(t) + ": header " + key + " = " + s + ": expected a number > 0");
    return v;
  };
  const double U = number("magUInf"), A = number("Aref");
  return 0.5 * density_kg_per_m3 * U * U * A;
}

ForceTable forces_from_coefficients(const ForceTable& t, double reference_force, double reference_length_m) {
  if (!(reference_force > 0)) throw InputError("reference_force_N", format_value(reference_force), "must be > 0");
  if (!(reference_length_m > 0))
    throw InputError("reference_length_m", format_value(reference_length_m), "must be > 0 (OpenFOAM's lRef)");
  ForceTable out = t;
  for (std::size_t j = 0; j < t.channels.size(); ++j) {
    const Channel& c = t.channels[j];
    if (c.unit != kUnitCoefficient || c.name.empty() || c.name[0] != 'C') continue;
    const bool moment = c.name.rfind("Cm", 0) == 0;
    const double scale = moment ? reference_force * reference_length_m : reference_force;
    std::vector<double> v(t.columns[j]);
    for (double& x : v) x *= scale;
    out.add_column({moment ? "M" + c.name.substr(2) : "F" + c.name.substr(1), moment ? kUnitMoment : kUnitForce},
                   std::move(v));
  }
  return out;
}

ForceTable per_span(const ForceTable& t, double span_m) {
  if (!(span_m > 0)) throw InputError("span_m", format_value(span_m), "must be > 0 (the 2D case's depth)");
  ForceTable out = t;
  for (std::size_t j = 0; j < out.channels.size(); ++j) {
    std::string& u = out.channels[j].unit;
    if (u != kUnitForce && u != kUnitMoment) continue;
    u += "/m";
    for (double& x : out.columns[j]) x /= span_m;
  }
  return out;
}

ForceTable between(const ForceTable& t, double t_min_s, double t_max_s) {
  ForceTable out = t;
  out.time_s.clear();
  out.row_file.clear();
  out.row_line.clear();
  for (auto& c : out.columns) c.clear();
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (t.time_s[i] < t_min_s || t.time_s[i] > t_max_s) continue;
    out.time_s.push_back(t.time_s[i]);
    out.row_file.push_back(t.row_file[i]);
    out.row_line.push_back(t.row_line[i]);
    for (std::size_t j = 0; j < t.columns.size(); ++j) out.columns[j].push_back(t.columns[j][i]);
  }
  return out;
}

ForceTable pair_motion(const ForceTable& forces, const ForceTable& motion, double tol,
                       const std::vector<std::string>& motion_columns) {
  if (!(tol >= 0)) throw InputError("tolerance_s", format_value(tol), "must be >= 0");
  if (motion.rows() < 2)
    throw InputError(files_of(motion) + ": " + std::to_string(motion.rows()) +
                     " rows of motion: expected at least 2 to interpolate");
  std::vector<std::size_t> cols;
  if (motion_columns.empty())
    for (std::size_t j = 0; j < motion.channels.size(); ++j) cols.push_back(j);
  else
    for (const auto& n : motion_columns) cols.push_back(motion.index(n));
  for (std::size_t j : cols)
    if (forces.has(motion.channels[j].name))
      throw InputError(files_of(motion) + ": motion column '" + motion.channels[j].name + "': also a column of " +
                       files_of(forces) + ": expected distinct names");
  const auto& tm = motion.time_s;
  const double t0 = tm.front(), t1 = tm.back();
  std::vector<std::vector<double>> out(cols.size(), std::vector<double>(forces.rows()));
  std::size_t seg = 0;  // tm[seg] <= t < tm[seg + 1], the force times increasing
  for (std::size_t i = 0; i < forces.rows(); ++i) {
    const double t = forces.time_s[i];
    if (t < t0 - tol || t > t1 + tol)
      throw InputError(forces.where(i) + ": time = " + format_value(t) + ": outside the motion's times [" +
                       format_value(t0) + ", " + format_value(t1) + "] s of " + files_of(motion) +
                       " by more than the tolerance " + format_value(tol) +
                       " s: expected forces within the motion (crop them with between)");
    while (seg + 2 < tm.size() && tm[seg + 1] <= t) ++seg;
    const double w = (t - tm[seg]) / (tm[seg + 1] - tm[seg]);
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const auto& y = motion.columns[cols[k]];
      out[k][i] = y[seg] + (y[seg + 1] - y[seg]) * w;
    }
  }
  ForceTable paired = forces;
  paired.format += ", with the motion of " + motion.format;
  for (const auto& f : motion.files) paired.files.push_back(f);
  for (std::size_t k = 0; k < cols.size(); ++k) paired.add_column(motion.channels[cols[k]], std::move(out[k]));
  return paired;
}

ForceTable resample(const ForceTable& t, double Ts, double fraction) {
  if (!(Ts > 0)) throw InputError("sample_time_s", format_value(Ts), "must be > 0");
  const std::size_t n = t.rows();
  if (n < 2)
    throw InputError(files_of(t) + ": " + std::to_string(n) + " rows: expected at least 2 to resample");
  const double span = t.time_s.back() - t.time_s.front();
  const double h = span / double(n - 1);
  double dt_max = 0, dev = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const double d = t.time_s[i] - t.time_s[i - 1];
    dt_max = std::max(dt_max, d);
    dev = std::max(dev, std::abs(d - h));
  }
  const double ratio = Ts / h;
  long M = std::lround(ratio);
  std::vector<std::vector<double>> raw;
  if (dev <= kUniformStepTolerance * h && M >= 1 && std::abs(ratio - double(M)) <= kUniformStepTolerance * ratio) {
    raw = t.columns;  // already on a grid of step Ts/M (to the times' printed precision)
  } else {
    M = std::max(1L, long(std::ceil(Ts / dt_max - 1e-9)));
    const double hf = Ts / double(M);
    const std::size_t nf = std::size_t(std::floor(span / hf + 1e-9)) + 1;
    raw.assign(t.columns.size(), std::vector<double>(nf));
    std::size_t seg = 0;
    for (std::size_t k = 0; k < nf; ++k) {
      const double tk = t.time_s.front() + double(k) * hf;
      while (seg + 2 < n && t.time_s[seg + 1] <= tk) ++seg;
      const double w = (tk - t.time_s[seg]) / (t.time_s[seg + 1] - t.time_s[seg]);
      for (std::size_t j = 0; j < raw.size(); ++j)
        raw[j][k] = t.columns[j][seg] + (t.columns[j][seg + 1] - t.columns[j][seg]) * w;
    }
  }
  const std::size_t nr = raw.empty() ? std::size_t(std::floor(span / (Ts / double(M)) + 1e-9)) + 1 : raw.front().size();
  TrainingRun r{"resample", "", Eigen::MatrixXd(Eigen::Index(nr), 0), Eigen::MatrixXd(Eigen::Index(nr), Eigen::Index(raw.size()))};
  for (std::size_t j = 0; j < raw.size(); ++j)
    for (std::size_t k = 0; k < nr; ++k) r.y(Eigen::Index(k), Eigen::Index(j)) = raw[j][k];
  const TrainingRun d = decimate(r, Ts / double(M), Ts, fraction);
  ForceTable out = t;
  out.format += ", resampled to " + format_value(Ts) + " s";
  out.time_s.clear();
  out.row_file.clear();
  out.row_line.clear();
  std::size_t near = 0;
  for (Eigen::Index k = 0; k < d.y.rows(); ++k) {
    const double tk = t.time_s.front() + double(k) * Ts;
    out.time_s.push_back(tk);
    while (near + 1 < n && std::abs(t.time_s[near + 1] - tk) <= std::abs(t.time_s[near] - tk)) ++near;
    out.row_file.push_back(t.row_file[near]);
    out.row_line.push_back(t.row_line[near]);
  }
  for (std::size_t j = 0; j < out.columns.size(); ++j) {
    out.columns[j].resize(std::size_t(d.y.rows()));
    for (Eigen::Index k = 0; k < d.y.rows(); ++k) out.columns[j][std::size_t(k)] = d.y(k, Eigen::Index(j));
  }
  return out;
}

TrainingRun to_training_run(const ForceTable& table, const TrainingSet& set, const std::vector<std::string>& inputs,
                            const std::vector<std::string>& outputs, std::string run_name, std::string case_hash,
                            double fraction) {
  const std::string f = "training.runs['" + run_name + "']";
  if (inputs.size() != set.inputs().size())
    throw InputError(f + ".inputs", std::to_string(inputs.size()) + " columns",
                     "expected " + std::to_string(set.inputs().size()) + " (the set's inputs)");
  if (outputs.size() != set.outputs().size())
    throw InputError(f + ".outputs", std::to_string(outputs.size()) + " columns",
                     "expected " + std::to_string(set.outputs().size()) + " (the set's outputs)");
  auto check = [&](const std::string& column, const Channel& channel, const char* role) {
    const std::size_t j = table.index(column);
    const std::string& u = table.channels[j].unit;
    if (u != channel.unit)
      throw InputError(files_of(table) + ": column '" + column + "' in " + (u.empty() ? "an unstated unit" : u) +
                       ": expected " + channel.unit + " for the training " + role + " '" + channel.name +
                       "' (per_span turns a 2D case's N into N/m; Fluent units come with FluentReportOptions::units)");
    return j;
  };
  std::vector<std::size_t> ju, jy;
  for (std::size_t i = 0; i < inputs.size(); ++i) ju.push_back(check(inputs[i], set.inputs()[i], "input"));
  for (std::size_t i = 0; i < outputs.size(); ++i) jy.push_back(check(outputs[i], set.outputs()[i], "output"));
  const ForceTable r = resample(table, set.sample_time_s(), fraction);
  const auto n = Eigen::Index(r.rows());
  TrainingRun run{std::move(run_name), std::move(case_hash), Eigen::MatrixXd(n, Eigen::Index(ju.size())),
                  Eigen::MatrixXd(n, Eigen::Index(jy.size()))};
  for (Eigen::Index k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < ju.size(); ++i) run.u(k, Eigen::Index(i)) = r.columns[ju[i]][std::size_t(k)];
    for (std::size_t i = 0; i < jy.size(); ++i) run.y(k, Eigen::Index(i)) = r.columns[jy[i]][std::size_t(k)];
  }
  return run;
}

}  // namespace panto::fit
