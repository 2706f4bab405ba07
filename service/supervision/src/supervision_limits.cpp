#include "isa/supervision/supervision_limits.hpp"

namespace isa::supervision {

void SupervisionLimits::describe(config::FieldVisitor& v) {
  v.number("setpoint_timeout_s", setpoint_timeout_s, {1e-3, 10.0});
  v.number("following_error_limit_m", following_error_limit_m, {1e-5, 1.0});
  v.number("following_error_time_s", following_error_time_s, {0.0, 10.0});
  v.number("min_supply_pressure_Pa", min_supply_pressure_Pa, {0.0, 1e8});
  v.number("supply_pressure_loss_time_s", supply_pressure_loss_time_s, {0.0, 10.0});
  v.number("stop_deceleration_m_s2", stop_deceleration_m_s2, {1e-3, 1e4});
  v.number("quick_stop_deceleration_m_s2", quick_stop_deceleration_m_s2, {1e-3, 1e4});
  v.number("retract_spool_fraction", retract_spool_fraction, {0.0, 1.0});
  v.number("sensor_implausible_time_s", sensor_implausible_time_s, {0.0, 10.0});
  v.number("sensor_stuck_time_s", sensor_stuck_time_s, {0.0, 10.0});
  v.number("sensor_stuck_excitation_fraction", sensor_stuck_excitation_fraction, {1e-3, 2.0});
  v.number("position_stale_time_s", position_stale_time_s, {0.0, 10.0});
  v.number("hard_stroke_margin_m", hard_stroke_margin_m, {0.0, 0.1});
}

}  // namespace isa::supervision
