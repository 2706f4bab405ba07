// FaultMonitor on synthetic frames: each check trips after its configured time (within one
// cycle) and not before, sets exactly its bit, clears when the cause goes; saturation is not a
// fault; the first fault's reason; step() allocates nothing.
#include "isa/supervision/fault_monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>

#include "allocation_counter.hpp"
#include "isa/config/field_visitor.hpp"

namespace isa::supervision {
namespace {

using service::bit;
using service::Fault;
using service::FaultSet;

constexpr double kDt = 100e-6;
constexpr double kPosition_m = 0.05;

// The sample limits of service/service_config/isa-service.yaml (the struct's defaults).
SupervisionLimits limits() {
  return SupervisionLimits{};
}

// A healthy actuator holding still: every analogue channel dithers by a quantum (seeded), the
// encoder gives a new sample every 10th cycle, the supply reads its 200 bar full scale.
class Scene {
 public:
  plant::SensorFrame frame;
  control::StateEstimate estimate;
  control::Demand demand;
  double spool_command_m = 0.0;
  bool loop_closed = true;
  // Edits this cycle's frame/estimate/demand/command (a fault injection), given the cycle
  // (1-based); each cycle starts from the healthy values.
  std::function<void(Scene&, int)> edit;

  FaultSet step(FaultMonitor& monitor) {
    ++cycle_;
    estimate = {kPosition_m, 0.0, 0.0};
    demand = {kPosition_m, 0.0, 0.0, 0.0};
    spool_command_m = 0.0;
    const auto dither = [&] { return static_cast<double>(static_cast<int>(rng_() % 3) - 1); };
    frame.time_s = cycle_ * kDt;
    if (cycle_ % 10 == 0) ++frame.position_sample_count;
    frame.piston_position_m = kPosition_m;
    frame.spool_position_m = dither() * 0.29e-6;
    frame.force_N = 100.0 + dither() * 3.0;
    frame.supply_pressure_Pa = 200e5;
    frame.return_pressure_Pa = 1e5 + dither() * 4.9e3;
    frame.chamber_pressure_1_Pa = 100e5 + dither() * 4.9e3;
    frame.chamber_pressure_2_Pa = 140e5 + dither() * 4.9e3;
    frame.saturated = plant::kSaturatedSupplyPressure;
    if (edit) edit(*this, cycle_);
    return monitor.step(frame, estimate, demand, spool_command_m, loop_closed, kDt);
  }

  // Cycles (1-based) until the monitor reports anything, at most `limit`; 0 if it never does.
  int cycles_until_fault(FaultMonitor& monitor, int limit, FaultSet* faults = nullptr) {
    for (int i = 1; i <= limit; ++i) {
      const FaultSet f = step(monitor);
      if (f != 0) {
        if (faults != nullptr) *faults = f;
        return i;
      }
    }
    return 0;
  }

 private:
  int cycle_ = 0;
  std::mt19937 rng_{42};
};

FaultMonitor monitor(const SupervisionLimits& l = limits()) {
  return FaultMonitor(l, plant::default_plant_params(), kDt);
}

TEST(FaultMonitor, HealthyActuatorHasNoFaultFor10s) {
  FaultMonitor m = monitor();
  Scene scene;
  scene.edit = [](Scene& s, int i) { s.spool_command_m = 50e-6 * std::sin(i * 1e-3); };
  EXPECT_EQ(scene.cycles_until_fault(m, 100000), 0);
  EXPECT_EQ(m.first_fault(), 0u);
  EXPECT_EQ(m.first_fault_reason(), "");
}

// A check whose cause starts at cycle 1: trips on cycle `expected` with exactly `fault`, and
// clears within `cycles_to_clear` once the cause goes.
void expect_trips_at(Scene& scene, const SupervisionLimits& l, int expected, Fault fault,
                     int cycles_to_clear = 1) {
  FaultMonitor m = monitor(l);
  FaultSet faults = 0;
  EXPECT_EQ(scene.cycles_until_fault(m, 2 * expected + 100, &faults), expected);
  EXPECT_EQ(faults, bit(fault)) << "faults " << faults;
  EXPECT_EQ(m.first_fault(), bit(fault));
  scene.edit = nullptr;
  int cycles = 1;
  while (scene.step(m) != 0 && cycles <= cycles_to_clear) ++cycles;
  EXPECT_LE(cycles, cycles_to_clear) << "not cleared once the cause went";
  EXPECT_EQ(m.first_fault(), bit(fault));  // the record of the first fault stays
}

TEST(FaultMonitor, FollowingErrorAfterItsTimeOnlyWithTheLoopClosed) {
  const auto error = [](Scene& s, int) { s.demand.position_m = kPosition_m + 0.006; };
  Scene scene;
  scene.edit = error;
  expect_trips_at(scene, limits(), 500, Fault::kFollowingError);  // 0.05 s

  FaultMonitor m = monitor();
  Scene open;
  open.edit = error;
  open.loop_closed = false;
  EXPECT_EQ(open.cycles_until_fault(m, 2000), 0);
}

TEST(FaultMonitor, FollowingErrorClearsWhenTheErrorGoesAndRestartsItsTime) {
  FaultMonitor m = monitor();
  Scene scene;
  scene.edit = [](Scene& s, int i) {
    s.demand.position_m = kPosition_m + (i <= 600 || i > 700 ? 0.006 : 0.001);
  };
  ASSERT_EQ(scene.cycles_until_fault(m, 1000), 500);
  for (int i = 501; i <= 600; ++i) ASSERT_EQ(scene.step(m), bit(Fault::kFollowingError));
  // Back within the limit: cleared at once; beyond it again: 0.05 s more before it trips.
  EXPECT_EQ(scene.step(m), 0u);
  EXPECT_EQ(scene.cycles_until_fault(m, 1000), 99 + 500);
  EXPECT_EQ(m.first_fault_reason(), "following error 6 mm > 5 mm for 50 ms");
}

TEST(FaultMonitor, SupplyPressureLossAfterItsTime) {
  Scene scene;
  scene.edit = [](Scene& s, int) {
    s.frame.supply_pressure_Pa = 20e5;
    s.frame.saturated &= ~plant::kSaturatedSupplyPressure;
  };
  expect_trips_at(scene, limits(), 200, Fault::kSupplyPressureLoss);  // 0.02 s
}

TEST(FaultMonitor, SupplyAtItsFullScaleIsSaturatedNotAFault) {
  // The healthy scene's supply reads exactly 200 bar, flagged saturated, for 10 s with the
  // valve moving (above): no fault. Here the same reading for 10 s with a still valve.
  FaultMonitor m = monitor();
  Scene scene;
  EXPECT_EQ(scene.cycles_until_fault(m, 100000), 0);
}

TEST(FaultMonitor, NonFiniteReadingSetsItsChannelsBitAtOnce) {
  struct Case {
    double plant::SensorFrame::*field;
    Fault fault;
    Channel channel;
  };
  for (const Case& c :
       {Case{&plant::SensorFrame::piston_position_m, Fault::kPositionSensor, Channel::kPosition},
        Case{&plant::SensorFrame::spool_position_m, Fault::kSpoolSensor, Channel::kSpool},
        Case{&plant::SensorFrame::force_N, Fault::kForceSensor, Channel::kForce},
        Case{&plant::SensorFrame::supply_pressure_Pa, Fault::kPressureSensor,
             Channel::kSupplyPressure},
        Case{&plant::SensorFrame::return_pressure_Pa, Fault::kPressureSensor,
             Channel::kReturnPressure},
        Case{&plant::SensorFrame::chamber_pressure_1_Pa, Fault::kPressureSensor,
             Channel::kChamberPressure1},
        Case{&plant::SensorFrame::chamber_pressure_2_Pa, Fault::kPressureSensor,
             Channel::kChamberPressure2}}) {
    SCOPED_TRACE(std::string(channel_name(c.channel)));
    Scene scene;
    scene.edit = [&](Scene& s, int i) {
      if (i >= 100 && i < 110) s.frame.*c.field = NAN;
    };
    FaultMonitor m = monitor();
    FaultSet faults = 0;
    EXPECT_EQ(scene.cycles_until_fault(m, 1000, &faults), 100);
    EXPECT_EQ(faults, bit(c.fault));
    EXPECT_EQ(m.channel_problem(c.channel), ChannelProblem::kNonFinite);
    EXPECT_EQ(m.first_fault_reason(),
              std::string(channel_name(c.channel)) + " sensor reading not finite");
    for (int i = 101; i < 110; ++i) scene.step(m);
    EXPECT_EQ(scene.step(m), 0u);  // finite again: cleared
  }
}

TEST(FaultMonitor, ImplausibleReadingAfterItsTime) {
  const auto beyond = [](Scene& s, int) { s.frame.force_N = 9000.0; };  // the cell ends at 7260 N
  Scene scene;
  scene.edit = beyond;
  expect_trips_at(scene, limits(), 100, Fault::kForceSensor);  // 0.01 s
  FaultMonitor m = monitor();
  Scene again;
  again.edit = beyond;
  again.cycles_until_fault(m, 100);
  EXPECT_EQ(m.first_fault_reason(),
            "force sensor reading 9000 N outside [-5001, 7261] N for 10 ms");
}

TEST(FaultMonitor, IdealSensorsMayReadBeyondTheRangeUpToTheRelief) {
  // Ideal (simulated) sensors do not clip: a chamber at the 220 bar relief is plausible, one
  // at 260 bar (beyond a quarter of the 200 bar span more) is not.
  plant::PlantParams ideal = plant::default_plant_params();
  ideal.sensors.ideal = true;
  const auto at = [&](double pressure_Pa) {
    FaultMonitor m(limits(), ideal, kDt);
    Scene scene;
    scene.edit = [&](Scene& s, int) { s.frame.chamber_pressure_1_Pa = pressure_Pa; };
    return scene.cycles_until_fault(m, 1000);
  };
  EXPECT_EQ(at(225e5), 0);
  EXPECT_EQ(at(260e5), 100);
}

TEST(FaultMonitor, StuckReadingWhileTheValveMovesAfterItsTime) {
  Scene scene;
  scene.edit = [](Scene& s, int i) {
    s.spool_command_m = i % 2 == 0 ? 100e-6 : -100e-6;
    s.frame.chamber_pressure_1_Pa = 123.4e5;
  };
  expect_trips_at(scene, limits(), 501, Fault::kPressureSensor);  // 0.05 s after the first
}

TEST(FaultMonitor, EncoderStaleAfterItsTime) {
  SupervisionLimits l = limits();
  const auto no_new_sample = [](Scene& s, int i) {
    if (i >= 10) s.frame.position_sample_count = 1;  // the sample of cycle 10, then none
  };
  Scene scene;
  scene.edit = no_new_sample;
  // The sample arrives at cycle 10; 0.005 s (50 cycles) without another: cycle 60. Cleared by
  // the next sample, at most 10 cycles on.
  expect_trips_at(scene, l, 60, Fault::kPositionSensor, 10);
  l.position_stale_time_s = 0.0;  // off
  FaultMonitor m = monitor(l);
  Scene off;
  off.edit = no_new_sample;
  EXPECT_EQ(off.cycles_until_fault(m, 1000), 0);
}

TEST(FaultMonitor, EstimatorControllerAndStrokeFaultsAtOnce) {
  Scene diverged;
  diverged.edit = [](Scene& s, int i) {
    if (i == 7) s.estimate.velocity_m_s = NAN;
  };
  expect_trips_at(diverged, limits(), 7, Fault::kEstimatorDiverged);
  Scene controller;
  controller.edit = [](Scene& s, int i) { s.spool_command_m = i == 3 ? INFINITY : 0.0; };
  expect_trips_at(controller, limits(), 3, Fault::kControllerOutput);
  Scene stroke;
  stroke.edit = [](Scene& s, int i) {
    s.estimate.position_m = s.demand.position_m = i < 5 ? 0.1019 : 0.1021;  // margin 2 mm
  };
  expect_trips_at(stroke, limits(), 5, Fault::kHardStrokeLimit);
}

TEST(FaultMonitor, ResetForgetsTheFirstFaultAndTheTimers) {
  FaultMonitor m = monitor();
  Scene scene;
  scene.edit = [](Scene& s, int) { s.demand.position_m = kPosition_m + 0.006; };
  ASSERT_EQ(scene.cycles_until_fault(m, 1000), 500);
  m.reset();
  EXPECT_EQ(m.first_fault(), 0u);
  EXPECT_EQ(m.present(), 0u);
  EXPECT_EQ(scene.cycles_until_fault(m, 1000), 500);  // the full time again
}

TEST(FaultMonitor, BadLimitsAreRejectedNamingTheField) {
  SupervisionLimits l = limits();
  l.sensor_stuck_time_s = -1.0;
  try {
    monitor(l);
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sensor_stuck_time_s = -1 is outside"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(FaultMonitor(limits(), plant::default_plant_params(), 0.0), config::ConfigError);
}

TEST(FaultMonitor, StepAllocatesNothing) {
  FaultMonitor m = monitor();
  Scene scene;
  // Every kind of fault comes and goes (reasons are formatted on the way).
  scene.edit = [](Scene& s, int i) {
    s.spool_command_m = i % 2 == 0 ? 100e-6 : -100e-6;
    if (i % 3000 < 1000) s.demand.position_m = kPosition_m + 0.01;
    if (i % 5000 < 300) s.frame.supply_pressure_Pa = 0.0;
    if (i % 7000 == 0) s.frame.force_N = NAN;
    if (i % 4000 < 700) s.frame.chamber_pressure_2_Pa = 50e5;
  };
  const control::testing::AllocationCounter counter;
  for (int i = 0; i < 20000; ++i) {
    scene.step(m);
    if (i % 2500 == 0) m.reset();
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_NE(m.first_fault(), 0u);
}

}  // namespace
}  // namespace isa::supervision
