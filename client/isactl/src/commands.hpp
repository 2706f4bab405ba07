// Runs parsed isactl steps against the service through one Client (one client_id, so a claim
// made by one step holds for the next). Each step prints its outcome (text or --json) and
// returns an exit code (exit_codes.hpp); library errors propagate as exceptions that main()
// turns into exit codes.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>

#include "isa/client/client.hpp"
#include "step.hpp"

namespace isactl {

struct Context {
  isa::client::Client& client;
  std::optional<std::uint32_t> actuator;  // --actuator
  std::chrono::nanoseconds timeout;       // --timeout-s: for each answer from the service
  bool json = false;
  const std::atomic<bool>& interrupted;  // set by SIGINT / SIGTERM
};

int execute(Context& context, const Step& step);

// Motions (motion_commands.cpp) and the live view (watch.cpp).
int run_motion(Context& context, const Step& step);
int watch(Context& context, const Step& step);

}  // namespace isactl
