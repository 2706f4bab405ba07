#include "continuity.hpp"

#include <algorithm>
#include <cmath>

namespace isa::motion::testing {

plant::SensorFrame nominal_frame() {
  plant::SensorFrame frame;
  frame.supply_pressure_Pa = 200e5;
  frame.return_pressure_Pa = 1e5;
  return frame;
}

void ContinuityCheck::add(const control::Demand& d, double h) {
  if (started_) {
    const control::Demand& p = previous_;
    const double x = p.position_m + p.velocity_m_s * h + p.acceleration_m_s2 * h * h / 2 +
                     p.jerk_m_s3 * h * h * h / 6;
    const double v = p.velocity_m_s + p.acceleration_m_s2 * h + p.jerk_m_s3 * h * h / 2;
    const double a = p.acceleration_m_s2 + p.jerk_m_s3 * h;
    position_ = std::max(position_, std::abs(d.position_m - x));
    velocity_ = std::max(velocity_, std::abs(d.velocity_m_s - v));
    acceleration_ = std::max(acceleration_, std::abs(d.acceleration_m_s2 - a));
    const double allowed =
        std::max(std::abs(p.velocity_m_s), std::abs(d.velocity_m_s)) * h +
        std::max(std::abs(p.acceleration_m_s2), std::abs(d.acceleration_m_s2)) * h * h / 2;
    jump_ = std::max(jump_, std::abs(d.position_m - p.position_m) - allowed);
  }
  previous_ = d;
  started_ = true;
}

}  // namespace isa::motion::testing
