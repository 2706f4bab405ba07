#include "isa/rt/wakeup.hpp"

#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <string>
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

// True once thread `tid` of this process sleeps (state 'S' in /proc/self/task/<tid>/stat) inside
// poll(2)/ppoll(2) (the number in /proc/self/task/<tid>/syscall), i.e. it is blocked in wait()
// and only a notification or the timeout can release it.
bool blocked_in_poll(pid_t tid) {
  const std::string task = "/proc/self/task/" + std::to_string(tid);
  std::ifstream stat_file(task + "/stat");
  std::string stat;
  std::getline(stat_file, stat);
  const std::size_t after_name = stat.rfind(')');  // the name in parentheses may hold spaces
  if (after_name == std::string::npos || after_name + 2 >= stat.size()) return false;
  if (stat[after_name + 2] != 'S') return false;
  std::ifstream syscall_file(task + "/syscall");
  long number = -1;
  if (!(syscall_file >> number)) return false;  // "running"
#ifdef SYS_poll
  if (number == SYS_poll) return true;
#endif
  return number == SYS_ppoll;
}

// Polls until `tid` is blocked in poll(2), for at most `bound`.
bool wait_until_blocked_in_poll(const std::atomic<pid_t>& tid, milliseconds bound) {
  const auto deadline = std::chrono::steady_clock::now() + bound;
  while (std::chrono::steady_clock::now() < deadline) {
    if (tid.load() != 0 && blocked_in_poll(tid.load())) return true;
    std::this_thread::sleep_for(milliseconds(1));
  }
  return false;
}

constexpr std::uint64_t kNotReturned = ~std::uint64_t{0};
constexpr milliseconds kBound{2000};  // a missing wake-up fails after this, it does not hang

// The notification reaches a thread that is already blocked in wait(): the waiter is seen
// asleep in poll(2) before notify() runs, and wait() returns the one notification (a timeout
// would return 0 after kBound).
TEST(Wakeup, WakesAThreadBlockedInWait) {
  Wakeup wakeup;
  std::atomic<pid_t> tid{0};
  std::atomic<std::uint64_t> got{kNotReturned};
  std::thread waiter([&] {
    tid = gettid();
    got = wakeup.wait(kBound);
  });
  EXPECT_TRUE(wait_until_blocked_in_poll(tid, kBound)) << "the waiter never blocked in poll(2)";
  EXPECT_EQ(got.load(), kNotReturned) << "wait() returned before notify()";
  EXPECT_TRUE(wakeup.notify());
  waiter.join();
  EXPECT_EQ(got.load(), 1u);
}

// The other side: a blocked waiter that is not notified stays blocked until its timeout and
// then reports none.
TEST(Wakeup, ABlockedWaiterWithoutNotifyTimesOut) {
  Wakeup wakeup;
  std::atomic<pid_t> tid{0};
  std::atomic<std::uint64_t> got{kNotReturned};
  std::thread waiter([&] {
    tid = gettid();
    got = wakeup.wait(milliseconds(200));
  });
  EXPECT_TRUE(wait_until_blocked_in_poll(tid, kBound)) << "the waiter never blocked in poll(2)";
  waiter.join();
  EXPECT_EQ(got.load(), 0u);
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
