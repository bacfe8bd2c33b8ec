// Progress of a long run: a single updating line with ETA on a terminal, periodic plain
// lines otherwise (logs, CI), nothing when quiet.
#pragma once

#include <chrono>
#include <string>

namespace panto {

class Progress {
 public:
  /// `label` prefixes each line; `total` is in the caller's unit (simulated seconds, steps).
  /// `done_before` is what an earlier run (a restart's checkpoint) already did: it counts
  /// toward the percentage but not toward the rate the ETA is estimated from.
  Progress(std::string label, double total, bool quiet = false, double done_before = 0);
  /// Reports that `done` of `total` is complete; cheap to call every step.
  void update(double done);
  /// Ends the line (terminal) and prints the elapsed time.
  void finish();
  /// "1 min 05 s", "3.2 s".
  static std::string format_duration(double seconds);

 private:
  void print(double done, bool final);
  std::string label_;
  double total_;
  double done_before_;
  bool quiet_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_print_;
  double plain_interval_s_ = 10.0;
  double tty_interval_s_ = 0.2;
  bool finished_ = false;
};

}  // namespace panto
