// Counts heap allocations made by this test binary (it replaces every global operator new:
// plain, array, nothrow and over-aligned), so a test can prove that a real-time call allocates
// nothing.
#pragma once

#include <cstdint>

namespace isa::control::testing {

std::int64_t allocation_count();

// Allocations since construction.
class AllocationCounter {
 public:
  AllocationCounter() : start_(allocation_count()) {}
  std::int64_t allocations() const { return allocation_count() - start_; }

 private:
  std::int64_t start_;
};

}  // namespace isa::control::testing
