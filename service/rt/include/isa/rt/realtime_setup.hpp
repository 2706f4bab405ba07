// Start-up helpers for a real-time thread: each returns a status with a message for the
// caller to log, and never throws. Not RT-safe (call before the loop starts).
#pragma once

#include <cstddef>
#include <string>

namespace isa::rt {

struct SetupStatus {
  bool ok = false;
  std::string message;  // what was done, or why not ("SCHED_FIFO 80: Operation not permitted")
};

// mlockall(MCL_CURRENT | MCL_FUTURE) for the whole process.
SetupStatus lock_memory();

// SCHED_FIFO at priority for the calling thread.
SetupStatus set_fifo_priority(int priority);

// Pins the calling thread to one CPU (sched affinity).
SetupStatus pin_to_cpu(int cpu);

// Touches stack_bytes of the calling thread's stack so later use does not page-fault.
void prefault_stack(std::size_t stack_bytes = 64 * 1024);

}  // namespace isa::rt
