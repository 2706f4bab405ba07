// A position demand and its derivatives, as the demand shapers produce them and the
// controllers consume them. SI units.
#pragma once

namespace isa::control {

struct Demand {
  double position_m = 0.0;
  double velocity_m_s = 0.0;
  double acceleration_m_s2 = 0.0;
  double jerk_m_s3 = 0.0;
};

}  // namespace isa::control
