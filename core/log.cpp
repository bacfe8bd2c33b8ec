#include "core/log.h"

#include <iostream>

#include "core/error.h"

namespace panto {

void Log::open_file(const std::filesystem::path& file) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  file_.open(file, std::ios::app);
  if (!file_) throw IoError("cannot write log file '" + file.string() + "'");
}

void Log::info(const std::string& line) {
  std::lock_guard lock(mutex_);
  if (!quiet_) std::cout << line << std::endl;
  if (file_) file_ << line << std::endl;
}

void Log::warn(const std::string& line) {
  std::lock_guard lock(mutex_);
  if (!quiet_) std::cerr << "warning: " << line << std::endl;
  if (file_) file_ << "warning: " << line << std::endl;
}

void Log::detail(const std::string& line) {
  std::lock_guard lock(mutex_);
  if (file_) file_ << line << std::endl;
}

}  // namespace panto
