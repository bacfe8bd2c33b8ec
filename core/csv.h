// CSV time series with units in the header (DESIGN.md "Files a run writes"):
//   # key: value            metadata lines first
//   time_s,contact_force_N   one header row, each name ends in its unit
//   0,157.3                  rows of numbers
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace panto {

/// A numeric table read from or written to CSV; columns by name.
struct CsvTable {
  std::vector<std::pair<std::string, std::string>> metadata;  ///< "# key: value" lines, in order
  std::vector<std::string> names;                             ///< header, e.g. "time_s"
  std::vector<std::vector<double>> columns;                   ///< columns[j][i] = row i of column j

  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  bool has(const std::string& name) const;
  /// Column by exact header name; throws InputError naming the file's columns if absent.
  const std::vector<double>& column(const std::string& name) const;
  void add_column(std::string name, std::vector<double> values);
};

/// Splits one CSV line at commas, trimming blanks around each cell ("a, b," → a, b, "").
std::vector<std::string> split_csv_line(const std::string& line);

/// Reads a numeric CSV (comma separated, '#' lines are metadata "key: value" or comments).
/// Errors name the file, the line and what was expected.
CsvTable read_csv(const std::filesystem::path& path);

/// The same for a file another process may have stopped writing mid-row (a run killed
/// between its flushes): a last line without its newline is not read.
CsvTable read_csv_whole_lines(const std::filesystem::path& path);

/// Writes the table; numbers with 17 significant digits so a round trip is exact.
void write_csv(const std::filesystem::path& path, const CsvTable& table);

/// Streams rows as they are produced, flushing every `flush_every` rows so a run that stops
/// early keeps what it had written.
class CsvWriter {
 public:
  CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& names,
            const std::vector<std::pair<std::string, std::string>>& metadata = {},
            int flush_every = 1000);
  /// Throws IoError naming the file and the OS error when a write fails (a full disk, a
  /// file-size limit, a read-only file system).
  void row(const std::vector<double>& values);
  void flush();
  /// Flushes and closes; a writer left open flushes in its destructor, where a failure
  /// cannot be reported: close() is the end of a table whose writes must be known good.
  void close();

 private:
  [[noreturn]] void fail() const;
  std::filesystem::path path_;
  std::ofstream out_;
  std::size_t width_;
  int flush_every_;
  int since_flush_ = 0;
};

}  // namespace panto
