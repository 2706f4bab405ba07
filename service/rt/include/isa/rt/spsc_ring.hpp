// SpscRing<T, N>: a bounded single-producer single-consumer ring (telemetry out of the RT
// thread). N is a power of two; head and tail are free-running counters, each on its own
// cache line, published with release and read with acquire. Each side keeps a cached copy
// of the other's counter so the common case touches only its own line.
//
// RT-safety: try_push and try_pop are wait-free and allocation-free. try_push returns false
// when the ring is full and never blocks: the producer counts the drop.
// Exactly one thread may push and exactly one (other) thread may pop.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>

namespace isa::rt {

// One cache line (fixed, so the layout does not depend on the compiler's tuning flags).
inline constexpr std::size_t kCacheLine = 64;

template <typename T, std::size_t N>
class SpscRing {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "SpscRing: N must be a power of two >= 2");
  static_assert(std::is_nothrow_move_assignable_v<T> && std::is_default_constructible_v<T>,
                "SpscRing: T must be default constructible and nothrow move assignable");

 public:
  static constexpr std::size_t capacity() { return N; }

  // Producer side. RT-safe. False (nothing stored) when full.
  bool try_push(const T& value) noexcept(std::is_nothrow_copy_assignable_v<T>) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - cached_tail_ == N) {
      cached_tail_ = tail_.load(std::memory_order_acquire);
      if (head - cached_tail_ == N) return false;
    }
    slots_[head & kMask] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer side. RT-safe. False (out untouched) when empty.
  bool try_pop(T& out) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == cached_head_) {
      cached_head_ = head_.load(std::memory_order_acquire);
      if (tail == cached_head_) return false;
    }
    out = std::move(slots_[tail & kMask]);
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Either side: a snapshot, exact only when the other side is idle.
  std::size_t size() const noexcept {
    const std::size_t tail = tail_.load(std::memory_order_acquire);
    const std::size_t head = head_.load(std::memory_order_acquire);
    return head - tail;
  }
  bool empty() const noexcept { return size() == 0; }

 private:
  static constexpr std::size_t kMask = N - 1;

  // Producer's line: its counter and its cached view of the consumer's.
  alignas(kCacheLine) std::atomic<std::size_t> head_{0};
  std::size_t cached_tail_ = 0;
  // Consumer's line.
  alignas(kCacheLine) std::atomic<std::size_t> tail_{0};
  std::size_t cached_head_ = 0;
  alignas(kCacheLine) std::array<T, N> slots_{};
};

}  // namespace isa::rt
