// The isa-service process: the hosted actuators, the RT loop that steps them, and the non-RT
// DDS side (one participant; telemetry and status out; state commands and setpoints in,
// validated before anything reaches the RT thread).
//
// Threads: the RT loop (isa::rt::PeriodicLoop); a telemetry publisher woken by the RT side
// through an eventfd; the caller's thread, which runs the command/status loop in run() until
// request_stop().
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

#include "isa/service/service_config.hpp"

namespace isa::daemon {

// Options of the process rather than of the deployment (command-line flags of isa-service).
struct ServiceOptions {
  // The command loop wakes on every request (each reader is attached to its waitset) and
  // at least this often: it bounds how late the setpoint watchdog, a STOPPING's end, an id
  // conflict's end and the 2 Hz Status are seen to. isa-service --command-poll-ms.
  std::int64_t command_poll_ns = 5'000'000;
};

class Service {
 public:
  explicit Service(service::ServiceConfig config, ServiceOptions options = {});
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  // Runs until request_stop(); then valve null, DISABLED published, everything flushed.
  // Returns the process exit code. Throws on start-up failures (DDS, loop).
  int run();
  // Async-signal-safe enough for a signal-handling thread: sets a flag and wakes run().
  void request_stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace isa::daemon
