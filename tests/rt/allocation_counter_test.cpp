// The counting allocator counts what the allocation-free proofs rely on it to count: plain
// and over-aligned new (the rings and mailboxes are alignas(64), which C++17 routes to
// operator new(std::size_t, std::align_val_t)), array and nothrow forms.
#include "allocation_counter.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <new>

#include "isa/rt/latest_value.hpp"
#include "isa/rt/spsc_ring.hpp"

namespace isa::rt {
namespace {

using control::testing::AllocationCounter;

struct alignas(64) CacheLine {
  std::uint8_t bytes[64];
};

// The pointer escapes through a volatile, so the new/delete pair cannot be elided.
void* volatile g_sink = nullptr;

template <class MakeAndFree>
std::int64_t allocations_of(MakeAndFree make_and_free) {
  const AllocationCounter counter;
  make_and_free();
  return counter.allocations();
}

TEST(AllocationCounter, CountsPlainNew) {
  EXPECT_EQ(allocations_of([] {
              auto* p = new int(1);
              g_sink = p;
              delete p;
            }),
            1);
}

TEST(AllocationCounter, CountsOverAlignedNewAndAlignsIt) {
  EXPECT_EQ(allocations_of([] {
              auto* p = new CacheLine{};
              g_sink = p;
              EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % 64, 0u);
              delete p;
            }),
            1);
  EXPECT_EQ(allocations_of([] {
              auto* p = new CacheLine[3];
              g_sink = p;
              EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % 64, 0u);
              delete[] p;
            }),
            1);
  EXPECT_EQ(allocations_of([] {
              auto* p = new (std::nothrow) CacheLine{};
              g_sink = p;
              delete p;
            }),
            1);
}

TEST(AllocationCounter, CountsTheRingsOnTheHeap) {
  EXPECT_EQ(allocations_of([] { g_sink = std::make_unique<SpscRing<int, 8>>().get(); }), 1);
  EXPECT_EQ(allocations_of([] { g_sink = std::make_unique<LatestValue<double>>().get(); }), 1);
}

}  // namespace
}  // namespace isa::rt
