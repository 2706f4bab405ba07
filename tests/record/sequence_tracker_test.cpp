#include "isa/record/sequence_tracker.hpp"

#include <gtest/gtest.h>

#include <initializer_list>

namespace isa::record {
namespace {

SequenceStats track(std::initializer_list<std::uint64_t> sequence_numbers) {
  SequenceTracker tracker;
  for (const std::uint64_t s : sequence_numbers) tracker.observe(s);
  return tracker.stats();
}

TEST(SequenceTracker, FirstSampleStartsTheCountWherever) {
  const SequenceStats stats = track({1000, 1001, 1002});
  EXPECT_EQ(stats.samples, 3u);
  EXPECT_EQ(stats.lost, 0u);
  EXPECT_EQ(stats.gaps, 0u);
  EXPECT_EQ(stats.restarts, 0u);
}

TEST(SequenceTracker, AGapOfKIsKSamplesLost) {
  const SequenceStats stats = track({5, 6, 8, 9, 13, 14, 15, 16, 20});
  EXPECT_EQ(stats.samples, 9u);
  EXPECT_EQ(stats.gaps, 3u);
  EXPECT_EQ(stats.lost, 1u + 3u + 3u);
  EXPECT_EQ(stats.restarts, 0u);
}

TEST(SequenceTracker, GoingBackIsARestartNotAHugeGap) {
  // The service restarts and counts from 1 again; then loses one sample after the restart.
  const SequenceStats stats = track({500, 501, 502, 1, 2, 4, 5});
  EXPECT_EQ(stats.samples, 7u);
  EXPECT_EQ(stats.restarts, 1u);
  EXPECT_EQ(stats.gaps, 1u);
  EXPECT_EQ(stats.lost, 1u);
}

// Issue 10 item 15: after a restart the first samples of the new run (1..16) did not arrive;
// they are lost, not just a restart.
TEST(SequenceTracker, TheNewRunsMissingFirstSamplesAreLost) {
  const SequenceStats stats = track({500, 501, 502, 17, 18});
  EXPECT_EQ(stats.restarts, 1u);
  EXPECT_EQ(stats.gaps, 1u);
  EXPECT_EQ(stats.lost, 16u);
}

TEST(SequenceTracker, ARepeatIsARestart) {
  const SequenceStats stats = track({1, 2, 2, 3});
  EXPECT_EQ(stats.restarts, 1u);
  EXPECT_EQ(stats.lost, 0u);
}

}  // namespace
}  // namespace isa::record
