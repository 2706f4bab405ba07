// The isa-service configuration file (see service/service_config/isa-service.yaml): the DDS
// domain, the real-time options and the actuators this service hosts, each with its backend,
// plant parameter file, initial tuning, soft stroke limits, supervision limits and safe
// state. Each block's type lives with the code that uses it (motion::SoftLimits,
// supervision::SupervisionLimits and SafeState, rt::LatePolicy) and describes its own fields;
// this file adds the words the file spells enumerations with and the cross-field rules.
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
#include "isa/motion/soft_limits.hpp"
#include "isa/plant/parameters.hpp"
#include "isa/rt/periodic_loop.hpp"
#include "isa/supervision/link_check.hpp"
#include "isa/supervision/safe_action.hpp"
#include "isa/supervision/supervision_limits.hpp"

namespace isa::service {

// Stable numbers: the IDL's BackendKind.
enum class BackendKind : int {
  kSimulated = 0,  // "simulated": the plant model of plant/
  kHardware = 1,   // "hardware": the link to a real ISA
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
  // Late wake-ups: "catch_up" runs the missed cycles back to back (plant time stays exact),
  // "skip" makes one longer step (the controller sees the real period).
  rt::LatePolicy late_policy = rt::LatePolicy::kCatchUp;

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

  void describe(config::FieldVisitor& visitor);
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
  motion::SoftLimits soft_limits;
  supervision::SupervisionLimits supervision;
  supervision::SafeState safe_state = supervision::SafeState::kHold;
  supervision::LinkCheck::Params backend_link;  // the loop's check of the backend's frames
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
