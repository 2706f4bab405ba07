#include "isa/service/state_machine.hpp"

#include <array>

namespace isa::service {
namespace {

constexpr Rule go(State next, Reason reason) {
  return {Outcome::kTransition, next, reason, false};
}
constexpr Rule stay(Reason reason) {
  return {Outcome::kNoChange, State::kInit, reason, false};
}
constexpr Rule reject(Reason reason) {
  return {Outcome::kRejected, State::kInit, reason, false};
}
constexpr Rule go_if_no_fault(State next, Reason reason) {
  return {Outcome::kTransition, next, reason, true};
}

using S = State;
using R = Reason;

// THE transition table: one row per state, one column per event, in Event order:
//   enable, hold, activate, disable, quick_stop, reset,
//   init_complete, setpoint_timeout, stop_complete, fault_detected, fault_cleared, owner_lost
// clang-format off
constexpr std::array<std::array<Rule, kEventCount>, kStateCount> kTable{{
  // INIT
  {{reject(R::kInitialising), reject(R::kInitialising), reject(R::kInitialising),
    reject(R::kInitialising), reject(R::kInitialising), reject(R::kInitialising),
    go(S::kDisabled, R::kBackendReady), stay(R::kNotApplicable), stay(R::kNotApplicable),
    go(S::kFault, R::kFaultDetected), stay(R::kNotApplicable),
    stay(R::kNotApplicable)}},
  // DISABLED
  {{go(S::kHold, R::kEnableCommand), reject(R::kEnableFirst), reject(R::kEnableFirst),
    stay(R::kAlreadyInState), stay(R::kAlreadyAtRest), reject(R::kNoFaultToReset),
    stay(R::kNotApplicable), stay(R::kNotApplicable), stay(R::kNotApplicable),
    go(S::kFault, R::kFaultDetected), stay(R::kNotApplicable),
    stay(R::kNotApplicable)}},
  // HOLD
  {{stay(R::kAlreadyInState), stay(R::kAlreadyInState), go(S::kActive, R::kActivateCommand),
    go(S::kDisabled, R::kDisableCommand), stay(R::kAlreadyAtRest), reject(R::kNoFaultToReset),
    stay(R::kNotApplicable), stay(R::kNotApplicable), stay(R::kNotApplicable),
    go(S::kFault, R::kFaultDetected), stay(R::kNotApplicable),
    stay(R::kNotApplicable)}},
  // ACTIVE
  {{stay(R::kAlreadyInState), go(S::kStopping, R::kHoldCommand), stay(R::kAlreadyInState),
    go(S::kDisabled, R::kDisableCommand), go(S::kStopping, R::kQuickStopCommand),
    reject(R::kNoFaultToReset),
    stay(R::kNotApplicable), go(S::kStopping, R::kSetpointTimeout), stay(R::kNotApplicable),
    go(S::kFault, R::kFaultDetected), stay(R::kNotApplicable),
    go(S::kStopping, R::kOwnerLost)}},
  // STOPPING
  {{stay(R::kAlreadyInState), stay(R::kAlreadyStopping), reject(R::kWaitForHold),
    go(S::kDisabled, R::kDisableCommand), stay(R::kAlreadyStopping), reject(R::kNoFaultToReset),
    stay(R::kNotApplicable), stay(R::kAlreadyStopping), go(S::kHold, R::kStopComplete),
    go(S::kFault, R::kFaultDetected), stay(R::kNotApplicable),
    stay(R::kAlreadyStopping)}},
  // FAULT
  {{reject(R::kInFault), reject(R::kInFault), reject(R::kInFault),
    reject(R::kInFault), reject(R::kInFault), go_if_no_fault(S::kDisabled, R::kResetCommand),
    stay(R::kNotApplicable), stay(R::kNotApplicable), stay(R::kNotApplicable),
    stay(R::kFaultLatched), stay(R::kFaultCauseGone),
    stay(R::kNotApplicable)}},
}};
// clang-format on

}  // namespace

const Rule& rule(State state, Event event) {
  return kTable[static_cast<std::size_t>(state)][static_cast<std::size_t>(event)];
}

Transition StateMachine::handle(Event event, FaultSet faults) {
  Transition t;
  t.from = state_;
  t.to = state_;
  t.event = event;

  const bool fault_event = event == Event::kFaultDetected || event == Event::kFaultCleared;
  if (fault_event && (faults & kAllFaults) == 0) {
    t.outcome = Outcome::kRejected;
    t.reason = Reason::kNoFaultGiven;
    return t;
  }
  if (event == Event::kFaultDetected) {
    active_faults_ |= faults & kAllFaults;
    latched_faults_ |= faults & kAllFaults;
  } else if (event == Event::kFaultCleared) {
    active_faults_ &= ~faults;
  }

  const Rule& r = rule(state_, event);
  t.reason = r.reason;
  t.outcome = r.outcome;
  if (r.outcome == Outcome::kTransition && r.requires_no_active_fault && active_faults_ != 0) {
    t.outcome = Outcome::kRejected;
    t.reason = Reason::kFaultStillPresent;
  }
  if (t.outcome == Outcome::kTransition) {
    t.to = r.next;
    if (state_ == State::kFault) latched_faults_ = active_faults_;  // RESET clears the latch
    state_ = r.next;
    last_transition_ = t;
  }
  return t;
}

std::string_view to_string(State state) {
  switch (state) {
    case State::kInit:
      return "INIT";
    case State::kDisabled:
      return "DISABLED";
    case State::kHold:
      return "HOLD";
    case State::kActive:
      return "ACTIVE";
    case State::kStopping:
      return "STOPPING";
    case State::kFault:
      return "FAULT";
  }
  return "unknown";
}

std::string_view to_string(Event event) {
  switch (event) {
    case Event::kEnable:
      return "enable";
    case Event::kHold:
      return "hold";
    case Event::kActivate:
      return "activate";
    case Event::kDisable:
      return "disable";
    case Event::kQuickStop:
      return "quick_stop";
    case Event::kReset:
      return "reset";
    case Event::kInitComplete:
      return "init_complete";
    case Event::kSetpointTimeout:
      return "setpoint_timeout";
    case Event::kStopComplete:
      return "stop_complete";
    case Event::kFaultDetected:
      return "fault_detected";
    case Event::kFaultCleared:
      return "fault_cleared";
    case Event::kOwnerLost:
      return "owner_lost";
  }
  return "unknown";
}

std::string_view to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::kTransition:
      return "transition";
    case Outcome::kNoChange:
      return "no change";
    case Outcome::kRejected:
      return "rejected";
  }
  return "unknown";
}

std::string_view to_string(Reason reason) {
  switch (reason) {
    case Reason::kBackendReady:
      return "backend ready";
    case Reason::kEnableCommand:
      return "enable command";
    case Reason::kActivateCommand:
      return "activate command";
    case Reason::kHoldCommand:
      return "hold command: decelerating to rest";
    case Reason::kQuickStopCommand:
      return "quick-stop command: decelerating at the limit";
    case Reason::kSetpointTimeout:
      return "setpoint stream timed out: decelerating to rest";
    case Reason::kStopComplete:
      return "stop complete: holding position";
    case Reason::kDisableCommand:
      return "disable command: valve to null";
    case Reason::kFaultDetected:
      return "fault detected: valve to the safe command";
    case Reason::kResetCommand:
      return "reset command: faults cleared";
    case Reason::kOwnerLost:
      return "owner released or lost (lease expired): decelerating to rest";
    case Reason::kAlreadyInState:
      return "already in that state";
    case Reason::kAlreadyStopping:
      return "already stopping";
    case Reason::kAlreadyAtRest:
      return "already at rest";
    case Reason::kNotApplicable:
      return "does not apply in this state";
    case Reason::kFaultLatched:
      return "further fault latched";
    case Reason::kFaultCauseGone:
      return "fault cause gone: reset possible once all are gone";
    case Reason::kInitialising:
      return "rejected: still initialising";
    case Reason::kEnableFirst:
      return "rejected: disabled, enable first";
    case Reason::kWaitForHold:
      return "rejected: stopping, activate again once in HOLD";
    case Reason::kInFault:
      return "rejected: in FAULT, reset first";
    case Reason::kNoFaultToReset:
      return "rejected: reset applies only in FAULT";
    case Reason::kFaultStillPresent:
      return "rejected: a fault cause is still present";
    case Reason::kNoFaultGiven:
      return "rejected: fault event without fault bits";
  }
  return "unknown";
}

std::string_view fault_name(Fault fault) {
  switch (fault) {
    case Fault::kFollowingError:
      return "following_error";
    case Fault::kSupplyPressureLoss:
      return "supply_pressure_loss";
    case Fault::kPositionSensor:
      return "position_sensor";
    case Fault::kSpoolSensor:
      return "spool_sensor";
    case Fault::kForceSensor:
      return "force_sensor";
    case Fault::kPressureSensor:
      return "pressure_sensor";
    case Fault::kHardStrokeLimit:
      return "hard_stroke_limit";
    case Fault::kEstimatorDiverged:
      return "estimator_diverged";
    case Fault::kControllerOutput:
      return "controller_output";
    case Fault::kBackendLink:
      return "backend_link";
    case Fault::kRtOverrun:
      return "rt_overrun";
    case Fault::kSustainedOscillation:
      return "sustained_oscillation";
  }
  return "unknown";
}

}  // namespace isa::service
