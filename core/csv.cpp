#include "core/csv.h"

#include <cerrno>
#include <cstring>

#include <charconv>
#include <cstdio>
#include <iterator>
#include <sstream>

#include "core/error.h"

namespace panto {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

namespace {

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

bool CsvTable::has(const std::string& name) const {
  for (const auto& n : names)
    if (n == name) return true;
  return false;
}

const std::vector<double>& CsvTable::column(const std::string& name) const {
  for (std::size_t j = 0; j < names.size(); ++j)
    if (names[j] == name) return columns[j];
  std::string all;
  for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
  throw InputError("column '" + name + "' not found; the table has: " + all);
}

void CsvTable::add_column(std::string name, std::vector<double> values) {
  PANTO_CHECK(columns.empty() || values.size() == rows(), "column length mismatch for " + name);
  names.push_back(std::move(name));
  columns.push_back(std::move(values));
}

namespace {

CsvTable parse_csv(std::istream& in, const std::filesystem::path& path);

}  // namespace

CsvTable read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError("file", "'" + path.string() + "'", std::string("a readable file (") + std::strerror(errno) + ")");
  return parse_csv(in, path);
}

CsvTable read_csv_whole_lines(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("file", "'" + path.string() + "'", std::string("a readable file (") + std::strerror(errno) + ")");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  if (!text.empty() && text.back() != '\n') text.erase(text.find_last_of('\n') == std::string::npos ? 0 : text.find_last_of('\n') + 1);
  std::istringstream lines(text);
  return parse_csv(lines, path);
}

namespace {

CsvTable parse_csv(std::istream& in, const std::filesystem::path& path) {
  CsvTable t;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string s = trim(line);
    if (s.empty()) continue;
    if (s[0] == '#') {
      const std::string body = trim(s.substr(1));
      const auto colon = body.find(':');
      if (colon != std::string::npos)
        t.metadata.emplace_back(trim(body.substr(0, colon)), trim(body.substr(colon + 1)));
      continue;
    }
    auto cells = split_csv_line(s);
    if (t.names.empty()) {
      t.names = cells;
      t.columns.assign(cells.size(), {});
      continue;
    }
    if (cells.size() != t.names.size())
      throw InputError(path.string() + ":" + std::to_string(lineno) + ": " +
                       std::to_string(cells.size()) + " values, expected " +
                       std::to_string(t.names.size()) + " (one per header column)");
    for (std::size_t j = 0; j < cells.size(); ++j) {
      double v = 0;
      const char* b = cells[j].data();
      const char* e = b + cells[j].size();
      auto [p, ec] = std::from_chars(b, e, v);
      if (ec != std::errc() || p != e)
        throw InputError(path.string() + ":" + std::to_string(lineno) + ": column '" +
                         t.names[j] + "' = '" + cells[j] + "': expected a number");
      t.columns[j].push_back(v);
    }
  }
  if (t.names.empty()) throw InputError(path.string() + ": no header row: expected a CSV table");
  return t;
}

}  // namespace

void write_csv(const std::filesystem::path& path, const CsvTable& table) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path);
  if (!out) throw IoError("cannot write CSV file '" + path.string() + "'");
  for (const auto& [k, v] : table.metadata) out << "# " << k << ": " << v << "\n";
  for (std::size_t j = 0; j < table.names.size(); ++j) out << (j ? "," : "") << table.names[j];
  out << "\n";
  for (std::size_t i = 0; i < table.rows(); ++i) {
    for (std::size_t j = 0; j < table.columns.size(); ++j)
      out << (j ? "," : "") << format_number(table.columns[j][i]);
    out << "\n";
  }
  out.close();
  if (!out) throw IoError("cannot write '" + path.string() + "': " + std::strerror(errno));
}

CsvWriter::CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& names,
                     const std::vector<std::pair<std::string, std::string>>& metadata,
                     int flush_every)
    : path_(path), width_(names.size()), flush_every_(flush_every) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  out_.open(path);
  if (!out_) throw IoError("cannot write CSV file '" + path.string() + "'");
  for (const auto& [k, v] : metadata) out_ << "# " << k << ": " << v << "\n";
  for (std::size_t j = 0; j < names.size(); ++j) out_ << (j ? "," : "") << names[j];
  out_ << "\n";
}

void CsvWriter::row(const std::vector<double>& values) {
  PANTO_CHECK(values.size() == width_, "CSV row width mismatch in " + path_.string());
  for (std::size_t j = 0; j < values.size(); ++j) out_ << (j ? "," : "") << format_number(values[j]);
  out_ << "\n";
  if (++since_flush_ >= flush_every_) {
    flush();
    since_flush_ = 0;
  } else if (!out_) {
    fail();
  }
}

void CsvWriter::flush() {
  out_.flush();
  if (!out_) fail();
}

void CsvWriter::close() {
  flush();
  out_.close();
  if (!out_) fail();
}

void CsvWriter::fail() const {
  // errno of the write that failed: EFBIG (a file-size limit), ENOSPC (disk full), EROFS, EACCES
  throw IoError("cannot write '" + path_.string() + "': " + std::strerror(errno));
}

}  // namespace panto
