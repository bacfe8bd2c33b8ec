#include "core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace panto {

Progress::Progress(std::string label, double total, bool quiet, double done_before)
    : label_(std::move(label)),
      total_(total),
      done_before_(done_before),
      quiet_(quiet),
      tty_(isatty(STDOUT_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

std::string Progress::format_duration(double s) {
  char buf[64];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%d min %02d s", int(s / 60), int(std::fmod(s, 60.0)));
  else
    std::snprintf(buf, sizeof buf, "%d h %02d min", int(s / 3600), int(std::fmod(s, 3600.0) / 60));
  return buf;
}

void Progress::update(double done) {
  if (quiet_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (since < (tty_ ? tty_interval_s_ : plain_interval_s_)) return;
  last_print_ = now;
  print(done, false);
}

void Progress::print(double done, bool final) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double frac = total_ > 0 ? std::min(1.0, done / total_) : 1.0;
  std::string line = label_ + " " + std::to_string(int(std::round(100 * frac))) + " %";
  if (final) {
    line += ", " + format_duration(elapsed);
  } else if (done > done_before_) {
    const double rate = (done - done_before_) / elapsed;
    line += ", elapsed " + format_duration(elapsed) + ", ETA " +
            format_duration(std::max(0.0, total_ - done) / rate);
  }
  if (tty_) {
    std::cout << "\r\033[K" << line << (final ? "\n" : "") << std::flush;
  } else {
    std::cout << line << "\n" << std::flush;
  }
}

void Progress::finish() {
  if (quiet_ || finished_) return;
  finished_ = true;
  if (tty_) print(total_, true);
}

}  // namespace panto
