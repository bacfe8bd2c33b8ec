// Failure kinds used across panto (STYLE.md §5):
//  - PANTO_ASSERT: internal invariant, debug builds only;
//  - PANTO_CHECK: always-on "cannot happen" check, throws InternalError;
//  - InputError: bad user input, names the field, its value and what was expected.
// Only main() and tests catch.
#pragma once

#include <cassert>
#include <stdexcept>
#include <string>

namespace panto {

/// Bad user input (case file, command line, data file). The message is complete and one line:
/// `pantograph.masses_kg[2] = -1: must be > 0`.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  /// Builds the canonical "field = value: expected" message.
  InputError(const std::string& field, const std::string& value, const std::string& expected)
      : std::runtime_error(field + " = " + value + ": " + expected) {}
};

/// A broken internal invariant: a bug in panto, not in the input.
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& message) : std::logic_error(message) {}
};

/// An I/O failure (cannot open, cannot write), with the path in the message.
class IoError : public std::runtime_error {
 public:
  explicit IoError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace panto

#define PANTO_ASSERT(cond) assert(cond)
#define PANTO_CHECK(cond, msg)                                                                \
  do {                                                                                        \
    if (!(cond))                                                                              \
      throw ::panto::InternalError(std::string(__FILE__) + ":" + std::to_string(__LINE__) + \
                                   ": check failed: " #cond ": " + (msg));                    \
  } while (false)
