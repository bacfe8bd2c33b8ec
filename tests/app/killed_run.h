// A run in a child process that the test-only fault switches of hifi/run/checkpoint.h end as a
// kill would (exit 137): the kill-and-restart tests' one way of stopping a run midway.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <functional>

namespace panto::app::testing {

/// Runs `run` in a forked child with `variable`=`value` in its environment; returns the
/// child's exit status (137: the fault stopped it; 0: it finished; 3: it threw), -1 if the
/// child could not be made or did not exit.
inline int run_killed(const std::function<void()>& run, const char* variable, const char* value) {
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    ::setenv(variable, value, 1);
    try {
      run();
    } catch (...) {
      std::_Exit(3);
    }
    std::_Exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace panto::app::testing
