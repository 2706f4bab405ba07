// The sweep map: results in input order whatever the scheduling, every input once, and a
// task's exception reaches the caller.
#include "isa/sim/parallel.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <thread>

namespace isa::sim {
namespace {

TEST(ParallelMap, ResultsInInputOrderIndependentOfScheduling) {
  std::vector<int> inputs;
  for (int i = 0; i < 40; ++i) inputs.push_back(i);
  const auto slow_square = [](int i) {
    // Uneven task lengths shuffle the completion order.
    std::this_thread::sleep_for(std::chrono::microseconds((i * 7919) % 13 * 100));
    return i * i;
  };
  for (int workers : {1, 2, 3}) {
    const std::vector<int> out = parallel_map(inputs, slow_square, workers);
    ASSERT_EQ(out.size(), inputs.size());
    for (int i = 0; i < 40; ++i) EXPECT_EQ(out[static_cast<std::size_t>(i)], i * i);
  }
}

TEST(ParallelMap, EmptyInputAndExceptions) {
  EXPECT_TRUE(parallel_map(
                  std::vector<int>{}, [](int i) { return i; }, 2)
                  .empty());
  const auto throws_on_5 = [](int i) {
    if (i == 5) throw std::runtime_error("task 5");
    return i;
  };
  EXPECT_THROW(parallel_map(std::vector<int>{1, 2, 3, 4, 5, 6, 7}, throws_on_5, 2),
               std::runtime_error);
}

}  // namespace
}  // namespace isa::sim
