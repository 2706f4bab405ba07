// LatestValue<T>: a latest-value mailbox between one writer thread and one reader thread
// (setpoints and tuning into the RT thread; loop statistics out of it).
//
// A triple buffer: three slots, one owned by the writer (back), one by the reader (front),
// one in the middle. write() fills the back slot and swaps it with the middle one, marking it
// fresh; read() swaps the front slot with the middle one only if the middle is fresh. Each
// swap is one atomic exchange (acq_rel), which transfers ownership of the slot's contents.
//
// Both sides are wait-free: no retries, no spinning, never blocked by the other side, and
// a read can never see a torn value (so, unlike a seqlock, there is no "miss" to count: the
// reader always gets the newest complete value, or keeps the one it has if nothing new was
// written). Cost: 3 * sizeof(T) and one copy of T per write.
//
// RT-safety: write() and read() are RT-safe (no allocation, no locks, no syscalls).
// Exactly one writer thread and one reader thread; several non-RT writers must serialise
// among themselves (a mutex on the non-RT side is fine: the RT side never takes it).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

#include "isa/rt/spsc_ring.hpp"

namespace isa::rt {

template <typename T>
class LatestValue {
  static_assert(std::is_trivially_copyable_v<T>, "LatestValue: T must be trivially copyable");

 public:
  explicit LatestValue(const T& initial = T{}) noexcept {
    for (Slot& slot : slots_) slot.value = initial;
  }
  LatestValue(const LatestValue&) = delete;
  LatestValue& operator=(const LatestValue&) = delete;

  // Writer side. RT-safe, wait-free.
  void write(const T& value) noexcept {
    slots_[back_].value = value;
    const std::uint32_t old = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = old & kIndexMask;
    writes_.store(writes_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }

  // Reader side. RT-safe, wait-free. The newest complete value; the reference stays valid
  // (and unchanged) until the reader's next read() or read_new().
  const T& read() noexcept {
    take_fresh();
    return slots_[front_].value;
  }

  // Reader side. RT-safe. Copies the newest value into out and returns true only if one was
  // written since the reader's last read; otherwise leaves out untouched.
  bool read_new(T& out) noexcept {
    if (!take_fresh()) return false;
    out = slots_[front_].value;
    return true;
  }

  // Any thread: how many writes so far (for statistics).
  std::uint64_t writes() const noexcept { return writes_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint32_t kFresh = 4;
  static constexpr std::uint32_t kIndexMask = 3;

  bool take_fresh() noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndexMask;
    return true;
  }

  struct alignas(kCacheLine) Slot {
    T value;
  };
  std::array<Slot, 3> slots_;
  alignas(kCacheLine) std::atomic<std::uint32_t> middle_{1};  // slot index | kFresh
  std::atomic<std::uint64_t> writes_{0};
  alignas(kCacheLine) std::uint32_t back_ = 0;   // writer's own
  alignas(kCacheLine) std::uint32_t front_ = 2;  // reader's own
};

}  // namespace isa::rt
