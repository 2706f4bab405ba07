#include "isa/rt/periodic_loop.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <future>
#include <stdexcept>
#include <utility>

#include "isa/rt/clock.hpp"
#include "isa/rt/realtime_setup.hpp"

namespace isa::rt {
namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

void sleep_until_ns(std::int64_t deadline_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

std::uint32_t saturate_u32(std::uint64_t value) noexcept {
  return static_cast<std::uint32_t>(std::min<std::uint64_t>(value, UINT32_MAX));
}

}  // namespace

std::string LoopConfig::validate() const {
  if (period_ns < 1000 || period_ns > kNsPerS) {
    return "period_ns = " + std::to_string(period_ns) + ", allowed [1000, 1000000000]";
  }
  if (histogram_bin_ns < 0) {
    return "histogram_bin_ns = " + std::to_string(histogram_bin_ns) +
           ", allowed >= 0 (0: period_ns / 64)";
  }
  if (stats_every_wakeups == 0) return "stats_every_wakeups = 0, allowed >= 1";
  if (stall_threshold_ns <= 0) {
    return "stall_threshold_ns = " + std::to_string(stall_threshold_ns) + ", allowed > 0";
  }
  if (max_catch_up_cycles > 1000) {
    return "max_catch_up_cycles = " + std::to_string(max_catch_up_cycles) + ", allowed [0, 1000]";
  }
  return {};
}

CycleScheduler::Plan CycleScheduler::on_wakeup(std::int64_t now_ns) noexcept {
  Plan plan;
  plan.latency_ns = now_ns - next_due_ns();
  // Slots after next_slot_ that are already due as well.
  const std::uint64_t missed =
      plan.latency_ns > 0 ? static_cast<std::uint64_t>(plan.latency_ns / period_ns_) : 0;
  plan.late = missed > 0;
  const std::uint64_t run_late =
      policy_ == LatePolicy::kCatchUp ? std::min<std::uint64_t>(missed, max_catch_up_) : 0;
  plan.skipped = missed - run_late;
  plan.first_slot = next_slot_ + plan.skipped;
  plan.first_periods = saturate_u32(plan.skipped + 1);
  plan.calls = static_cast<std::uint32_t>(run_late + 1);
  next_slot_ += missed + 1;
  return plan;
}

PeriodicLoop::PeriodicLoop(LoopConfig config, Callback callback)
    : config_(std::move(config)), callback_(std::move(callback)) {
  if (const std::string error = config_.validate(); !error.empty()) {
    throw std::invalid_argument("LoopConfig: " + error);
  }
  if (!callback_) throw std::invalid_argument("PeriodicLoop: empty callback");
  if (config_.histogram_bin_ns == 0) config_.histogram_bin_ns = config_.period_ns / 64;
  LoopStats initial;
  initial.latency = LatencyHistogram(config_.histogram_bin_ns);
  initial.execution = LatencyHistogram(config_.execution_bin_ns());
  stats_out_.write(initial);
}

PeriodicLoop::~PeriodicLoop() {
  stop();
}

PeriodicLoop::StartStatus PeriodicLoop::start() {
  StartStatus status;
  if (thread_.joinable()) {
    status.message = "already running";
    return status;
  }
  std::promise<StartStatus> setup;
  std::future<StartStatus> setup_done = setup.get_future();
  thread_ = std::thread([this, &setup] {
    StartStatus s;
    std::string message;
    if (config_.lock_memory) {
      const SetupStatus lock = lock_memory();
      s.memory_locked = lock.ok;
      message = lock.message;
    }
    if (config_.use_fifo) {
      const SetupStatus fifo = set_fifo_priority(config_.fifo_priority);
      s.fifo = fifo.ok;
      message += (message.empty() ? "" : "; ") + fifo.message;
    }
    if (config_.cpu >= 0) {
      const SetupStatus pin = pin_to_cpu(config_.cpu);
      s.pinned = pin.ok;
      message += (message.empty() ? "" : "; ") + pin.message;
    }
    prefault_stack();
    s.started = true;
    s.message = message.empty() ? "no real-time settings requested" : message;
    // Take the start time before the hand-back, so nothing after it touches `setup`.
    const std::int64_t start_ns = monotonic_now_ns() + config_.period_ns;
    setup.set_value(std::move(s));
    run(start_ns);
  });
  return setup_done.get();
}

void PeriodicLoop::stop() {
  stop_.store(true, std::memory_order_relaxed);
  if (thread_.joinable()) thread_.join();
}

void PeriodicLoop::run(std::int64_t start_ns) {
  CycleScheduler scheduler(start_ns, config_.period_ns, config_.late_policy,
                           config_.max_catch_up_cycles);
  LoopStats local;
  local.latency = LatencyHistogram(config_.histogram_bin_ns);
  local.execution = LatencyHistogram(config_.execution_bin_ns());
  std::uint32_t until_publish = config_.stats_every_wakeups;

  while (!stop_.load(std::memory_order_relaxed)) {
    sleep_until_ns(scheduler.next_due_ns());
    const std::int64_t now_ns = monotonic_now_ns();
    const CycleScheduler::Plan plan = scheduler.on_wakeup(now_ns);

    ++local.wakeups;
    local.late_wakeups += plan.late ? 1 : 0;
    local.skipped_slots += plan.skipped;
    local.max_latency_ns = std::max(local.max_latency_ns, plan.latency_ns);
    local.latency.add(plan.latency_ns);
    if (plan.latency_ns >= config_.stall_threshold_ns) {
      ++local.stalls;
      local.longest_stall_ns = std::max(local.longest_stall_ns, plan.latency_ns);
    }

    std::int64_t call_start_ns = now_ns;
    for (std::uint32_t i = 0; i < plan.calls; ++i) {
      CycleInfo info;
      info.cycle = plan.first_slot + i;
      info.scheduled_ns = scheduler.due_ns(info.cycle);
      info.periods = i == 0 ? plan.first_periods : 1;
      info.catch_up = i > 0;
      info.late = plan.late;
      info.latency_ns = plan.latency_ns;
      callback_(info);
      const std::int64_t call_end_ns = monotonic_now_ns();
      local.max_execution_ns = std::max(local.max_execution_ns, call_end_ns - call_start_ns);
      local.execution.add(call_end_ns - call_start_ns);
      call_start_ns = call_end_ns;
    }
    local.calls += plan.calls;
    local.catch_up_calls += plan.calls - 1;

    if (--until_publish == 0) {
      stats_out_.write(local);
      until_publish = config_.stats_every_wakeups;
    }
  }
  stats_out_.write(local);
}

}  // namespace isa::rt
