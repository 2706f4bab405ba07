#include "isa/rt/realtime_setup.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace isa::rt {

SetupStatus lock_memory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    return {false, std::string("mlockall(MCL_CURRENT | MCL_FUTURE): ") + std::strerror(errno)};
  }
  return {true, "memory locked (mlockall)"};
}

SetupStatus set_fifo_priority(int priority) {
  const int min = sched_get_priority_min(SCHED_FIFO);
  const int max = sched_get_priority_max(SCHED_FIFO);
  const std::string what = "SCHED_FIFO " + std::to_string(priority);
  if (priority < min || priority > max) {
    return {false,
            what + ": priority outside [" + std::to_string(min) + ", " + std::to_string(max) + "]"};
  }
  sched_param param{};
  param.sched_priority = priority;
  if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param); rc != 0) {
    return {false, what + ": " + std::strerror(rc)};
  }
  return {true, what + " set"};
}

SetupStatus pin_to_cpu(int cpu) {
  const std::string what = "CPU " + std::to_string(cpu);
  if (cpu < 0 || cpu >= CPU_SETSIZE) return {false, what + ": outside [0, CPU_SETSIZE)"};
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (const int rc = pthread_setaffinity_np(pthread_self(), sizeof set, &set); rc != 0) {
    return {false, what + ": " + std::strerror(rc)};
  }
  return {true, "pinned to " + what};
}

void prefault_stack(std::size_t stack_bytes) {
  constexpr std::size_t kMax = 256 * 1024;
  volatile unsigned char buffer[kMax];
  const std::size_t n = stack_bytes < kMax ? stack_bytes : kMax;
  for (std::size_t i = 0; i < n; i += 4096) buffer[i] = 0;
  const unsigned char touched = buffer[0];  // a volatile read: the writes stay
  (void)touched;
}

}  // namespace isa::rt
