#include "isa/motion/soft_limits.hpp"

namespace isa::motion {

void SoftLimits::describe(config::FieldVisitor& v) {
  v.number("min_position_m", min_position_m, {0.0, 10.0});
  v.number("max_position_m", max_position_m, {0.0, 10.0});
}

}  // namespace isa::motion
