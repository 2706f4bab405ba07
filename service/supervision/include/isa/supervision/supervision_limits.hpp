// The fault monitor's and the safe state's limits (the `supervision` block of an actuator in
// isa-service.yaml; the keys are the field names), described once for the strict loader.
// Plain values: the RT side reads them, configuration time fills them.
#pragma once

#include "isa/config/field_visitor.hpp"

namespace isa::supervision {

struct SupervisionLimits {
  double setpoint_timeout_s = 0.05;            // ACTIVE with no setpoint for this long: stop
  double following_error_limit_m = 0.005;      // |demand - position| beyond this ...
  double following_error_time_s = 0.05;        // ... for this long: following_error fault
  double min_supply_pressure_Pa = 50e5;        // supply below this ...
  double supply_pressure_loss_time_s = 0.02;   // ... for this long: supply_pressure_loss
  double stop_deceleration_m_s2 = 2.0;         // HOLD command and setpoint timeout
  double quick_stop_deceleration_m_s2 = 20.0;  // QUICK_STOP command
  double retract_spool_fraction = 0.05;        // retract safe state: spool opening / range
  // Sensor checks (isa/supervision/fault_monitor.hpp says how each behaves):
  double sensor_implausible_time_s = 0.01;  // a reading beyond its sensor's range this long
                                            // (0: at once): that channel's sensor fault
  double sensor_stuck_time_s = 0.05;        // a reading bit-identical this long while the
                                            // valve is driven (0: off): sensor fault
  // "Driven": the spool command has moved by this fraction of the spool range since the
  // reading last changed, with the supply pressure up. 0.1 (60 um) takes the command at least
  // 10 um past the lands' 20 um leakage breakpoint on one side.
  double sensor_stuck_excitation_fraction = 0.1;
  double position_stale_time_s = 0.005;  // no new encoder sample this long (0: off); at least
                                         // two encoder periods
  double hard_stroke_margin_m = 0.002;   // estimate this far outside [0, stroke]: fault

  void describe(config::FieldVisitor& visitor);
};

}  // namespace isa::supervision
