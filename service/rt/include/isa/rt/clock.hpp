// The service's time base: CLOCK_MONOTONIC in nanoseconds (isa.idl's *_time_ns), the clock
// the RT loop sleeps on. RT-safe (a vDSO call, no syscall on Linux/x86-64).
#pragma once

#include <time.h>

#include <cstdint>

namespace isa::rt {

inline std::int64_t monotonic_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace isa::rt
