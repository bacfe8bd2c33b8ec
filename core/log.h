// Logging to the terminal and to RUN/log.txt at once ("what the terminal showed").
#pragma once

#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>

namespace panto {

class Log {
 public:
  /// Terminal only (stderr) until `open_file` is called.
  Log() = default;
  explicit Log(const std::filesystem::path& file) { open_file(file); }
  void open_file(const std::filesystem::path& file);
  /// A line to the terminal (stdout) and the file.
  void info(const std::string& line);
  /// A line to the terminal (stderr) and the file, prefixed "warning: ".
  void warn(const std::string& line);
  /// To the file only (details the terminal does not need).
  void detail(const std::string& line);
  /// Silences the terminal (sweep points log only to their own file).
  void set_quiet(bool quiet) { quiet_ = quiet; }
  bool quiet() const { return quiet_; }

 private:
  std::mutex mutex_;
  std::ofstream file_;
  bool quiet_ = false;
};

}  // namespace panto
