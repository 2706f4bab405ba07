// The monitor beside the real loop, as the service runs it: the simulated plant with
// plant/config/isa-plant.yaml (its Table 4 sensors, with their seeded noise and as shipped,
// without), the state estimator, the demand shaper and the SMC. Holding still for 60 s and
// stepping raises no fault at all; faults injected into the frame (or the estimate) each trip
// exactly their bit, in their configured time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <numbers>
#include <string>

#include "isa/control/demand_shaper.hpp"
#include "isa/control/nominal_model.hpp"
#include "isa/control/sliding_mode_controller.hpp"
#include "isa/control/state_estimator.hpp"
#include "isa/plant/parameter_file.hpp"
#include "isa/plant/simulated_plant.hpp"
#include "isa/supervision/fault_monitor.hpp"

namespace isa::supervision {
namespace {

using service::bit;
using service::Fault;
using service::FaultSet;

plant::PlantParams shipped_plant(bool noise) {
  plant::PlantParams p = plant::load_plant_params(ISA_SOURCE_DIR "/plant/config/isa-plant.yaml");
  p.sensors.noise_enabled = noise;
  return p;
}

// What a fault injection may edit in a cycle, given the time since it started (< 0: not yet).
struct Injection {
  std::function<void(plant::SensorFrame&, double)> frame;
  std::function<void(control::StateEstimate&, double)> estimate;
  double start_s = 1e9;
};

class SupervisedLoop {
 public:
  SupervisedLoop(const plant::PlantParams& params, double start_m,
                 const control::SmcTuning& tuning = {})
      : plant_(params, start_m),
        model_(plant::default_plant_params()),
        estimator_(model_, control::StateEstimator::Params{}),
        smc_(model_, tuning),
        shaper_(model_, control::DemandShaper::Params{},
                control::DemandSource::kConstrainedTrajectory),
        monitor_(SupervisionLimits{}, params, plant_.control_period_s()) {
    shaper_.reset(plant_.sensor_frame().piston_position_m);
  }

  // One cycle towards `target_m`; returns the faults present.
  FaultSet step(double target_m, const Injection& injection = {}) {
    const double dt = plant_.control_period_s();
    const double since_s = plant_.time_s() - injection.start_s;
    plant::SensorFrame frame = plant_.sensor_frame();
    if (since_s >= 0.0 && injection.frame) injection.frame(frame, since_s);
    control::StateEstimate estimate = estimator_.step(frame, dt);
    if (since_s >= 0.0 && injection.estimate) injection.estimate(estimate, since_s);
    const control::Demand& demand = shaper_.step(target_m, frame, dt);
    const double command = smc_.step(frame, estimate, demand, dt).spool_demand_m;
    const FaultSet faults = monitor_.step(frame, estimate, demand, command, true, dt);
    plant_.apply_valve_command(command);
    plant_.advance();
    return faults;
  }

  double time_s() const { return plant_.time_s(); }
  const FaultMonitor& monitor() const { return monitor_; }

 private:
  plant::SimulatedPlant plant_;
  control::NominalModel model_;
  control::StateEstimator estimator_;
  control::SlidingModeController smc_;
  control::DemandShaper shaper_;
  FaultMonitor monitor_;
};

// The oscillation check's largest window figures over a run, for the margins.
struct OscillationMargin {
  double saturated_fraction = 0.0;
  double hit_rate_Hz = 0.0;

  double hit_rate_while_saturated_Hz = 0.0;  // both parts of the trip condition at once

  void update(const FaultMonitor& monitor) {
    const OscillationCheck& c = monitor.oscillation();
    saturated_fraction = std::max(saturated_fraction, c.saturated_fraction());
    hit_rate_Hz = std::max(hit_rate_Hz, c.hit_rate_Hz());
    if (c.saturated_fraction() >= OscillationCheck::kMinSaturatedFraction)
      hit_rate_while_saturated_Hz = std::max(hit_rate_while_saturated_Hz, c.hit_rate_Hz());
  }
};

// Hold at 50 mm for 60 s, then steps of 10..50 mm every 0.5 s, then a 0.5 mm sweep 5-80 Hz
// (the demand through the shaper, the frequency rising linearly over 4 s) and a 2 mm 5 Hz
// sine: the faults seen (0: none).
FaultSet hold_step_sweep_sine(bool noise, std::string& reason, OscillationMargin& margin) {
  SupervisedLoop loop(shipped_plant(noise), 0.05);
  FaultSet seen = 0;
  auto run = [&](double target) {
    seen |= loop.step(target);
    margin.update(loop.monitor());
  };
  while (loop.time_s() < 60.0) run(0.05);
  for (const double target : {0.06, 0.03, 0.08, 0.07, 0.02, 0.05}) {
    const double until = loop.time_s() + 0.5;
    while (loop.time_s() < until) run(target);
  }
  constexpr double kSweep_s = 4.0, kF0 = 5.0, kF1 = 80.0;
  const double sweep_start = loop.time_s();
  while (loop.time_s() < sweep_start + kSweep_s) {
    const double t = loop.time_s() - sweep_start;
    const double phase = 2.0 * std::numbers::pi * (kF0 * t + 0.5 * (kF1 - kF0) / kSweep_s * t * t);
    run(0.05 + 0.0005 * std::sin(phase));
  }
  const double sine_start = loop.time_s();
  while (loop.time_s() < sine_start + 2.0) {
    run(0.05 + 0.002 * std::sin(2.0 * std::numbers::pi * 5.0 * (loop.time_s() - sine_start)));
  }
  reason = std::string(loop.monitor().first_fault_reason());
  return seen;
}

FaultSet hold_and_step(bool noise, std::string& reason) {
  OscillationMargin margin;
  const FaultSet seen = hold_step_sweep_sine(noise, reason, margin);
  std::cout << "  oscillation check: largest saturated fraction " << margin.saturated_fraction
            << " (trips at " << OscillationCheck::kMinSaturatedFraction
            << "), largest end hit rate " << margin.hit_rate_Hz << " /s, while saturated "
            << margin.hit_rate_while_saturated_Hz << " /s (trips at "
            << OscillationCheck::kMinHitRate_Hz << ")\n";
  return seen;
}

TEST(SupervisedLoop, Holding60sSteppingSweepingAndSineWithTable4NoiseRaisesNoFault) {
  std::string reason;
  EXPECT_EQ(hold_and_step(true, reason), 0u) << reason;
}

TEST(SupervisedLoop, Holding60sSteppingSweepingAndSineWithoutNoiseAsShippedRaisesNoFault) {
  std::string reason;
  EXPECT_EQ(hold_and_step(false, reason), 0u) << reason;
}

// Issue 10 item 21: lambda 2 pi 150 rad/s chatters; the sustained-oscillation fault trips
// (and nothing else first) within 0.3 s of holding still.
TEST(SupervisedLoop, ChatteringAtLambda2Pi150TripsTheOscillationFault) {
  control::SmcTuning chattering;
  chattering.lambda_rad_s = 2.0 * std::numbers::pi * 150.0;
  SupervisedLoop loop(shipped_plant(false), 0.05, chattering);
  FaultSet faults = 0;
  while (faults == 0 && loop.time_s() < 2.0) {
    faults = loop.step(0.05);
  }
  EXPECT_EQ(faults, bit(Fault::kSustainedOscillation)) << loop.monitor().first_fault_reason();
  EXPECT_LT(loop.time_s(), 0.3);
  std::cout << "  tripped after " << loop.time_s() * 1e3
            << " ms: " << loop.monitor().first_fault_reason() << "\n";
}

// From 0.2 s at `start_m`, a 2 mm 5 Hz sine (the valve busy) or a hold; the injection starts
// at 0.3 s. Returns the time from the injection to the first fault and checks the fault set.
double time_to_fault(const Injection& injection, FaultSet expected, bool sine = true,
                     double start_m = 0.05) {
  SupervisedLoop loop(shipped_plant(true), start_m);
  Injection timed = injection;
  timed.start_s = 0.3;
  while (loop.time_s() < 0.5) {
    const double t = loop.time_s();
    const double target =
        start_m +
        (sine && t > 0.2 ? 0.002 * std::sin(2.0 * std::numbers::pi * 5.0 * (t - 0.2)) : 0.0);
    const FaultSet faults = loop.step(target, timed);
    if (faults != 0) {
      EXPECT_EQ(faults, expected) << loop.monitor().first_fault_reason();
      EXPECT_GE(t, timed.start_s) << "before the injection: "
                                  << loop.monitor().first_fault_reason();
      std::cout << "  " << loop.monitor().first_fault_reason() << "\n";
      return t - timed.start_s;
    }
  }
  ADD_FAILURE() << "no fault";
  return -1.0;
}

constexpr double kCycle_s = 100e-6;

TEST(SupervisedLoop, NonFiniteReadingsTripTheirSensorAtOnce) {
  const auto nan = [](double plant::SensorFrame::*field) {
    return Injection{[field](plant::SensorFrame& f, double) { f.*field = NAN; }, {}};
  };
  EXPECT_NEAR(time_to_fault(nan(&plant::SensorFrame::spool_position_m), bit(Fault::kSpoolSensor)),
              0.0, kCycle_s);
  EXPECT_NEAR(time_to_fault(nan(&plant::SensorFrame::force_N), bit(Fault::kForceSensor)), 0.0,
              kCycle_s);
  EXPECT_NEAR(
      time_to_fault(nan(&plant::SensorFrame::piston_position_m), bit(Fault::kPositionSensor)), 0.0,
      kCycle_s);
  EXPECT_NEAR(time_to_fault(nan(&plant::SensorFrame::chamber_pressure_1_Pa),
                            bit(Fault::kPressureSensor) | bit(Fault::kControllerOutput)),
              0.0, kCycle_s);
}

// A frozen chamber pressure with the valve busy (the sine) trips after the stuck time; a
// frozen load cell is not judged (channel_check.hpp: m a is legitimately constant for long).
TEST(SupervisedLoop, StuckChamberPressureTripsAfterTheStuckTime) {
  double frozen = NAN;
  Injection stuck{[&](plant::SensorFrame& f, double) {
                    if (std::isnan(frozen)) frozen = f.chamber_pressure_1_Pa;
                    f.chamber_pressure_1_Pa = frozen;
                  },
                  {}};
  const double t = time_to_fault(stuck, bit(Fault::kPressureSensor));
  // sensor_stuck_time_s, counted from when the command had swung by 10% of the spool range
  // (60 um): on the 5 Hz, 2 mm sine that takes ~40 ms after the freeze.
  EXPECT_GE(t, 0.05 - kCycle_s);
  EXPECT_LE(t, 0.10);
}

TEST(SupervisedLoop, SupplyDropTripsAfterItsTime) {
  Injection drop{[](plant::SensorFrame& f, double) {
                   f.supply_pressure_Pa = 20e5;
                   f.saturated &= ~plant::kSaturatedSupplyPressure;
                 },
                 {}};
  EXPECT_NEAR(time_to_fault(drop, bit(Fault::kSupplyPressureLoss)), 0.02 - kCycle_s, kCycle_s);
}

TEST(SupervisedLoop, StaleEncoderTripsAfterItsTime) {
  plant::SensorFrame held{};
  bool have = false;
  Injection stale{[&](plant::SensorFrame& f, double) {
                    if (!have) held = f, have = true;
                    f.piston_position_m = held.piston_position_m;
                    f.position_sample_count = held.position_sample_count;
                  },
                  {}};
  // 5 ms (position_stale_time_s) after the last sample, which came at most 1 ms before.
  const double t = time_to_fault(stale, bit(Fault::kPositionSensor));
  EXPECT_GE(t, 0.004 - kCycle_s);
  EXPECT_LE(t, 0.005 + kCycle_s);
}

TEST(SupervisedLoop, PositionRunawayTripsTheHardStrokeLimit) {
  // The estimate runs away at 0.5 m/s from 95 mm: beyond 100 mm + 2 mm after 14 ms, before
  // the following error (5 mm for 50 ms) could trip.
  Injection runaway{
      {}, [](control::StateEstimate& e, double since_s) { e.position_m += 0.5 * since_s; }};
  EXPECT_NEAR(time_to_fault(runaway, bit(Fault::kHardStrokeLimit), false, 0.095), 0.014,
              2 * kCycle_s);
}

}  // namespace
}  // namespace isa::supervision
