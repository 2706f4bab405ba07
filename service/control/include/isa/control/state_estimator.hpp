// Piston position, velocity and acceleration estimated from the sensor frame alone.
// (Design and its treatment of the nominal-mass error: see the implementation's header
// comment below.) RT-safe: step() allocates nothing.
#pragma once

#include "isa/control/nominal_model.hpp"
#include "isa/plant/sensor_frame.hpp"

namespace isa::control {

struct StateEstimate {
  double position_m = 0.0;
  double velocity_m_s = 0.0;
  double acceleration_m_s2 = 0.0;
};

}  // namespace isa::control
