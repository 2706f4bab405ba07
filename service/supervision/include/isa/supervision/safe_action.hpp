// What the valve does in FAULT: the configured SafeState (the actuator's `safe_state` key in
// isa-service.yaml), unless the faults make it impossible. RT-safe.
#pragma once

#include "isa/plant/parameters.hpp"
#include "isa/service/fault.hpp"
#include "isa/supervision/supervision_limits.hpp"

namespace isa::supervision {

// What the valve does in FAULT.
enum class SafeState : int {
  kHold = 0,     // "hold": loop closed on the position at the fault; where the fault makes the
                 // loop unusable (a sensor, the estimator, the controller) it falls back to null
  kNull = 1,     // "valve_null": spool at null, the piston locked by the closed valve (not
                 // spelt "null": YAML reads a bare null as "no value")
  kRetract = 2,  // "retract": a small fixed spool opening that retracts the piston to its stop
};

enum class SafeAction : int {
  kHoldPosition = 0,  // loop closed on the position latched at the fault
  kNullSpool = 1,     // spool command 0: the closed valve locks the piston (drifts under load)
  kRetract = 2,       // open loop: retract_spool_command_m() until the retracted stop
};

// Faults after which the position loop cannot be trusted to hold: a sensor it reads (the
// encoder; the spool; the load cell, which drives the estimator; the pressures, which the SMC
// inverts its gain with), the estimator, the controller, a position beyond the stroke (the
// position itself is suspect), lost backend frames (no sensors), RT overruns (no loop) and a
// sustained oscillation (the loop itself limit-cycles: holding with it would go on chattering).
inline constexpr service::FaultSet kLoopUnusableFaults =
    service::bit(service::Fault::kPositionSensor) | service::bit(service::Fault::kSpoolSensor) |
    service::bit(service::Fault::kForceSensor) | service::bit(service::Fault::kPressureSensor) |
    service::bit(service::Fault::kHardStrokeLimit) |
    service::bit(service::Fault::kEstimatorDiverged) |
    service::bit(service::Fault::kControllerOutput) | service::bit(service::Fault::kBackendLink) |
    service::bit(service::Fault::kRtOverrun) | service::bit(service::Fault::kSustainedOscillation);

// hold -> kHoldPosition, or kNullSpool if `faults` has one of kLoopUnusableFaults; null and
// retract as configured (retract is open loop: it needs no sensor).
SafeAction safe_action(SafeState configured, service::FaultSet faults);

// The retract safe state's spool command: retract_spool_fraction of the spool range, negative
// (the plant's convention: positive spool opens supply to chamber 1, which extends).
double retract_spool_command_m(const SupervisionLimits& limits,
                               const plant::ServovalveParams& valve);

}  // namespace isa::supervision
