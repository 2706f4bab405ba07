// Child processes for the end-to-end tests: spawned with their output in files, waited for
// with a timeout, and killed by whoever owns them (the fixture's TearDown).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace isa::client::test {

// Starts args[0] with the current environment, stdout and stderr to the given files.
pid_t spawn(const std::vector<std::string>& args, const std::string& stdout_path,
            const std::string& stderr_path);

// The wait status once the child exited, or nullopt after `timeout` (it is still running).
std::optional<int> wait_exit(pid_t pid, std::chrono::milliseconds timeout);

// SIGKILL and reap; harmless for a child already reaped (pid <= 0).
void kill_and_reap(pid_t pid);

std::string read_text(const std::string& path);

struct Completed {
  int exit_code = -1;  // -1: killed at the timeout, or not a normal exit
  std::string out, err;
};

}  // namespace isa::client::test
