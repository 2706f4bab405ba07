// The isa-service configuration file (see service/service_config/isa-service.yaml): the DDS domain,
// the real-time options and the actuators this service hosts, each with its backend, plant
// parameter file, initial tuning, soft stroke limits, supervision limits and safe state.
//
// Loading is strict, like the plant parameter file: every field is required, numbers must be
// finite and inside their range, names must be one of the listed words, unknown keys (typos)
// and keys given twice are errors, and cross-field rules are checked (soft limits inside the
// stroke, the plant's control period equal to rt.period_s, unique ids and names, only
// backends that exist). Every problem is collected and reported together in one
// config::ConfigError, each naming the key, the value and what is allowed. Not real-time:
// configuration time only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "isa/config/field_visitor.hpp"
#include "isa/control/controller_selector.hpp"
#include "isa/control/demand_shaper.hpp"
#include "isa/control/linear_controller.hpp"
#include "isa/control/smc_tuning.hpp"
#include "isa/plant/parameters.hpp"

namespace isa::service {

// Stable numbers: the IDL's BackendKind.
enum class BackendKind : int {
  kSimulated = 0,  // "simulated": the plant model of plant/
  kHardware = 1,   // "hardware": the link to a real ISA
};

// What the valve does in FAULT.
enum class SafeState : int {
  kHold = 0,     // "hold": loop closed on the position at the fault; where the fault makes the
                 // loop unusable (a sensor, the estimator, the controller) it falls back to null
  kNull = 1,     // "valve_null": spool at null, the piston locked by the closed valve (not
                 // spelt "null": YAML reads a bare null as "no value")
  kRetract = 2,  // "retract": a small fixed spool opening that retracts the piston to its stop
};

// Late wake-ups of the RT loop: what the simulated plant's time does.
enum class LatePolicy : int {
  kCatchUp = 0,  // "catch_up": run the missed cycles back to back (plant time stays exact)
  kSkip = 1,     // "skip": one longer step (the controller sees the real period)
};

struct DdsOptions {
  int domain_id = 0;  // Cyclone maps domain d to UDP ports 7400 + 250 d: 0..232
  // Also publish the frozen interface isa::v1 beside isa::v2 (and answer v1 requests), for
  // clients not yet on v2.
  bool publish_v1 = true;

  void describe(config::FieldVisitor& visitor);
};

struct RtOptions {
  double period_s = 100e-6;              // loop period (10 kHz)
  int telemetry_decimation = 10;         // telemetry every Nth cycle (1 kHz)
  int priority = 80;                     // SCHED_FIFO priority; 0: do not ask for SCHED_FIFO
  int cpu = -1;                          // CPU to pin the RT thread to; -1: no pinning
  bool lock_memory = true;               // mlockall (warn and carry on where not permitted)
  int max_consecutive_late_cycles = 10;  // this many late wake-ups in a row: rt_overrun; 0: off
  // A loop stall (a wake-up at least 1 ms late: the loop did not run) longer than this is an
  // rt_overrun fault on a hardware backend, whose device does not wait for the loop; the
  // simulated plant waits, so there a stall is only counted. Keep it at or below the device's
  // own command watchdog (not in the reference material: 10 ms is ten of its 1 kHz frames).
  double max_stall_s = 0.01;
  LatePolicy late_policy = LatePolicy::kCatchUp;

  void describe(config::FieldVisitor& visitor);
};

// Soft stroke limits: setpoints and motion targets outside them are rejected, the demand is
// clamped to them. Positions from the retracted end stop.
struct SoftLimits {
  double min_position_m = 0.005;
  double max_position_m = 0.095;

  void describe(config::FieldVisitor& visitor);
};

struct Supervision {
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

struct InitialTuning {
  control::ControllerKind controller = control::ControllerKind::kSlidingMode;
  control::DemandSource demand_source = control::DemandSource::kConstrainedTrajectory;
  control::SmcTuning smc;
  control::LinearTuning linear;
  // Interim limit on the SMC's lambda (issue 10 item 21, until the model-based stability
  // envelope): a tuning request beyond it is refused unless it sets allow_beyond_lambda_max,
  // and Status.tuning_warning says so while such a lambda is in force. 2 pi 50 Hz: lambda
  // 2 pi 150 chatters on the shipped plant (the valve's 200 Hz and its delay).
  double lambda_max_rad_s = 2.0 * 3.14159265358979323846 * 50.0;
};

struct ActuatorConfig {
  std::uint32_t id = 1;  // the DDS key actuator_id: unique in the domain, 1..2^31-1
  std::string name;      // for people: 1..32 characters of [A-Za-z0-9_.-]
  BackendKind backend = BackendKind::kSimulated;
  // Resolved: relative paths are taken from the configuration file's folder; "default" is
  // plant::default_plant_param_path().
  std::string plant_parameter_file;
  plant::PlantParams plant;  // loaded (and validated) from plant_parameter_file
  InitialTuning tuning;
  SoftLimits soft_limits;
  Supervision supervision;
  SafeState safe_state = SafeState::kHold;
};

struct ServiceConfig {
  DdsOptions dds;
  RtOptions rt;
  std::vector<ActuatorConfig> actuators;  // at least one
};

// Loads, validates and returns the configuration; throws config::ConfigError listing every
// problem (a missing or unparsable file included).
ServiceConfig load_service_config(const std::string& path);

// The same from YAML text (tests; `origin` prefixes the messages, `base_dir` resolves
// relative plant parameter file paths).
ServiceConfig parse_service_config(const std::string& yaml, const std::string& origin,
                                   const std::string& base_dir);

}  // namespace isa::service
