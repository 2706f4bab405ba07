// The backend link check: its limit on both sides (N - 1 missed frames pass, N fault) for
// several limits and frame/loop period ratios, device faults at once, causes clearing, counts
// and frame ages; then driven by the fault-injecting backend around a simulated plant, with
// scripted and seeded faults, its counts compared with what was injected. No allocation.
#include "isa/supervision/link_check.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "isa/plant/fault_injecting_backend.hpp"
#include "isa/plant/parameters.hpp"
#include "isa/plant/simulated_plant.hpp"

namespace isa::supervision {
namespace {

using plant::BackendFrame;
using plant::ReadStatus;

constexpr std::int64_t kStart_ns = 2'000'000'000;
constexpr std::int64_t kPeriod_ns = 100'000;
constexpr double kPeriod_s = 100e-6;
constexpr service::FaultSet kLink = service::bit(service::Fault::kBackendLink);

LinkCheck::Params with_limit(int max_missed_frames) {
  LinkCheck::Params params;
  params.max_missed_frames = max_missed_frames;
  return params;
}

// Feeds statuses one cycle apart; fresh frames are received at their cycle's time.
class Feed {
 public:
  explicit Feed(LinkCheck& check) : check_(check) {}
  service::FaultSet step(ReadStatus status, std::uint32_t frames_lost = 0,
                         std::uint32_t device_status = 0) {
    const std::int64_t now = kStart_ns + cycle_++ * kPeriod_ns;
    if (status == ReadStatus::kFresh || status == ReadStatus::kDeviceFault) {
      frame_.receipt_ns = now;
      frame_.frames_lost = frames_lost;
      frame_.device_status = device_status;
    }
    return check_.step(status, frame_, now);
  }
  service::FaultSet repeat(ReadStatus status, int cycles) {
    service::FaultSet faults = 0;
    for (int i = 0; i < cycles; ++i) faults = step(status);
    return faults;
  }

 private:
  LinkCheck& check_;
  BackendFrame frame_;
  std::int64_t cycle_ = 0;
};

std::optional<std::string> construction_error(const LinkCheck::Params& params, double frame_s,
                                              double cycle_s) {
  try {
    LinkCheck check(params, frame_s, cycle_s);
  } catch (const config::ConfigError& e) {
    return std::string(e.what());
  }
  return std::nullopt;
}

TEST(LinkCheck, BadParamsAndPeriodsAreRejectedNamingTheField) {
  EXPECT_FALSE(construction_error({}, kPeriod_s, kPeriod_s).has_value());
  EXPECT_EQ(LinkCheck::Params{}.max_missed_frames, 10);
  const std::string zero = construction_error(with_limit(0), kPeriod_s, kPeriod_s).value_or("");
  EXPECT_NE(zero.find("max_missed_frames = 0"), std::string::npos) << zero;
  EXPECT_NE(zero.find("outside the allowed range [1, "), std::string::npos) << zero;
  const std::string period = construction_error({}, 0.0, -1.0).value_or("");
  EXPECT_NE(period.find("frame_period_s = 0"), std::string::npos) << period;
  EXPECT_NE(period.find("cycle_period_s = -1"), std::string::npos) << period;
}

TEST(LinkCheck, FaultsAtTheLimitOfMissedFramesNotBefore) {
  for (const int limit : {1, 2, 10, 37}) {
    SCOPED_TRACE(::testing::Message() << "limit " << limit);
    LinkCheck check(with_limit(limit), kPeriod_s, kPeriod_s);
    Feed feed(check);
    EXPECT_EQ(feed.step(ReadStatus::kFresh), 0u);
    EXPECT_EQ(feed.repeat(ReadStatus::kStale, limit - 1), 0u);
    EXPECT_EQ(check.missed_cycles(), limit - 1);
    EXPECT_EQ(feed.step(ReadStatus::kFresh), 0u);  // the count starts again
    EXPECT_EQ(check.missed_cycles(), 0);
    EXPECT_EQ(feed.repeat(ReadStatus::kStale, limit - 1), 0u);
    EXPECT_EQ(feed.step(ReadStatus::kStale), kLink);
    EXPECT_EQ(check.present(), kLink);
    EXPECT_EQ(check.reason(), "backend link: no fresh frame for " + std::to_string(limit) +
                                  " frame periods of 100 us (limit " + std::to_string(limit) + ")");
    EXPECT_EQ(feed.repeat(ReadStatus::kStale, 5), kLink);
    EXPECT_EQ(feed.step(ReadStatus::kFresh), 0u);  // the cause has gone
    EXPECT_EQ(check.reason(), "");
    EXPECT_EQ(check.counts().stale, static_cast<std::uint64_t>(2 * (limit - 1) + 1 + 5));
    EXPECT_EQ(check.counts().fresh, 3u);
  }
}

TEST(LinkCheck, LostReadsAreMissedAndLostFrames) {
  LinkCheck check(with_limit(4), kPeriod_s, kPeriod_s);
  Feed feed(check);
  feed.step(ReadStatus::kFresh);
  EXPECT_EQ(feed.step(ReadStatus::kLost), 0u);
  EXPECT_EQ(feed.step(ReadStatus::kStale), 0u);
  EXPECT_EQ(feed.step(ReadStatus::kLost), 0u);
  EXPECT_EQ(feed.step(ReadStatus::kLost), kLink);
  EXPECT_EQ(feed.step(ReadStatus::kFresh, 2), 0u);  // two more the link knows it missed
  EXPECT_EQ(check.counts().lost_reads, 3u);
  EXPECT_EQ(check.counts().frames_lost, 5u);
  EXPECT_EQ(check.counts().stale, 1u);
  EXPECT_EQ(check.counts().cycles, 6u);
}

TEST(LinkCheck, ADeviceFaultTripsAtOnceAndClearsWithAFreshFrame) {
  LinkCheck check({}, kPeriod_s, kPeriod_s);
  Feed feed(check);
  feed.step(ReadStatus::kFresh);
  EXPECT_EQ(feed.step(ReadStatus::kDeviceFault, 0, 0x24), kLink);
  EXPECT_EQ(check.reason(), "backend link: device status 0x24 (device fault)");
  EXPECT_EQ(feed.repeat(ReadStatus::kStale, 3), kLink);  // no news: the device said faulted
  EXPECT_EQ(check.missed_cycles(), 3);
  EXPECT_EQ(feed.step(ReadStatus::kDeviceFault, 0, 0x24), kLink);
  EXPECT_EQ(check.missed_cycles(), 0);  // a frame came: the link is alive
  EXPECT_EQ(feed.step(ReadStatus::kFresh), 0u);
  EXPECT_EQ(check.reason(), "");
  EXPECT_EQ(check.counts().device_faults, 2u);
}

// A device streaming at 1 kHz to a 10 kHz loop: 9 stale reads a frame are normal; the limit
// is max_missed_frames frame periods, in cycles.
TEST(LinkCheck, ASlowerDeviceMissesAFrameOnlyAfterItsFramePeriod) {
  for (const int limit : {1, 3}) {
    SCOPED_TRACE(::testing::Message() << "limit " << limit);
    LinkCheck check(with_limit(limit), 10 * kPeriod_s, kPeriod_s);
    EXPECT_EQ(check.cycles_per_frame(), 10);
    EXPECT_EQ(check.limit_cycles(), 10 * limit);
    Feed feed(check);
    for (int frame = 0; frame < 100; ++frame) {
      ASSERT_EQ(feed.step(ReadStatus::kFresh), 0u);
      ASSERT_EQ(feed.repeat(ReadStatus::kStale, 9), 0u);
    }
    EXPECT_EQ(feed.repeat(ReadStatus::kStale, 10 * limit - 10), 0u);
    EXPECT_EQ(feed.step(ReadStatus::kStale), kLink);
    EXPECT_NE(check.reason().find("for " + std::to_string(limit) + " frame periods of 1000 us"),
              std::string_view::npos)
        << check.reason();
  }
}

TEST(LinkCheck, FrameAgeIsTheTimeSinceTheNewestFrameCame) {
  LinkCheck check({}, kPeriod_s, kPeriod_s);
  Feed feed(check);
  feed.step(ReadStatus::kStale);  // no frame yet: no age
  EXPECT_EQ(check.frame_age_ns(), 0);
  feed.step(ReadStatus::kFresh);
  EXPECT_EQ(check.frame_age_ns(), 0);
  feed.repeat(ReadStatus::kStale, 4);
  EXPECT_EQ(check.frame_age_ns(), 4 * kPeriod_ns);
  feed.step(ReadStatus::kLost);
  EXPECT_EQ(check.frame_age_ns(), 5 * kPeriod_ns);
  feed.step(ReadStatus::kFresh);
  EXPECT_EQ(check.frame_age_ns(), 0);
  EXPECT_EQ(check.max_frame_age_ns(), 5 * kPeriod_ns);
  check.reset();
  EXPECT_EQ(check.max_frame_age_ns(), 0);
  EXPECT_EQ(check.counts().cycles, 0u);
}

TEST(LinkCheck, StepAllocatesNothing) {
  LinkCheck check(with_limit(3), kPeriod_s, kPeriod_s);
  Feed feed(check);
  const control::testing::AllocationCounter counter;
  for (int i = 0; i < 1000; ++i) {
    feed.step(ReadStatus::kFresh, 1);
    feed.repeat(ReadStatus::kStale, 4);  // trips: the reason is written
    feed.step(ReadStatus::kLost);
    feed.step(ReadStatus::kDeviceFault, 0, 0xdead);
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_EQ(check.counts().device_faults, 1000u);
}

// ---- driven by the fault-injecting backend around a simulated plant ----

// A plant behind an injector behind the check, read once per period.
class Loop {
 public:
  Loop(const plant::FaultInjectingBackend::Params& params, std::vector<plant::ScriptedFault> script,
       LinkCheck::Params limits = {})
      : plant_(plant::default_plant_params()),
        injector_(plant_, params, std::move(script)),
        check_(limits, injector_.control_period_s(), kPeriod_s) {
    injector_.activate();
    injector_.write(0.05e-3, kStart_ns);
  }
  service::FaultSet step() {
    const std::int64_t now = kStart_ns + cycle_++ * kPeriod_ns;
    status_ = injector_.read(now, frame_);
    return check_.step(status_, frame_, now);
  }
  // The cycles at which the fault was present.
  std::vector<std::int64_t> run(int cycles) {
    std::vector<std::int64_t> faulted;
    for (int i = 0; i < cycles; ++i) {
      const std::int64_t cycle = cycle_;
      if (step() != 0) faulted.push_back(cycle);
    }
    return faulted;
  }
  ReadStatus status() const { return status_; }
  const LinkCheck& check() const { return check_; }
  const plant::InjectionCounts& injected() const { return injector_.counts(); }

 private:
  plant::SimulatedPlant plant_;
  plant::FaultInjectingBackend injector_;
  LinkCheck check_;
  BackendFrame frame_;
  ReadStatus status_ = ReadStatus::kFresh;
  std::int64_t cycle_ = 0;
};

plant::ScriptedFault scripted(plant::InjectedFault kind, std::uint64_t first,
                              std::uint64_t cycles) {
  plant::ScriptedFault event;
  event.kind = kind;
  event.first_cycle = first;
  event.cycles = cycles;
  return event;
}

std::vector<std::int64_t> range(std::int64_t first, std::int64_t end) {
  std::vector<std::int64_t> cycles;
  for (std::int64_t c = first; c < end; ++c) cycles.push_back(c);
  return cycles;
}

TEST(LinkCheckWithInjector, DroppingNMinusOneFramesPassesNFaults) {
  const int n = LinkCheck::Params{}.max_missed_frames;
  Loop below({}, {scripted(plant::InjectedFault::kDrop, 50, n - 1)});
  EXPECT_TRUE(below.run(200).empty());
  EXPECT_EQ(below.check().counts().stale, static_cast<std::uint64_t>(n - 1));
  EXPECT_EQ(below.check().counts().stale, below.injected().stale);
  EXPECT_EQ(below.check().counts().frames_lost, below.injected().dropped);

  Loop at({}, {scripted(plant::InjectedFault::kDrop, 50, n)});
  // Present from the n-th dropped frame until the first frame through.
  EXPECT_EQ(at.run(200), range(50 + n - 1, 50 + n));
  EXPECT_EQ(at.check().counts().frames_lost, static_cast<std::uint64_t>(n));
  EXPECT_EQ(at.check().counts().stale, at.injected().stale);
}

// A delay of d cycles: d stale reads when it starts, then frames d periods old.
TEST(LinkCheckWithInjector, ADelayIsCountedStaleAndAged) {
  for (const int d : {3, 9, 10, 25}) {
    SCOPED_TRACE(::testing::Message() << "delay " << d);
    plant::ScriptedFault delay = scripted(plant::InjectedFault::kDelay, 100, 200);
    delay.delay_cycles = d;
    Loop loop({}, {delay});
    const std::vector<std::int64_t> faulted = loop.run(400);
    EXPECT_EQ(loop.check().counts().stale, static_cast<std::uint64_t>(d));
    EXPECT_EQ(loop.check().counts().stale, loop.injected().stale);
    EXPECT_EQ(loop.check().max_frame_age_ns(), d * kPeriod_ns);
    EXPECT_EQ(loop.check().counts().frames_lost, 0u);
    // At the default limit of 10 a delay of 10 cycles or more faults while it starts.
    const int n = LinkCheck::Params{}.max_missed_frames;
    EXPECT_EQ(faulted, d < n ? std::vector<std::int64_t>{} : range(100 + n - 1, 100 + d));
  }
}

TEST(LinkCheckWithInjector, ADeviceStatusFaultTripsAtOnce) {
  plant::ScriptedFault fault = scripted(plant::InjectedFault::kDeviceFault, 30, 4);
  fault.device_status = 0x80;
  Loop loop({}, {fault});
  EXPECT_EQ(loop.run(30), std::vector<std::int64_t>{});
  EXPECT_EQ(loop.step(), kLink);
  EXPECT_EQ(loop.status(), ReadStatus::kDeviceFault);
  EXPECT_EQ(loop.check().reason(), "backend link: device status 0x80 (device fault)");
  EXPECT_EQ(loop.run(10), range(31, 34));
  EXPECT_EQ(loop.check().counts().device_faults, loop.injected().device_faults);
}

TEST(LinkCheckWithInjector, ALostLinkFaultsAfterTheLimit) {
  Loop loop({}, {scripted(plant::InjectedFault::kLinkLoss, 40, 100)});
  EXPECT_EQ(loop.run(300), range(40 + 10 - 1, 140));
  EXPECT_EQ(loop.check().counts().lost_reads, 100u);
  EXPECT_EQ(loop.check().counts().lost_reads, loop.injected().lost);
  EXPECT_EQ(loop.check().counts().frames_lost, 100u);
  EXPECT_EQ(loop.check().max_frame_age_ns(), 100 * kPeriod_ns);  // at the last lost read
}

// A seeded mix of every fault: what the check counted equals what was injected.
TEST(LinkCheckWithInjector, CountsEqualTheInjectorsOnASeededSchedule) {
  for (const int seed : {1, 99, 20261218}) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    plant::FaultInjectingBackend::Params p;
    p.seed = seed;
    p.drop_rate = 0.05;
    p.corrupt_rate = 0.01;
    p.device_fault_rate = 0.002;
    p.delay_rate = 0.001;
    p.delay_cycles = 6;
    p.delay_duration_cycles = 80;
    p.freeze_rate = 0.001;
    p.freeze_duration_cycles = 40;
    p.link_loss_rate = 0.0005;
    p.link_loss_duration_cycles = 30;
    Loop loop(p, {});
    const std::vector<std::int64_t> faulted = loop.run(50000);
    // Until a frame comes, the last drops are not reported yet.
    while (loop.status() != ReadStatus::kFresh && loop.status() != ReadStatus::kDeviceFault) {
      loop.step();
    }
    const LinkCheck::Counts& seen = loop.check().counts();
    const plant::InjectionCounts& injected = loop.injected();
    EXPECT_EQ(seen.cycles, injected.reads);
    EXPECT_EQ(seen.stale, injected.stale);
    EXPECT_EQ(seen.lost_reads, injected.lost);
    EXPECT_EQ(seen.frames_lost, injected.lost + injected.dropped);
    EXPECT_EQ(seen.device_faults, injected.device_faults);
    EXPECT_EQ(seen.fresh + seen.stale + seen.lost_reads + seen.device_faults, seen.cycles);
    EXPECT_GT(injected.lost, 0u);  // outages of 30 cycles ran: they must have faulted
    EXPECT_FALSE(faulted.empty());
  }
}

}  // namespace
}  // namespace isa::supervision
