// The actuator state machine (design.md; CiA 402 / CiA 408 inspired):
//
//   INIT --init_complete--> DISABLED --enable--> HOLD --activate--> ACTIVE
//   ACTIVE --hold | quick_stop | setpoint_timeout | owner_lost--> STOPPING --stop_complete--> HOLD
//   HOLD | ACTIVE | STOPPING --disable--> DISABLED
//   any state --fault_detected--> FAULT --reset (no fault cause present)--> DISABLED
//
// INIT:     starting up, the backend is not ready; valve at null.
// DISABLED: valve at null, telemetry on, configuration allowed.
// HOLD:     loop closed on the position latched at entry.
// ACTIVE:   tracking setpoints and motion commands.
// STOPPING: decelerating to rest (how fast: the event that started it), then HOLD.
// FAULT:    latched; the valve at the configured safe command. A RESET leaves it only once
//           every fault cause is gone (fault_cleared for each); further faults latch too.
//
// The legal transitions are written once, as a table (state_machine.cpp); every event gets a
// Transition back: the new state, or "no change", or a rejection, each with a Reason whose
// text is a static string (nothing is allocated). Command numbers equal the IDL's
// StateCommandKind, states the IDL's ActuatorState.
//
// RT-safety: everything here is RT-safe (no allocation, no exceptions, no locks).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "isa/service/fault.hpp"

namespace isa::service {

// Stable numbers: the IDL's ActuatorState.
enum class State : std::uint8_t {
  kInit = 0,
  kDisabled = 1,
  kHold = 2,
  kActive = 3,
  kStopping = 4,
  kFault = 5,
};
inline constexpr std::size_t kStateCount = 6;

// Stable numbers: the IDL's StateCommandKind.
enum class Command : std::uint8_t {
  kEnable = 0,
  kHold = 1,
  kActivate = 2,
  kDisable = 3,
  kQuickStop = 4,
  kReset = 5,
};
inline constexpr std::size_t kCommandCount = 6;

// Commands first (same numbers as Command), then the service's internal events.
enum class Event : std::uint8_t {
  kEnable = 0,
  kHold = 1,
  kActivate = 2,
  kDisable = 3,
  kQuickStop = 4,
  kReset = 5,
  kInitComplete = 6,     // backend ready
  kSetpointTimeout = 7,  // the setpoint stream stopped for longer than the watchdog allows
  kStopComplete = 8,     // STOPPING reached rest
  kFaultDetected = 9,    // a fault cause appeared (the faults are passed along)
  kFaultCleared = 10,    // fault causes went away (the faults are passed along)
  kOwnerLost = 11,       // the owner released its rights or its lease expired
};
inline constexpr std::size_t kEventCount = 12;

constexpr Event to_event(Command command) {
  return static_cast<Event>(command);
}

enum class Outcome : std::uint8_t {
  kTransition = 0,  // the state changed
  kNoChange = 1,    // accepted, the state stays (already there, or nothing to do)
  kRejected = 2,    // refused: the reason says why
};

// Why a transition happened, nothing changed, or an event was refused. Text: to_string().
enum class Reason : std::uint8_t {
  // Transitions.
  kBackendReady,
  kEnableCommand,
  kActivateCommand,
  kHoldCommand,
  kQuickStopCommand,
  kSetpointTimeout,
  kStopComplete,
  kDisableCommand,
  kFaultDetected,
  kResetCommand,
  kOwnerLost,
  // No change.
  kAlreadyInState,
  kAlreadyStopping,
  kAlreadyAtRest,
  kNotApplicable,
  kFaultLatched,
  kFaultCauseGone,
  // Rejections.
  kInitialising,
  kEnableFirst,
  kWaitForHold,
  kInFault,
  kNoFaultToReset,
  kFaultStillPresent,
  kNoFaultGiven,
};

struct Transition {
  Outcome outcome = Outcome::kNoChange;
  State from = State::kInit;
  State to = State::kInit;  // == from unless outcome is kTransition
  Event event = Event::kInitComplete;
  Reason reason = Reason::kNotApplicable;

  bool changed() const { return outcome == Outcome::kTransition; }
  bool rejected() const { return outcome == Outcome::kRejected; }
};

// One cell of the table: what `event` does in `state` if its guard holds. The only guard is
// RESET's "no fault cause present"; when it fails the event is rejected (kFaultStillPresent).
struct Rule {
  Outcome outcome;
  State next;  // for kTransition
  Reason reason;
  bool requires_no_active_fault;
};
// The table's cell. RT-safe.
const Rule& rule(State state, Event event);

class StateMachine {
 public:
  // RT-safe. `faults`: the fault bits for kFaultDetected / kFaultCleared (ignored otherwise).
  Transition handle(Event event, FaultSet faults = 0);
  Transition command(Command command) { return handle(to_event(command)); }

  State state() const { return state_; }
  // Fault causes present now, and every fault since the last successful RESET.
  FaultSet active_faults() const { return active_faults_; }
  FaultSet latched_faults() const { return latched_faults_; }
  // The last transition that changed the state (published with its reason).
  const Transition& last_transition() const { return last_transition_; }

 private:
  State state_ = State::kInit;
  FaultSet active_faults_ = 0;
  FaultSet latched_faults_ = 0;
  Transition last_transition_{};
};

// Switching the controller kind is allowed only in DISABLED or HOLD (design.md).
constexpr bool controller_switch_allowed(State state) {
  return state == State::kDisabled || state == State::kHold;
}
// Whether the position loop is closed (HOLD, ACTIVE, STOPPING).
constexpr bool loop_closed(State state) {
  return state == State::kHold || state == State::kActive || state == State::kStopping;
}
// Whether setpoints and motion commands are followed (ACTIVE only).
constexpr bool tracking(State state) {
  return state == State::kActive;
}

std::string_view to_string(State state);
std::string_view to_string(Event event);
std::string_view to_string(Outcome outcome);
std::string_view to_string(Reason reason);

}  // namespace isa::service
