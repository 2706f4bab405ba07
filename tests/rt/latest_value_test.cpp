#include "isa/rt/latest_value.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

namespace isa::rt {
namespace {

struct Pair {
  std::uint64_t a = 0;
  std::uint64_t b = ~std::uint64_t{0};
  double padding[6] = {};  // a value larger than one word, so tearing would show
};

bool consistent(const Pair& p) {
  if (p.b != ~p.a) return false;
  for (double x : p.padding) {
    if (x != static_cast<double>(p.a)) return false;
  }
  return true;
}

Pair make(std::uint64_t a) {
  Pair p;
  p.a = a;
  p.b = ~a;
  for (double& x : p.padding) x = static_cast<double>(a);
  return p;
}

TEST(LatestValue, StartsWithInitialValueAndNothingNew) {
  LatestValue<Pair> box(make(5));
  EXPECT_EQ(box.read().a, 5u);
  Pair out = make(1);
  EXPECT_FALSE(box.read_new(out));
  EXPECT_EQ(out.a, 1u);
}

TEST(LatestValue, ReaderGetsNewestWriteOnce) {
  LatestValue<Pair> box;
  box.write(make(1));
  box.write(make(2));
  box.write(make(3));
  Pair out;
  ASSERT_TRUE(box.read_new(out));
  EXPECT_EQ(out.a, 3u);
  EXPECT_FALSE(box.read_new(out));
  EXPECT_EQ(box.read().a, 3u);  // kept
  EXPECT_EQ(box.writes(), 3u);
}

TEST(LatestValue, ConcurrentReaderNeverSeesATornOrOlderValue) {
  LatestValue<Pair> box(make(0));
  std::atomic<bool> done{false};
  std::atomic<bool> reading{false};
  std::thread writer([&] {
    // Start once the reader runs: on a busy machine the writes could otherwise all be over
    // before the reader's first read (seen in CI: no read at all).
    while (!reading.load(std::memory_order_acquire)) std::this_thread::yield();
    for (std::uint64_t i = 1; i <= 500'000; ++i) box.write(make(i));
    done.store(true, std::memory_order_release);
  });
  std::uint64_t torn = 0;
  std::uint64_t went_back = 0;
  std::uint64_t last = 0;
  reading.store(true, std::memory_order_release);
  do {
    const Pair& p = box.read();
    if (!consistent(p)) ++torn;
    if (p.a < last) ++went_back;
    last = p.a;
  } while (!done.load(std::memory_order_acquire));
  writer.join();
  EXPECT_EQ(box.read().a, 500'000u);
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(went_back, 0u);
}

}  // namespace
}  // namespace isa::rt
