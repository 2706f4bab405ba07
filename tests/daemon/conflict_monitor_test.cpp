// The id-conflict bookkeeping: a Status of a hosted id from another writer starts a
// conflict, naming it (a named v2 source before an unnamed v1 one); the conflict ends when
// every source is gone (instance no longer alive) or silent for longer than the limit.
#include "conflict_monitor.hpp"

#include <gtest/gtest.h>

namespace isa::daemon {
namespace {

constexpr std::int64_t kLimit_ns = 2'000'000'000;
using Sighting = ConflictMonitor::Sighting;

TEST(ConflictMonitor, AHostedIdSeenFromAnotherWriterIsAConflictUntilItsSourceIsGone) {
  ConflictMonitor monitor({1, 2}, kLimit_ns);
  EXPECT_FALSE(monitor.conflict(1));
  monitor.seen(Sighting{7, 100, 2, "not hosted here", true, 0});
  EXPECT_FALSE(monitor.conflict(7));
  monitor.seen(Sighting{1, 100, 1, "an older service", false, 0});
  ASSERT_TRUE(monitor.conflict(1));
  EXPECT_EQ(*monitor.conflict(1), "an older service");
  monitor.seen(Sighting{1, 200, 2, "isa-service pid 5 on host h", true, 0});
  EXPECT_EQ(*monitor.conflict(1), "isa-service pid 5 on host h");  // the named one
  EXPECT_FALSE(monitor.conflict(2));
  monitor.gone(1, 200, 2);
  EXPECT_EQ(*monitor.conflict(1), "an older service");
  monitor.gone(1, 0, 1);  // writer unknown: every v1 source of the id
  EXPECT_FALSE(monitor.conflict(1));
}

TEST(ConflictMonitor, ASilentSourceExpiresAfterTheLimitAndNotBefore) {
  ConflictMonitor monitor({1}, kLimit_ns);
  monitor.seen(Sighting{1, 100, 2, "other", true, 1'000});
  monitor.expire(1'000 + kLimit_ns);
  EXPECT_TRUE(monitor.conflict(1));
  monitor.seen(Sighting{1, 100, 2, "other", true, 1'500'000'000});  // heard again: renewed
  monitor.expire(1'000 + kLimit_ns + 1);
  EXPECT_TRUE(monitor.conflict(1));
  monitor.expire(1'500'000'000 + kLimit_ns + 1);
  EXPECT_FALSE(monitor.conflict(1));
}

}  // namespace
}  // namespace isa::daemon
