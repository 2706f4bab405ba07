// Test helpers: the nominal sensor frame the generator's limits come from, and a continuity
// check of a demand sequence.
#pragma once

#include <cstdint>

#include "isa/control/demand.hpp"
#include "isa/plant/sensor_frame.hpp"

namespace isa::motion::testing {

inline constexpr std::int64_t kPeriodNs = 100'000;  // 10 kHz
inline constexpr double kPeriodS = 1e-4;

// 200 bar supply, 1 bar return.
plant::SensorFrame nominal_frame();

// Each period the demand should move on as its derivatives said the period before (a Taylor
// step); the largest residuals show a jump in position, velocity or acceleration. Where the
// velocity may step (a raw source, a sweep's frequency change), jump_m() shows a position
// jump alone: the travel beyond what the velocities either side allow.
class ContinuityCheck {
 public:
  void add(const control::Demand& demand, double dt_s = kPeriodS);
  double position_m() const { return position_; }
  double velocity_m_s() const { return velocity_; }
  double acceleration_m_s2() const { return acceleration_; }
  double jump_m() const { return jump_; }

 private:
  bool started_ = false;
  control::Demand previous_;
  double position_ = 0.0, velocity_ = 0.0, acceleration_ = 0.0, jump_ = 0.0;
};

}  // namespace isa::motion::testing
