// PeriodicLoop: runs a callback every period_ns on its own thread, waking with
// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) on a fixed time base: slot k is due at
// start + k * period_ns, whatever happened before.
//
// Late wake-ups (notes/cyclonedds-0.10.md: several periods late on these VMs). The wake-up
// latency (actual - scheduled) is measured at every wake-up; a wake-up at least one period
// late has missed slots and is a "late cycle". What happens to the missed slots is the
// configured policy (CycleScheduler below, a pure function of times, tested on its own):
//   kSkip:    one call for the newest due slot; CycleInfo::periods says how many periods
//             elapsed since the previous call (1 when on time), so a simulated plant advances
//             by periods * period_ns and its time stays equal to the time base.
//   kCatchUp: the missed slots are run back-to-back, each with periods = 1, at most
//             max_catch_up_cycles of them per wake-up; older missed slots beyond that bound
//             are skipped (the first call of the burst then has periods > 1). The burst ends
//             on the newest due slot, so the time base is kept either way.
// Either way the sum of CycleInfo::periods over all calls equals the newest slot index + 1.
//
// Stalls: a wake-up at least stall_threshold_ns late means the loop did not run for that
// long (the thread was preempted or the process stopped) while the backend went on. Stalls
// are counted, with the longest, in LoopStats; each call of the wake-up carries the wake-up's
// latency in CycleInfo so the caller can judge a stall against its backend (the simulated
// plant waits; a device does not).
//
// Start-up: the loop thread tries SCHED_FIFO (and, if asked, mlockall) and reports the
// outcome in start()'s status; it carries on without them where they are not permitted.
//
// RT-safety: the loop itself allocates nothing and takes no locks; statistics are copied out
// every stats_every_wakeups wake-ups (and at the end) through a LatestValue. The callback
// must be RT-safe too. start(), stop() and stats() are non-RT.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

#include "isa/rt/latency_histogram.hpp"
#include "isa/rt/latest_value.hpp"

namespace isa::rt {

// What a late wake-up does (the configuration file's rt.late_policy: "skip", "catch_up"):
// the one enum of the project; the numbers are not on the wire.
enum class LatePolicy : std::uint8_t {
  kSkip = 0,     // one longer step: the controller sees the real period
  kCatchUp = 1,  // the missed cycles back to back (up to max_catch_up_cycles)
};

struct LoopConfig {
  std::int64_t period_ns = 100'000;  // 10 kHz
  LatePolicy late_policy = LatePolicy::kSkip;
  // kCatchUp: most missed slots run back-to-back per wake-up; older ones are skipped.
  std::uint32_t max_catch_up_cycles = 3;
  bool use_fifo = true;
  int fifo_priority = 80;
  bool lock_memory = true;            // mlockall(MCL_CURRENT | MCL_FUTURE), process-wide
  int cpu = -1;                       // pin the loop's thread to this CPU; -1: no pinning
  std::int64_t histogram_bin_ns = 0;  // 0: period_ns / 64 (a range of 4 periods)
  // Execution-time histogram bins: a range of one period (longer calls: the open last bin).
  std::int64_t execution_bin_ns() const { return std::max<std::int64_t>(period_ns / 256, 1); }
  std::uint32_t stats_every_wakeups = 100;
  // A wake-up at least this late is a stall (counted in LoopStats).
  std::int64_t stall_threshold_ns = 1'000'000;

  // Empty if valid, else which field is wrong, its value and the allowed range.
  std::string validate() const;
};

// What the callback gets for each call.
struct CycleInfo {
  std::uint64_t cycle = 0;        // slot index on the time base
  std::int64_t scheduled_ns = 0;  // CLOCK_MONOTONIC time the slot was due
  std::uint32_t periods = 1;      // periods since the previous call (1 on time)
  bool catch_up = false;          // a back-to-back call of a kCatchUp burst
  bool late = false;              // the wake-up was at least one period late
  std::int64_t latency_ns = 0;    // the wake-up's latency (every call of a burst)
};

// Timing statistics, RT-written, copied out for the non-RT reader.
struct LoopStats {
  std::uint64_t wakeups = 0;
  std::uint64_t calls = 0;           // callback calls
  std::uint64_t late_wakeups = 0;    // "late cycles": at least one period late
  std::uint64_t skipped_slots = 0;   // slots that got no call of their own
  std::uint64_t catch_up_calls = 0;  // back-to-back calls of kCatchUp bursts
  std::int64_t max_latency_ns = 0;
  std::int64_t max_execution_ns = 0;  // one callback call
  std::uint64_t stalls = 0;           // wake-ups at least stall_threshold_ns late
  std::int64_t longest_stall_ns = 0;  // the longest of them
  LatencyHistogram latency{};         // wake-up latency of every wake-up
  LatencyHistogram execution{};       // execution time of every callback call
};

// The late wake-up policy as a pure function of times: RT-safe, no clock, no thread.
class CycleScheduler {
 public:
  struct Plan {
    std::uint64_t first_slot = 0;  // slot of the first call
    std::uint32_t first_periods = 1;
    std::uint32_t calls = 1;      // calls: first_slot, first_slot + 1, ...
    std::uint64_t skipped = 0;    // slots that get no call
    std::int64_t latency_ns = 0;  // now - due time of next_slot()
    bool late = false;            // latency_ns >= period
  };

  CycleScheduler(std::int64_t start_ns, std::int64_t period_ns, LatePolicy policy,
                 std::uint32_t max_catch_up_cycles) noexcept
      : start_ns_(start_ns),
        period_ns_(period_ns),
        policy_(policy),
        max_catch_up_(max_catch_up_cycles) {}

  std::uint64_t next_slot() const noexcept { return next_slot_; }
  std::int64_t due_ns(std::uint64_t slot) const noexcept {
    return start_ns_ + static_cast<std::int64_t>(slot) * period_ns_;
  }
  std::int64_t next_due_ns() const noexcept { return due_ns(next_slot_); }

  // Woken at now_ns for next_slot(): what to run. Advances next_slot() past the plan.
  Plan on_wakeup(std::int64_t now_ns) noexcept;

 private:
  std::int64_t start_ns_;
  std::int64_t period_ns_;
  LatePolicy policy_;
  std::uint32_t max_catch_up_;
  std::uint64_t next_slot_ = 0;
};

class PeriodicLoop {
 public:
  using Callback = std::function<void(const CycleInfo&)>;

  struct StartStatus {
    bool started = false;
    bool fifo = false;           // SCHED_FIFO in effect
    bool memory_locked = false;  // mlockall in effect
    bool pinned = false;         // the thread runs on LoopConfig::cpu
    std::string message;         // for the caller to log
  };

  // @throws std::invalid_argument if config.validate() fails (configuration time).
  PeriodicLoop(LoopConfig config, Callback callback);
  ~PeriodicLoop();  // stops
  PeriodicLoop(const PeriodicLoop&) = delete;
  PeriodicLoop& operator=(const PeriodicLoop&) = delete;

  // Non-RT. Starts the thread; returns once it has tried its RT settings. Not restartable.
  StartStatus start();
  // Non-RT. Asks the loop to stop after its current wake-up and joins it.
  void stop();
  bool running() const noexcept { return thread_.joinable(); }

  // Non-RT, from one thread: the latest statistics (final once stop() returned).
  LoopStats stats() { return stats_out_.read(); }

  const LoopConfig& config() const noexcept { return config_; }

 private:
  void run(std::int64_t start_ns);

  LoopConfig config_;
  Callback callback_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  LatestValue<LoopStats> stats_out_;
};

}  // namespace isa::rt
