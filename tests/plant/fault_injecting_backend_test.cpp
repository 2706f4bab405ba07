// The fault-injecting backend around a simulated plant: each fault kind at scripted cycles,
// compared frame by frame with a twin plant read in lockstep without faults; the seeded
// schedule's determinism and rates; validation; no allocation in read/write.
#include "isa/plant/fault_injecting_backend.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "backend_frames.hpp"
#include "isa/config/field_visitor.hpp"
#include "isa/plant/parameters.hpp"
#include "isa/plant/simulated_plant.hpp"

namespace isa::plant {
namespace {

using testing::same_frame;
using testing::same_sensors;

constexpr std::int64_t kStart_ns = 5'000'000'000;
constexpr std::int64_t kPeriod_ns = 100'000;

PlantParams moving_params() {
  PlantParams params = default_plant_params();
  params.sensors.noise_enabled = true;  // every analogue channel changes every frame
  return params;
}

struct Read {
  ReadStatus status;
  BackendFrame frame;
};

// An injector around a plant, and a twin plant without faults, read once per period with
// the same command (the spool slightly open, so the piston moves).
class Rig {
 public:
  explicit Rig(const FaultInjectingBackend::Params& params, std::vector<ScriptedFault> script = {})
      : plant_(moving_params(), 0.03),
        twin_(moving_params(), 0.03),
        injector_(plant_, params, std::move(script)) {
    injector_.configure();
    injector_.activate();
    twin_.activate();
    injector_.write(0.05e-3, kStart_ns);
    twin_.write(0.05e-3, kStart_ns);
  }

  // Cycle `reads_.size()`: the injector's read, and the twin's (unfaulted) frame.
  const Read& step() {
    const std::int64_t now = kStart_ns + static_cast<std::int64_t>(reads_.size()) * kPeriod_ns;
    Read twin{twin_.read(now, frame_twin_), {}};
    twin.frame = frame_twin_;
    clean_.push_back(twin);
    Read got{injector_.read(now, frame_), {}};
    got.frame = frame_;
    reads_.push_back(got);
    return reads_.back();
  }
  void run(int cycles) {
    for (int i = 0; i < cycles; ++i) step();
  }

  const Read& read(std::size_t cycle) const { return reads_.at(cycle); }
  const BackendFrame& clean(std::size_t cycle) const { return clean_.at(cycle).frame; }
  FaultInjectingBackend& injector() { return injector_; }

 private:
  SimulatedPlant plant_;
  SimulatedPlant twin_;
  FaultInjectingBackend injector_;
  BackendFrame frame_;
  BackendFrame frame_twin_;
  std::vector<Read> reads_;
  std::vector<Read> clean_;
};

ScriptedFault event(InjectedFault kind, std::uint64_t first, std::uint64_t cycles) {
  ScriptedFault e;
  e.kind = kind;
  e.first_cycle = first;
  e.cycles = cycles;
  return e;
}

TEST(FaultInjectingBackend, WithoutFaultsPassesEveryFrameThrough) {
  Rig rig({});
  rig.run(300);
  for (std::size_t c = 0; c < 300; ++c) {
    ASSERT_EQ(rig.read(c).status, ReadStatus::kFresh) << c;
    ASSERT_TRUE(same_frame(rig.read(c).frame, rig.clean(c))) << c;
  }
  const InjectionCounts& n = rig.injector().counts();
  EXPECT_EQ(n.reads, 300u);
  EXPECT_EQ(n.dropped + n.stale + n.delayed + n.frozen + n.corrupted + n.device_faults + n.lost,
            0u);
  EXPECT_FALSE(same_sensors(rig.read(299).frame.sensors, rig.read(298).frame.sensors))
      << "the frames must change for the comparisons to mean something";
}

TEST(FaultInjectingBackend, DroppedFramesAreStaleThenCountedLostInTheNextFrame) {
  Rig rig({}, {event(InjectedFault::kDrop, 5, 3)});
  rig.run(12);
  for (std::size_t c = 5; c < 8; ++c) {
    EXPECT_EQ(rig.read(c).status, ReadStatus::kStale) << c;
    EXPECT_TRUE(same_frame(rig.read(c).frame, rig.read(4).frame)) << c;
  }
  EXPECT_EQ(rig.read(8).status, ReadStatus::kFresh);
  EXPECT_EQ(rig.read(8).frame.frames_lost, 3u);
  EXPECT_EQ(rig.read(8).frame.device_sequence - rig.read(4).frame.device_sequence, 4u);
  BackendFrame expected = rig.clean(8);
  expected.frames_lost = 3;
  EXPECT_TRUE(same_frame(rig.read(8).frame, expected));
  EXPECT_EQ(rig.read(9).frame.frames_lost, 0u);
  EXPECT_EQ(rig.injector().counts().dropped, 3u);
  EXPECT_EQ(rig.injector().counts().stale, 3u);
}

// A delay of d cycles from cycle 10 to 29: no newer frame for d cycles, then the frames of
// d cycles ago with their receipt times, then at once the newest.
TEST(FaultInjectingBackend, DelayedFramesAreOldWithTheirReceiptTime) {
  constexpr int d = 3;
  ScriptedFault delay = event(InjectedFault::kDelay, 10, 20);
  delay.delay_cycles = d;
  Rig rig({}, {delay});
  rig.run(40);
  for (std::size_t c = 10; c < 10 + d; ++c) {
    EXPECT_EQ(rig.read(c).status, ReadStatus::kStale) << c;
    EXPECT_TRUE(same_frame(rig.read(c).frame, rig.clean(9))) << c;
  }
  for (std::size_t c = 10 + d; c < 30; ++c) {
    EXPECT_EQ(rig.read(c).status, ReadStatus::kFresh) << c;
    EXPECT_TRUE(same_frame(rig.read(c).frame, rig.clean(c - d))) << c;
    EXPECT_EQ(rig.read(c).frame.receipt_ns,
              kStart_ns + static_cast<std::int64_t>(c - d) * kPeriod_ns);
  }
  EXPECT_EQ(rig.read(30).status, ReadStatus::kFresh);
  EXPECT_TRUE(same_frame(rig.read(30).frame, rig.clean(30)));  // superseded, not lost
  const InjectionCounts& n = rig.injector().counts();
  EXPECT_EQ(n.stale, static_cast<std::uint64_t>(d));
  EXPECT_EQ(n.delayed, static_cast<std::uint64_t>(20 - d));
  EXPECT_EQ(n.dropped, 0u);
}

TEST(FaultInjectingBackend, FrozenSensorsRepeatBitIdenticallyWhileTheSequenceAdvances) {
  Rig rig({}, {event(InjectedFault::kFreeze, 20, 15)});
  rig.run(40);
  const SensorFrame before = rig.read(19).frame.sensors;
  for (std::size_t c = 20; c < 35; ++c) {
    const BackendFrame& got = rig.read(c).frame;
    EXPECT_EQ(rig.read(c).status, ReadStatus::kFresh) << c;
    EXPECT_EQ(got.device_sequence, rig.clean(c).device_sequence) << c;
    EXPECT_EQ(got.receipt_ns, rig.clean(c).receipt_ns) << c;
    EXPECT_EQ(got.sensors.time_s, rig.clean(c).sensors.time_s) << c;
    SensorFrame values = got.sensors;
    values.time_s = before.time_s;
    EXPECT_TRUE(same_sensors(values, before)) << c;
  }
  EXPECT_TRUE(same_frame(rig.read(35).frame, rig.clean(35)));
  EXPECT_EQ(rig.injector().counts().frozen, 15u);
}

TEST(FaultInjectingBackend, CorruptsTheNamedChannelOnly) {
  for (int ch = 0; ch < kSensorChannelCount; ++ch) {
    for (const InjectedFault kind :
         {InjectedFault::kCorruptNonFinite, InjectedFault::kCorruptOutOfRange}) {
      const auto channel = static_cast<SensorChannel>(ch);
      SCOPED_TRACE(::testing::Message() << "channel " << ch << " kind " << static_cast<int>(kind));
      ScriptedFault corrupt = event(kind, 7, 2);
      corrupt.channel = channel;
      Rig rig({}, {corrupt});
      rig.run(10);
      for (std::size_t c = 7; c < 9; ++c) {
        EXPECT_EQ(rig.read(c).status, ReadStatus::kFresh);
        BackendFrame got = rig.read(c).frame;
        const double value = channel_value(got.sensors, channel);
        if (kind == InjectedFault::kCorruptNonFinite) {
          EXPECT_TRUE(std::isnan(value));
        } else {
          EXPECT_EQ(value, FaultInjectingBackend::kOutOfRangeValue);
        }
        BackendFrame clean = rig.clean(c);
        channel_value(got.sensors, channel) = channel_value(clean.sensors, channel);
        EXPECT_TRUE(same_frame(got, clean));
      }
      EXPECT_TRUE(same_frame(rig.read(9).frame, rig.clean(9)));
      EXPECT_EQ(rig.injector().counts().corrupted, 2u);
    }
  }
}

TEST(FaultInjectingBackend, DeviceFaultSetsTheStatusWord) {
  ScriptedFault fault = event(InjectedFault::kDeviceFault, 4, 2);
  fault.device_status = 0x24;
  Rig rig({}, {fault});
  rig.run(8);
  for (std::size_t c = 4; c < 6; ++c) {
    EXPECT_EQ(rig.read(c).status, ReadStatus::kDeviceFault) << c;
    EXPECT_EQ(rig.read(c).frame.device_status, 0x24u);
    BackendFrame got = rig.read(c).frame;
    got.device_status = 0;
    EXPECT_TRUE(same_frame(got, rig.clean(c)));
  }
  EXPECT_EQ(rig.read(6).status, ReadStatus::kFresh);
  EXPECT_EQ(rig.read(6).frame.device_status, 0u);
  EXPECT_EQ(rig.injector().counts().device_faults, 2u);
}

// kLost every read, the caller's frame left as it was; the outage's frames are not reported
// again in frames_lost when the link comes back.
TEST(FaultInjectingBackend, LinkLossIsLostEveryReadAndReportedOnce) {
  Rig rig({}, {event(InjectedFault::kLinkLoss, 10, 25)});
  rig.run(40);
  for (std::size_t c = 10; c < 35; ++c) {
    EXPECT_EQ(rig.read(c).status, ReadStatus::kLost) << c;
    EXPECT_TRUE(same_frame(rig.read(c).frame, rig.read(9).frame)) << c;
  }
  EXPECT_EQ(rig.read(35).status, ReadStatus::kFresh);
  EXPECT_TRUE(same_frame(rig.read(35).frame, rig.clean(35)));
  EXPECT_EQ(rig.injector().counts().lost, 25u);
  EXPECT_EQ(rig.injector().counts().dropped, 0u);
}

// A device slower than the loop (1 kHz frames, 10 kHz reads): its own stale reads pass
// through and are not counted as injected; a drop hits the next frame that comes.
TEST(FaultInjectingBackend, ASlowerDevicesStaleReadsPassThrough) {
  PlantParams params = moving_params();
  params.integration.control_period_s = 1e-3;
  SimulatedPlant plant(params);
  FaultInjectingBackend injector(plant, {}, {event(InjectedFault::kDrop, 25, 1)});
  injector.activate();
  BackendFrame frame;
  std::vector<ReadStatus> got;
  for (int i = 0; i < 50; ++i) got.push_back(injector.read(kStart_ns + i * kPeriod_ns, frame));
  for (int i = 0; i < 50; ++i) {
    // A frame every 10th cycle; the drop in cycle 25 finds none to drop.
    EXPECT_EQ(got[i], i % 10 == 0 ? ReadStatus::kFresh : ReadStatus::kStale) << i;
  }
  EXPECT_EQ(injector.counts().dropped, 0u);  // no frame came in cycle 25
  EXPECT_EQ(injector.counts().stale, 0u);

  FaultInjectingBackend dropping(plant, {}, {event(InjectedFault::kDrop, 30, 1)});
  dropping.activate();
  got.clear();
  for (int i = 0; i < 50; ++i) {
    got.push_back(dropping.read(kStart_ns + 10'000'000 + i * kPeriod_ns, frame));
    if (i == 40) {
      EXPECT_EQ(frame.frames_lost, 1u);
    }
  }
  EXPECT_EQ(got[30], ReadStatus::kStale);
  EXPECT_EQ(got[40], ReadStatus::kFresh);
  EXPECT_EQ(dropping.counts().dropped, 1u);
  EXPECT_EQ(dropping.counts().stale, 1u);
}

FaultInjectingBackend::Params random_params(int seed) {
  FaultInjectingBackend::Params p;
  p.seed = seed;
  p.drop_rate = 0.05;
  p.corrupt_rate = 0.02;
  p.device_fault_rate = 0.01;
  p.delay_rate = 0.002;
  p.delay_cycles = 4;
  p.delay_duration_cycles = 50;
  p.freeze_rate = 0.002;
  p.freeze_duration_cycles = 30;
  p.link_loss_rate = 0.001;
  p.link_loss_duration_cycles = 20;
  return p;
}

std::vector<ReadStatus> statuses(FaultInjectingBackend::Params params, int cycles) {
  Rig rig(params);
  std::vector<ReadStatus> out;
  for (int i = 0; i < cycles; ++i) out.push_back(rig.step().status);
  return out;
}

TEST(FaultInjectingBackend, TheSeededScheduleIsDeterministic) {
  for (const int seed : {1, 42, 20261218}) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    EXPECT_EQ(statuses(random_params(seed), 5000), statuses(random_params(seed), 5000));
    EXPECT_NE(statuses(random_params(seed), 5000), statuses(random_params(seed + 1), 5000));
  }
}

// Per-frame rates over 100000 cycles, within 5 binomial standard deviations; bursts start at
// their rate in the cycles where none runs.
TEST(FaultInjectingBackend, TheRandomScheduleFollowsItsRates) {
  const int seed = 7;
  SCOPED_TRACE(::testing::Message() << "seed " << seed);
  FaultInjectingBackend::Params p;
  p.seed = seed;
  p.drop_rate = 0.1;
  p.corrupt_rate = 0.03;
  p.device_fault_rate = 0.01;
  Rig rig(p);
  constexpr int kCycles = 100000;
  rig.run(kCycles);
  const InjectionCounts& n = rig.injector().counts();
  const auto expect_rate = [&](std::uint64_t count, double rate, double attempts) {
    const double mean = rate * attempts;
    EXPECT_NEAR(static_cast<double>(count), mean, 5.0 * std::sqrt(mean * (1.0 - rate)));
  };
  expect_rate(n.dropped, 0.1, kCycles);
  expect_rate(n.stale, 0.1, kCycles);
  // Corruptions and device faults act on the frames that get through.
  expect_rate(n.corrupted, 0.03, 0.9 * kCycles);
  expect_rate(n.device_faults, 0.01, 0.9 * kCycles);

  FaultInjectingBackend::Params loss;
  loss.seed = seed;
  loss.link_loss_rate = 0.01;
  loss.link_loss_duration_cycles = 10;
  Rig lossy(loss);
  lossy.run(kCycles);
  // Mean cycle of an outage-and-gap: 10 lost plus 1/rate up; the lost fraction 10 / (10 + 100).
  const double lost_fraction = static_cast<double>(lossy.injector().counts().lost) / kCycles;
  EXPECT_NEAR(lost_fraction, 10.0 / 110.0, 0.01);
}

TEST(FaultInjectingBackend, ActivateRestartsTheSchedule) {
  SimulatedPlant plant(moving_params());
  FaultInjectingBackend injector(plant, random_params(3));
  const auto run = [&] {
    injector.activate();
    std::vector<ReadStatus> out;
    BackendFrame frame;
    for (int i = 0; i < 3000; ++i) out.push_back(injector.read(kStart_ns + i * kPeriod_ns, frame));
    return out;
  };
  const std::vector<ReadStatus> first = run();
  const InjectionCounts counts = injector.counts();
  EXPECT_GT(counts.dropped, 0u);
  EXPECT_EQ(run(), first);
  EXPECT_EQ(injector.counts().dropped, counts.dropped);
  EXPECT_EQ(injector.cycle(), 3000u);
}

std::optional<std::string> error_of(const FaultInjectingBackend::Params& params,
                                    std::vector<ScriptedFault> script = {}) {
  SimulatedPlant plant(default_plant_params());
  try {
    FaultInjectingBackend injector(plant, params, std::move(script));
  } catch (const config::ConfigError& e) {
    return std::string(e.what());
  }
  return std::nullopt;
}

TEST(FaultInjectingBackend, BadParamsAreRejectedNamingTheField) {
  EXPECT_FALSE(error_of({}).has_value());
  FaultInjectingBackend::Params p;
  p.drop_rate = 1.5;
  ASSERT_TRUE(error_of(p).has_value());
  EXPECT_NE(error_of(p)->find("drop_rate = 1.5"), std::string::npos) << *error_of(p);
  EXPECT_NE(error_of(p)->find("[0, 1]"), std::string::npos) << *error_of(p);
  p = {};
  p.delay_cycles = FaultInjectingBackend::kMaxDelayCycles + 1;
  ASSERT_TRUE(error_of(p).has_value());
  EXPECT_NE(error_of(p)->find("delay_cycles = 129"), std::string::npos) << *error_of(p);
  p = {};
  p.freeze_duration_cycles = 0;
  EXPECT_NE(error_of(p).value_or("").find("freeze_duration_cycles = 0"), std::string::npos);

  ScriptedFault delay = event(InjectedFault::kDelay, 0, 5);
  delay.delay_cycles = 500;
  ScriptedFault zero = event(InjectedFault::kDrop, 0, 0);
  ScriptedFault no_bits = event(InjectedFault::kDeviceFault, 0, 1);
  no_bits.device_status = 0;
  const std::string error =
      error_of({}, {event(InjectedFault::kDrop, 0, 1), delay, zero, no_bits}).value_or("");
  EXPECT_NE(error.find("script[1].delay_cycles = 500"), std::string::npos) << error;
  EXPECT_NE(error.find("script[2].cycles = 0"), std::string::npos) << error;
  EXPECT_NE(error.find("script[3].device_status"), std::string::npos) << error;
  EXPECT_EQ(error.find("script[0]"), std::string::npos) << error;
}

TEST(FaultInjectingBackend, ReadAndWriteAllocateNothing) {
  FaultInjectingBackend::Params p = random_params(11);
  p.delay_cycles = FaultInjectingBackend::kMaxDelayCycles;  // the whole ring in use
  p.delay_duration_cycles = 300;
  SimulatedPlant plant(moving_params());
  FaultInjectingBackend injector(plant, p, {event(InjectedFault::kFreeze, 100, 50)});
  injector.activate();
  BackendFrame frame;
  const control::testing::AllocationCounter counter;
  for (int i = 0; i < 20000; ++i) {
    injector.write(0.01e-3 * std::sin(i * 1e-2), kStart_ns + i * kPeriod_ns);
    injector.read(kStart_ns + i * kPeriod_ns, frame);
  }
  EXPECT_EQ(counter.allocations(), 0);
  const InjectionCounts& n = injector.counts();
  EXPECT_GT(n.dropped * n.delayed * n.frozen * n.corrupted * n.device_faults * n.lost, 0u)
      << "every kind of fault ran";
}

}  // namespace
}  // namespace isa::plant
