// A polite stop for long runs: SIGINT (Ctrl-C) and SIGTERM (what a scheduler sends at its
// wall-time limit) set a flag that a run checks between steps, so that it can finish the step,
// write a checkpoint and its summary, and exit; the handler is then reset, so a second signal
// stops the process at once.
#pragma once

#include <stdexcept>
#include <string>

namespace panto {

/// Thrown (after the run wrote its checkpoint and summary) to end the process with 128 + signal.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(const std::string& message, int signal) : std::runtime_error(message), signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};

/// Installs the handlers (the command line does, once).
void install_interrupt_handlers();
/// The signal that asked for a stop, or 0.
int interrupt_requested();
/// Asks for a stop as a signal would (tests; `signal` is reported back).
void request_interrupt(int signal);
void clear_interrupt();

}  // namespace panto
