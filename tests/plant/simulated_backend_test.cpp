// The simulated plant as an ActuatorBackend: its clock (plant time 0 at the first read after
// activate()), catch-up of whole periods in read(), stale reads, the frame's receipt time and
// sequence, and write()'s clamping.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "backend_frames.hpp"
#include "isa/plant/parameters.hpp"
#include "isa/plant/simulated_plant.hpp"

namespace isa::plant {
namespace {

using testing::same_sensors;

constexpr std::int64_t kStart_ns = 1'234'567'890'123;  // an arbitrary loop clock
constexpr std::int64_t kPeriod_ns = 100'000;           // the default 10 kHz

PlantParams noisy_params() {
  PlantParams params = default_plant_params();
  params.sensors.noise_enabled = true;  // the noise generator must be stepped alike too
  return params;
}

TEST(SimulatedBackend, PeriodIsTheControlPeriod) {
  const PlantParams params = default_plant_params();
  SimulatedPlant plant(params);
  EXPECT_EQ(plant.control_period_s(), params.integration.control_period_s);
  EXPECT_EQ(std::llround(plant.control_period_s() * 1e9), kPeriod_ns);
}

TEST(SimulatedBackend, FirstReadIsFreshWithTheInitialFrame) {
  SimulatedPlant plant(noisy_params(), 0.03);
  const SimulatedPlant twin(noisy_params(), 0.03);
  ASSERT_EQ(plant.configure(), BackendResult::kOk);
  ASSERT_EQ(plant.activate(), BackendResult::kOk);
  BackendFrame frame;
  EXPECT_EQ(plant.read(kStart_ns, frame), ReadStatus::kFresh);
  EXPECT_TRUE(same_sensors(frame.sensors, twin.sensor_frame()));
  EXPECT_EQ(frame.receipt_ns, kStart_ns);
  EXPECT_EQ(frame.device_sequence, 0u);
  EXPECT_EQ(frame.device_status, 0u);
  EXPECT_EQ(frame.frames_lost, 0u);
  EXPECT_EQ(plant.period_count(), 0u);
}

// A late wake-up k periods on: k periods integrated, bit-identical to k advance() calls.
TEST(SimulatedBackend, ReadCatchesUpWholePeriodsBitIdenticallyToAdvance) {
  for (const int k : {1, 2, 7, 30}) {
    SCOPED_TRACE(k);
    SimulatedPlant plant(noisy_params(), 0.03);
    SimulatedPlant twin(noisy_params(), 0.03);
    plant.activate();
    BackendFrame frame;
    plant.read(kStart_ns, frame);
    plant.write(0.2e-3, kStart_ns);
    twin.apply_valve_command(0.2e-3);
    for (int i = 0; i < k; ++i) twin.advance();

    EXPECT_EQ(plant.read(kStart_ns + k * kPeriod_ns, frame), ReadStatus::kFresh);
    EXPECT_EQ(plant.period_count(), static_cast<std::uint64_t>(k));
    EXPECT_TRUE(same_sensors(frame.sensors, twin.sensor_frame()));
    for (int i = 0; i < kStateSize; ++i) {
      EXPECT_EQ(testing::bits(plant.state()[i]), testing::bits(twin.state()[i])) << i;
    }
    EXPECT_EQ(frame.device_sequence, static_cast<std::uint32_t>(k));
    EXPECT_EQ(frame.receipt_ns, kStart_ns + k * kPeriod_ns);
  }
}

// Only whole periods run: just short of k periods runs k - 1, and the frame's receipt time is
// the end of the last period run, not the read's time.
TEST(SimulatedBackend, PartialPeriodsWaitForTheNextRead) {
  SimulatedPlant plant(default_plant_params());
  plant.activate();
  BackendFrame frame;
  plant.read(kStart_ns, frame);
  EXPECT_EQ(plant.read(kStart_ns + 3 * kPeriod_ns - 1, frame), ReadStatus::kFresh);
  EXPECT_EQ(plant.period_count(), 2u);
  EXPECT_EQ(frame.receipt_ns, kStart_ns + 2 * kPeriod_ns);
  EXPECT_EQ(plant.read(kStart_ns + 3 * kPeriod_ns + kPeriod_ns / 2, frame), ReadStatus::kFresh);
  EXPECT_EQ(plant.period_count(), 3u);
  EXPECT_EQ(frame.receipt_ns, kStart_ns + 3 * kPeriod_ns);
  EXPECT_EQ(frame.device_sequence, 3u);
}

TEST(SimulatedBackend, ASecondReadAtTheSameTimeIsStaleWithTheSameFrame) {
  SimulatedPlant plant(noisy_params());
  plant.activate();
  plant.write(0.3e-3, kStart_ns);
  BackendFrame first;
  plant.read(kStart_ns, first);
  BackendFrame fresh;
  ASSERT_EQ(plant.read(kStart_ns + 5 * kPeriod_ns, fresh), ReadStatus::kFresh);
  BackendFrame again;
  EXPECT_EQ(plant.read(kStart_ns + 5 * kPeriod_ns, again), ReadStatus::kStale);
  EXPECT_TRUE(testing::same_frame(again, fresh));
  // Also within the same period, and with the clock going back.
  EXPECT_EQ(plant.read(kStart_ns + 6 * kPeriod_ns - 1, again), ReadStatus::kStale);
  EXPECT_EQ(plant.read(kStart_ns, again), ReadStatus::kStale);
  EXPECT_TRUE(testing::same_frame(again, fresh));
  EXPECT_EQ(plant.period_count(), 5u);
}

TEST(SimulatedBackend, ReadOncePerPeriodGivesConsecutiveSequenceAndReceiptTimes) {
  SimulatedPlant plant(default_plant_params());
  plant.activate();
  BackendFrame frame;
  for (std::int64_t i = 0; i < 50; ++i) {
    ASSERT_EQ(plant.read(kStart_ns + i * kPeriod_ns, frame), ReadStatus::kFresh) << i;
    EXPECT_EQ(frame.device_sequence, static_cast<std::uint32_t>(i));
    EXPECT_EQ(frame.receipt_ns, kStart_ns + i * kPeriod_ns);
    EXPECT_EQ(frame.frames_lost, 0u);
    EXPECT_EQ(frame.device_status, 0u);
  }
}

// A control period that is not a whole number of nanoseconds (3 kHz): a loop clocked in
// whole nanoseconds (llround(period * 1e9), as rt::PeriodicLoop is) still gets one period per
// read, with receipt times on its own clock, for as long as it runs.
TEST(SimulatedBackend, APeriodOfFractionalNanosecondsKeepsInStepWithTheLoop) {
  PlantParams params = default_plant_params();
  params.integration.control_period_s = 1.0 / 3000.0;
  SimulatedPlant plant(params);
  const std::int64_t loop_period_ns = std::llround(params.integration.control_period_s * 1e9);
  plant.activate();
  BackendFrame frame;
  for (std::int64_t k = 0; k < 2000; ++k) {
    ASSERT_EQ(plant.read(kStart_ns + k * loop_period_ns, frame), ReadStatus::kFresh) << k;
    ASSERT_EQ(plant.period_count(), static_cast<std::uint64_t>(k)) << k;
    ASSERT_EQ(frame.receipt_ns, kStart_ns + k * loop_period_ns) << k;
  }
}

// write() clamps to the spool range and takes a non-finite demand as null: compared with a
// plant commanded through apply_valve_command() with the clamped value.
TEST(SimulatedBackend, WriteClampsAndANonFiniteDemandIsNull) {
  const PlantParams params = default_plant_params();
  const double range = params.valve.spool_range_m;
  const struct {
    double written;
    double expected;
  } cases[] = {{5.0 * range, range},
               {-5.0 * range, -range},
               {0.5 * range, 0.5 * range},
               {std::numeric_limits<double>::quiet_NaN(), 0.0},
               {std::numeric_limits<double>::infinity(), 0.0},
               {-std::numeric_limits<double>::infinity(), 0.0}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.written);
    SimulatedPlant plant(params, 0.05);
    SimulatedPlant twin(params, 0.05);
    plant.activate();
    BackendFrame frame;
    plant.read(kStart_ns, frame);
    plant.write(c.written, kStart_ns);
    twin.apply_valve_command(c.expected);
    for (int i = 0; i < 20; ++i) twin.advance();
    plant.read(kStart_ns + 20 * kPeriod_ns, frame);
    EXPECT_TRUE(same_sensors(frame.sensors, twin.sensor_frame()));
  }
  // The comparison can fail: a clamped and an unclamped plant differ.
  SimulatedPlant a(params, 0.05);
  SimulatedPlant b(params, 0.05);
  a.apply_valve_command(range);
  b.apply_valve_command(0.5 * range);
  for (int i = 0; i < 20; ++i) {
    a.advance();
    b.advance();
  }
  EXPECT_FALSE(same_sensors(a.sensor_frame(), b.sensor_frame()));
}

// activate() again puts the plant's present time at the next read's time: the time between
// deactivate() and activate() is not integrated, and the sequence carries on.
TEST(SimulatedBackend, ActivateAgainRebasesTheClock) {
  SimulatedPlant plant(default_plant_params());
  plant.activate();
  BackendFrame frame;
  plant.read(kStart_ns, frame);
  plant.read(kStart_ns + 3 * kPeriod_ns, frame);
  ASSERT_EQ(plant.period_count(), 3u);
  plant.deactivate();

  const std::int64_t restart_ns = kStart_ns + 1'000'000'000;
  plant.activate();
  EXPECT_EQ(plant.read(restart_ns, frame), ReadStatus::kFresh);
  EXPECT_EQ(plant.period_count(), 3u);
  EXPECT_EQ(frame.receipt_ns, restart_ns);
  EXPECT_EQ(frame.device_sequence, 3u);
  EXPECT_EQ(plant.read(restart_ns + 2 * kPeriod_ns, frame), ReadStatus::kFresh);
  EXPECT_EQ(plant.period_count(), 5u);
  EXPECT_EQ(frame.receipt_ns, restart_ns + 2 * kPeriod_ns);
}

// deactivate() leaves the valve at null: a plant deactivated with the valve open moves as one
// commanded to null.
TEST(SimulatedBackend, DeactivateNullsTheValve) {
  const PlantParams params = default_plant_params();
  SimulatedPlant plant(params, 0.05);
  SimulatedPlant twin(params, 0.05);
  plant.write(0.5 * params.valve.spool_range_m, 0);
  plant.deactivate();
  twin.apply_valve_command(0.0);
  for (int i = 0; i < 20; ++i) {
    plant.advance();
    twin.advance();
  }
  EXPECT_TRUE(same_sensors(plant.sensor_frame(), twin.sensor_frame()));
}

}  // namespace
}  // namespace isa::plant
