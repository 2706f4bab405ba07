#include "isa/rt/latency_histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace isa::rt {
namespace {

TEST(LatencyHistogram, EmptyGivesZero) {
  const LatencyHistogram h(1000);
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.percentile(0.5), 0);
}

TEST(LatencyHistogram, UniformDataPercentilesWithinOneBin) {
  LatencyHistogram h(1000);
  for (std::int64_t v = 0; v < 200'000; v += 100) h.add(v);  // 2000 samples, 0..199.9 us
  EXPECT_EQ(h.count(), 2000u);
  // Rank 1000 is 99.9 us, in bin 99: reported as its upper edge, 100 us.
  EXPECT_EQ(h.percentile(0.5), 100'000);
  EXPECT_EQ(h.percentile(0.99), 198'000);   // rank 1980: 197.9 us
  EXPECT_EQ(h.percentile(0.999), 199'900);  // rank 1998: 199.7 us; clipped to the max
  EXPECT_EQ(h.max_ns(), 199'900);
}

TEST(LatencyHistogram, OverflowBinIsBoundedByTheMaximum) {
  LatencyHistogram h(1000);  // range 256 us
  for (int i = 0; i < 990; ++i) h.add(10'000);
  for (int i = 0; i < 10; ++i) h.add(3'000'000);  // late wake-ups of several periods
  h.add(-500);                                    // early: bin 0
  EXPECT_EQ(h.bin(0), 1u);
  EXPECT_EQ(h.overflow_count(), 10u);
  EXPECT_EQ(h.percentile(0.5), 11'000);
  EXPECT_EQ(h.percentile(0.999), 3'000'000);
  EXPECT_EQ(h.percentile(1.0), 3'000'000);
}

// Seeded random data: the reported percentile is never below the exact one and at most one
// bin width above it.
TEST(LatencyHistogram, RandomDataWithinOneBinOfExact) {
  std::mt19937_64 rng(42);
  std::lognormal_distribution<double> dist(std::log(20'000.0), 0.5);
  LatencyHistogram h(500);
  std::vector<std::int64_t> values;
  for (int i = 0; i < 20'000; ++i) {
    const auto v = std::min<std::int64_t>(static_cast<std::int64_t>(dist(rng)), 120'000);
    values.push_back(v);
    h.add(v);
  }
  std::sort(values.begin(), values.end());
  for (double q : {0.5, 0.9, 0.99, 0.999}) {
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
    const std::int64_t exact = values[rank - 1];
    EXPECT_GE(h.percentile(q), exact) << "q " << q;
    EXPECT_LE(h.percentile(q), exact + h.bin_width_ns()) << "q " << q;
  }
}

// A window holds only the samples added after the earlier copy: an early burst of large
// values no longer dominates the window's percentiles or its maximum.
TEST(LatencyHistogram, WindowSinceAnEarlierCopyHoldsOnlyTheNewSamples) {
  LatencyHistogram h(1000);
  for (int i = 0; i < 100; ++i) h.add(50'000);
  const LatencyHistogram earlier = h;
  for (int i = 0; i < 10; ++i) h.add(2'500);
  const LatencyHistogram window = h.since(earlier);
  EXPECT_EQ(window.count(), 10u);
  EXPECT_EQ(window.percentile(0.99), 3'000);
  EXPECT_EQ(window.max_ns(), 3'000);
  EXPECT_EQ(h.percentile(0.5), 50'000);
  EXPECT_EQ(h.since(h).count(), 0u);
}

// Issue 10 item 6: a window must describe its own samples, also beyond the linear range
// (before the fix one open last bin made every later window report the all-time maximum).
TEST(LatencyHistogram, WindowMaximumBeyondTheRangeIsTheWindowsNotTheAllTimeOne) {
  LatencyHistogram h(1000);  // range 256 us
  h.add(5'000'000);
  const LatencyHistogram earlier = h;
  h.add(500'000);
  const LatencyHistogram window = h.since(earlier);
  EXPECT_EQ(window.count(), 1u);
  // Within one geometric bin (19%) above the window's true maximum, never below it.
  EXPECT_GE(window.max_ns(), 500'000);
  EXPECT_LE(window.max_ns(), 595'000);
  EXPECT_GE(window.percentile(1.0), 500'000);
  EXPECT_LE(window.percentile(1.0), 595'000);
  EXPECT_EQ(h.max_ns(), 5'000'000);  // the all-time maximum stays
}

// Seeded random windows beyond the range: the window maximum lies in [true, true * 2^(1/4)].
TEST(LatencyHistogram, WindowMaximumWithinOneOverflowBinOfTheTrueOne) {
  const std::uint64_t seed = 7;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::int64_t> dist(1'000, 20'000'000);
  LatencyHistogram h(1000);
  for (int w = 0; w < 200; ++w) {
    const LatencyHistogram earlier = h;
    std::int64_t truth = 0;
    for (int i = 0; i < 5; ++i) {
      const std::int64_t v = dist(rng);
      truth = std::max(truth, v);
      h.add(v);
    }
    const std::int64_t reported = h.since(earlier).max_ns();
    EXPECT_GE(reported, truth) << "seed " << seed << " window " << w;
    EXPECT_LE(static_cast<double>(reported), std::ceil(truth * std::exp2(0.25)) + 1)
        << "seed " << seed << " window " << w;
  }
}

}  // namespace
}  // namespace isa::rt
