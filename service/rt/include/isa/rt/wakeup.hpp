// Wakeup: an eventfd-based notifier from the RT thread to a non-RT thread (e.g. "a telemetry
// sample is in the ring"). notify() is one non-blocking write(2) of 8 bytes; notifications
// that arrive before the waiter runs coalesce into one wake-up.
//
// RT-safety: notify() is RT-safe (one non-blocking syscall, no allocation). wait() blocks and
// is for the non-RT side only. Construction throws std::system_error if eventfd fails
// (configuration time).
#pragma once

#include <chrono>
#include <cstdint>

namespace isa::rt {

class Wakeup {
 public:
  Wakeup();
  ~Wakeup();
  Wakeup(Wakeup&& other) noexcept;
  Wakeup& operator=(Wakeup&& other) noexcept;
  Wakeup(const Wakeup&) = delete;
  Wakeup& operator=(const Wakeup&) = delete;

  // RT-safe. False only if the write failed for a reason other than a saturated counter
  // (a saturated counter still means a wake-up is pending, so that counts as success).
  bool notify() noexcept;

  // Non-RT. Waits up to timeout for a notification and consumes all pending ones; returns
  // how many notify() calls it consumed, 0 on timeout (or if interrupted by a signal).
  // A negative timeout waits forever.
  std::uint64_t wait(std::chrono::milliseconds timeout) noexcept;

  // Non-RT. Consumes pending notifications without waiting; 0 if none.
  std::uint64_t drain() noexcept;

  // The eventfd, to add to the caller's own poll set (readable when notified).
  int fd() const noexcept { return fd_; }

 private:
  int fd_ = -1;
};

}  // namespace isa::rt
