// Demand selection: bumpless switching between the raw setpoint, the linear filter and the
// constrained trajectory, validation, no allocation.
#include "isa/control/demand_shaper.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "allocation_counter.hpp"

namespace isa::control {
namespace {

constexpr double kTick = 1e-4;

plant::SensorFrame nominal_frame() {
  plant::SensorFrame frame;
  frame.supply_pressure_Pa = 200e5;
  frame.return_pressure_Pa = 1e5;
  return frame;
}

TEST(DemandShaper, SwitchingWhileHoldingIsBumpless) {
  const NominalModel model(plant::default_plant_params());
  DemandShaper shaper(model, {}, DemandSource::kRaw);
  shaper.reset(0.048);
  const plant::SensorFrame frame = nominal_frame();
  const DemandSource order[] = {DemandSource::kLinearFilter, DemandSource::kConstrainedTrajectory,
                                DemandSource::kRaw,          DemandSource::kConstrainedTrajectory,
                                DemandSource::kLinearFilter, DemandSource::kRaw};
  double worst = 0.0;
  for (int k = 0; k < 1200; ++k) {
    if (k % 200 == 100) shaper.select(order[(k / 200) % 6]);
    const Demand& d = shaper.step(0.048, frame, kTick);
    worst = std::max({worst, std::abs(d.position_m - 0.048), std::abs(d.velocity_m_s),
                      std::abs(d.acceleration_m_s2), std::abs(d.jerk_m_s3)});
  }
  EXPECT_EQ(shaper.source(), DemandSource::kRaw);
  EXPECT_LT(worst, 1e-9);
}

TEST(DemandShaper, SwitchingMidMotionContinuesFromTheDemand) {
  // A 60 mm setpoint step through the 10 Hz filter; mid-way the trajectory generator takes
  // over, then the filter again. Each period the demand should move on as its derivatives
  // say (Taylor residual); at a switch the residual stays within twice the largest of the
  // ordinary periods: no jump in position, velocity or acceleration.
  const NominalModel model(plant::default_plant_params());
  DemandShaper shaper(model, {}, DemandSource::kLinearFilter);
  shaper.reset(0.02);
  const plant::SensorFrame frame = nominal_frame();
  const double h = kTick;
  Demand previous = shaper.output();
  double at_switch[3] = {0, 0, 0}, ordinary[3] = {0, 0, 0};
  for (int k = 0; k < 3000; ++k) {
    if (k == 300) shaper.select(DemandSource::kConstrainedTrajectory);
    if (k == 1000) shaper.select(DemandSource::kLinearFilter);
    const Demand& d = shaper.step(0.08, frame, h);
    const Demand& p = previous;
    const double residual[3] = {
        std::abs(d.position_m - (p.position_m + p.velocity_m_s * h +
                                 p.acceleration_m_s2 * h * h / 2 + p.jerk_m_s3 * h * h * h / 6)),
        std::abs(d.velocity_m_s -
                 (p.velocity_m_s + p.acceleration_m_s2 * h + p.jerk_m_s3 * h * h / 2)),
        std::abs(d.acceleration_m_s2 - (p.acceleration_m_s2 + p.jerk_m_s3 * h))};
    double* worst = (k == 300 || k == 1000) ? at_switch : ordinary;
    for (int i = 0; i < 3; ++i) worst[i] = std::max(worst[i], residual[i]);
    previous = d;
  }
  std::printf(
      "Taylor residual at the switches / ordinary max: position %.1e / %.1e m, velocity %.1e / "
      "%.1e "
      "m/s, acceleration %.1e / %.1e m/s^2\n",
      at_switch[0], ordinary[0], at_switch[1], ordinary[1], at_switch[2], ordinary[2]);
  for (int i = 0; i < 3; ++i) EXPECT_LE(at_switch[i], 2.0 * ordinary[i]) << "derivative " << i;
  EXPECT_NEAR(shaper.output().position_m, 0.08, 1e-4);
}

TEST(DemandShaper, ResetToAMovingDemandContinuesFromIt) {
  // Taking over a demand produced elsewhere (a motion command) mid-move: each shaper starts
  // at its position and derivatives, so the first period moves on as they say.
  const NominalModel model(plant::default_plant_params());
  const plant::SensorFrame frame = nominal_frame();
  const Demand moving{0.05, 0.2, 3.0, 100.0};
  for (const DemandSource source :
       {DemandSource::kLinearFilter, DemandSource::kConstrainedTrajectory}) {
    DemandShaper shaper(model, {}, source);
    shaper.reset(moving);
    EXPECT_EQ(shaper.output().velocity_m_s, moving.velocity_m_s);
    const Demand& d = shaper.step(0.07, frame, kTick);
    const double predicted = moving.position_m + moving.velocity_m_s * kTick +
                             moving.acceleration_m_s2 * kTick * kTick / 2;
    EXPECT_NEAR(d.position_m, predicted, 1e-9) << static_cast<int>(source);
    EXPECT_NEAR(d.velocity_m_s, moving.velocity_m_s + moving.acceleration_m_s2 * kTick, 1e-4)
        << static_cast<int>(source);
  }
}

TEST(DemandShaper, BadInputHoldsTheLastSetpoint) {
  const NominalModel model(plant::default_plant_params());
  DemandShaper shaper(model, {}, DemandSource::kRaw);
  shaper.reset(0.03);
  const plant::SensorFrame frame = nominal_frame();
  shaper.step(0.04, frame, kTick);
  EXPECT_DOUBLE_EQ(shaper.step(NAN, frame, kTick).position_m, 0.04);
  shaper.select(DemandSource::kConstrainedTrajectory);
  for (int k = 0; k < 2000; ++k) shaper.step(k % 2 ? INFINITY : 0.06, frame, kTick);
  EXPECT_NEAR(shaper.output().position_m, 0.06, 1e-9);
}

TEST(DemandShaper, RejectionNamesFieldValueAndRange) {
  DemandShaper::Params p;
  p.linear_filter.pole_frequency_hz = 0.0;
  try {
    p.validate();
    FAIL() << "accepted a zero pole frequency";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("pole_frequency_hz = 0 is outside the allowed range"),
              std::string::npos)
        << e.what();
  }
  p = {};
  p.trajectory.series_filter_pole_hz = -200.0;
  const NominalModel model(plant::default_plant_params());
  EXPECT_THROW(DemandShaper(model, p), config::ConfigError);
}

TEST(DemandShaper, StepAndSelectAllocateNothing) {
  const NominalModel model(plant::default_plant_params());
  DemandShaper shaper(model, {}, DemandSource::kRaw);
  shaper.reset(0.05);
  const plant::SensorFrame frame = nominal_frame();
  testing::AllocationCounter counter;
  double sink = 0.0;
  for (int k = 0; k < 6000; ++k) {
    if (k % 1000 == 0) shaper.select(static_cast<DemandSource>((k / 1000) % 3));
    sink += shaper.step(k < 3000 ? 0.07 : 0.03, frame, kTick).jerk_m_s3;
  }
  shaper.reset(0.04);
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace isa::control
