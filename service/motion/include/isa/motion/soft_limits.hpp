// Soft stroke limits (the `soft_limits` block of an actuator in isa-service.yaml): setpoints
// and motion targets outside them are rejected, every demand is clamped to them. Positions
// from the retracted end stop. clamp() is RT-safe.
#pragma once

#include <algorithm>

#include "isa/config/field_visitor.hpp"

namespace isa::motion {

struct SoftLimits {
  double min_position_m = 0.005;
  double max_position_m = 0.095;

  double clamp(double position_m) const {
    return std::clamp(position_m, min_position_m, max_position_m);
  }
  // Each limit against [0, 10] m; that min is below max and max inside the stroke are the
  // configuration file's cross-field checks.
  void describe(config::FieldVisitor& visitor);
};

}  // namespace isa::motion
