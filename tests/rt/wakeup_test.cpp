#include "isa/rt/wakeup.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <utility>

namespace isa::rt {
namespace {

using std::chrono::milliseconds;

TEST(Wakeup, TimesOutWithoutNotify) {
  Wakeup wakeup;
  EXPECT_EQ(wakeup.wait(milliseconds(0)), 0u);
  EXPECT_EQ(wakeup.drain(), 0u);
}

TEST(Wakeup, NotificationsCoalesce) {
  Wakeup wakeup;
  EXPECT_TRUE(wakeup.notify());
  EXPECT_TRUE(wakeup.notify());
  EXPECT_TRUE(wakeup.notify());
  EXPECT_EQ(wakeup.wait(milliseconds(0)), 3u);
  EXPECT_EQ(wakeup.wait(milliseconds(0)), 0u);
}

TEST(Wakeup, WakesAWaitingThread) {
  Wakeup wakeup;
  std::uint64_t got = 0;
  std::thread waiter([&] { got = wakeup.wait(milliseconds(5000)); });
  EXPECT_TRUE(wakeup.notify());
  waiter.join();
  EXPECT_EQ(got, 1u);
}

TEST(Wakeup, MovesOwnershipOfTheDescriptor) {
  Wakeup a;
  const int fd = a.fd();
  Wakeup b(std::move(a));
  EXPECT_EQ(b.fd(), fd);
  EXPECT_EQ(a.fd(), -1);  // NOLINT(bugprone-use-after-move): moved-from state is specified
  EXPECT_TRUE(b.notify());
  EXPECT_EQ(b.drain(), 1u);
}

}  // namespace
}  // namespace isa::rt
