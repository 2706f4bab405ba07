// The state machine's transition table, exhaustively: every state x every event, driven
// through StateMachine::handle() from a machine brought into that state by legal events.
// The expected table is written out here independently of the one in state_machine.cpp.
#include "isa/service/state_machine.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

namespace isa::service {
namespace {

constexpr FaultSet kFault = bit(Fault::kSupplyPressureLoss);

// A machine in `state`, reached by legal events only. In FAULT the cause is still present.
StateMachine machine_in(State state) {
  StateMachine m;
  auto step = [&m](Event e, FaultSet f = 0) {
    const Transition t = m.handle(e, f);
    EXPECT_TRUE(t.changed()) << to_string(e) << " from " << to_string(t.from);
  };
  switch (state) {
    case State::kInit:
      break;
    case State::kDisabled:
      step(Event::kInitComplete);
      break;
    case State::kHold:
      step(Event::kInitComplete);
      step(Event::kEnable);
      break;
    case State::kActive:
      step(Event::kInitComplete);
      step(Event::kEnable);
      step(Event::kActivate);
      break;
    case State::kStopping:
      step(Event::kInitComplete);
      step(Event::kEnable);
      step(Event::kActivate);
      step(Event::kQuickStop);
      break;
    case State::kFault:
      step(Event::kInitComplete);
      step(Event::kFaultDetected, kFault);
      break;
  }
  EXPECT_EQ(m.state(), state);
  return m;
}

struct Expected {
  State state;
  Event event;
  Outcome outcome;
  State next;  // for kTransition; ignored otherwise
  Reason reason;
};

using S = State;
using E = Event;
using O = Outcome;
using R = Reason;
constexpr S kSame = S::kInit;  // placeholder for "no transition"

// clang-format off
const std::vector<Expected> kExpected = {
  {S::kInit, E::kEnable,          O::kRejected,   kSame,         R::kInitialising},
  {S::kInit, E::kHold,            O::kRejected,   kSame,         R::kInitialising},
  {S::kInit, E::kActivate,        O::kRejected,   kSame,         R::kInitialising},
  {S::kInit, E::kDisable,         O::kRejected,   kSame,         R::kInitialising},
  {S::kInit, E::kQuickStop,       O::kRejected,   kSame,         R::kInitialising},
  {S::kInit, E::kReset,           O::kRejected,   kSame,         R::kInitialising},
  {S::kInit, E::kInitComplete,    O::kTransition, S::kDisabled,  R::kBackendReady},
  {S::kInit, E::kSetpointTimeout, O::kNoChange,   kSame,         R::kNotApplicable},
  {S::kInit, E::kStopComplete,    O::kNoChange,   kSame,         R::kNotApplicable},
  {S::kInit, E::kFaultDetected,   O::kTransition, S::kFault,     R::kFaultDetected},
  {S::kInit, E::kFaultCleared,    O::kNoChange,   kSame,         R::kNotApplicable},
  {S::kInit, E::kOwnerLost,      O::kNoChange,   kSame,         R::kNotApplicable},

  {S::kDisabled, E::kEnable,          O::kTransition, S::kHold,  R::kEnableCommand},
  {S::kDisabled, E::kHold,            O::kRejected,   kSame,     R::kEnableFirst},
  {S::kDisabled, E::kActivate,        O::kRejected,   kSame,     R::kEnableFirst},
  {S::kDisabled, E::kDisable,         O::kNoChange,   kSame,     R::kAlreadyInState},
  {S::kDisabled, E::kQuickStop,       O::kNoChange,   kSame,     R::kAlreadyAtRest},
  {S::kDisabled, E::kReset,           O::kRejected,   kSame,     R::kNoFaultToReset},
  {S::kDisabled, E::kInitComplete,    O::kNoChange,   kSame,     R::kNotApplicable},
  {S::kDisabled, E::kSetpointTimeout, O::kNoChange,   kSame,     R::kNotApplicable},
  {S::kDisabled, E::kStopComplete,    O::kNoChange,   kSame,     R::kNotApplicable},
  {S::kDisabled, E::kFaultDetected,   O::kTransition, S::kFault, R::kFaultDetected},
  {S::kDisabled, E::kFaultCleared,    O::kNoChange,   kSame,     R::kNotApplicable},
  {S::kDisabled, E::kOwnerLost,      O::kNoChange,   kSame,     R::kNotApplicable},

  {S::kHold, E::kEnable,          O::kNoChange,   kSame,        R::kAlreadyInState},
  {S::kHold, E::kHold,            O::kNoChange,   kSame,        R::kAlreadyInState},
  {S::kHold, E::kActivate,        O::kTransition, S::kActive,   R::kActivateCommand},
  {S::kHold, E::kDisable,         O::kTransition, S::kDisabled, R::kDisableCommand},
  {S::kHold, E::kQuickStop,       O::kNoChange,   kSame,        R::kAlreadyAtRest},
  {S::kHold, E::kReset,           O::kRejected,   kSame,        R::kNoFaultToReset},
  {S::kHold, E::kInitComplete,    O::kNoChange,   kSame,        R::kNotApplicable},
  {S::kHold, E::kSetpointTimeout, O::kNoChange,   kSame,        R::kNotApplicable},
  {S::kHold, E::kStopComplete,    O::kNoChange,   kSame,        R::kNotApplicable},
  {S::kHold, E::kFaultDetected,   O::kTransition, S::kFault,    R::kFaultDetected},
  {S::kHold, E::kFaultCleared,    O::kNoChange,   kSame,        R::kNotApplicable},
  {S::kHold, E::kOwnerLost,      O::kNoChange,   kSame,        R::kNotApplicable},

  {S::kActive, E::kEnable,          O::kNoChange,   kSame,        R::kAlreadyInState},
  {S::kActive, E::kHold,            O::kTransition, S::kStopping, R::kHoldCommand},
  {S::kActive, E::kActivate,        O::kNoChange,   kSame,        R::kAlreadyInState},
  {S::kActive, E::kDisable,         O::kTransition, S::kDisabled, R::kDisableCommand},
  {S::kActive, E::kQuickStop,       O::kTransition, S::kStopping, R::kQuickStopCommand},
  {S::kActive, E::kReset,           O::kRejected,   kSame,        R::kNoFaultToReset},
  {S::kActive, E::kInitComplete,    O::kNoChange,   kSame,        R::kNotApplicable},
  {S::kActive, E::kSetpointTimeout, O::kTransition, S::kStopping, R::kSetpointTimeout},
  {S::kActive, E::kStopComplete,    O::kNoChange,   kSame,        R::kNotApplicable},
  {S::kActive, E::kFaultDetected,   O::kTransition, S::kFault,    R::kFaultDetected},
  {S::kActive, E::kFaultCleared,    O::kNoChange,   kSame,        R::kNotApplicable},
  {S::kActive, E::kOwnerLost,      O::kTransition, S::kStopping, R::kOwnerLost},

  {S::kStopping, E::kEnable,          O::kNoChange,   kSame,        R::kAlreadyInState},
  {S::kStopping, E::kHold,            O::kNoChange,   kSame,        R::kAlreadyStopping},
  {S::kStopping, E::kActivate,        O::kRejected,   kSame,        R::kWaitForHold},
  {S::kStopping, E::kDisable,         O::kTransition, S::kDisabled, R::kDisableCommand},
  {S::kStopping, E::kQuickStop,       O::kNoChange,   kSame,        R::kAlreadyStopping},
  {S::kStopping, E::kReset,           O::kRejected,   kSame,        R::kNoFaultToReset},
  {S::kStopping, E::kInitComplete,    O::kNoChange,   kSame,        R::kNotApplicable},
  {S::kStopping, E::kSetpointTimeout, O::kNoChange,   kSame,        R::kAlreadyStopping},
  {S::kStopping, E::kStopComplete,    O::kTransition, S::kHold,     R::kStopComplete},
  {S::kStopping, E::kFaultDetected,   O::kTransition, S::kFault,    R::kFaultDetected},
  {S::kStopping, E::kFaultCleared,    O::kNoChange,   kSame,        R::kNotApplicable},
  {S::kStopping, E::kOwnerLost,      O::kNoChange,   kSame,        R::kAlreadyStopping},

  // FAULT with its cause still present (RESET after the cause is gone: its own test).
  {S::kFault, E::kEnable,          O::kRejected, kSame, R::kInFault},
  {S::kFault, E::kHold,            O::kRejected, kSame, R::kInFault},
  {S::kFault, E::kActivate,        O::kRejected, kSame, R::kInFault},
  {S::kFault, E::kDisable,         O::kRejected, kSame, R::kInFault},
  {S::kFault, E::kQuickStop,       O::kRejected, kSame, R::kInFault},
  {S::kFault, E::kReset,           O::kRejected, kSame, R::kFaultStillPresent},
  {S::kFault, E::kInitComplete,    O::kNoChange, kSame, R::kNotApplicable},
  {S::kFault, E::kSetpointTimeout, O::kNoChange, kSame, R::kNotApplicable},
  {S::kFault, E::kStopComplete,    O::kNoChange, kSame, R::kNotApplicable},
  {S::kFault, E::kFaultDetected,   O::kNoChange, kSame, R::kFaultLatched},
  {S::kFault, E::kFaultCleared,    O::kNoChange, kSame, R::kFaultCauseGone},
  {S::kFault, E::kOwnerLost,      O::kNoChange, kSame, R::kNotApplicable},
};
// clang-format on

FaultSet faults_for(Event event) {
  return event == Event::kFaultDetected || event == Event::kFaultCleared ? kFault : 0;
}

TEST(StateMachineTable, EveryStateAndEventIsCoveredOnce) {
  std::set<std::pair<int, int>> cells;
  for (const Expected& e : kExpected) {
    EXPECT_TRUE(cells.emplace(static_cast<int>(e.state), static_cast<int>(e.event)).second)
        << to_string(e.state) << " x " << to_string(e.event) << " listed twice";
  }
  EXPECT_EQ(cells.size(), kStateCount * kEventCount);
}

TEST(StateMachineTable, EveryStateAndEvent) {
  for (const Expected& e : kExpected) {
    SCOPED_TRACE(std::string(to_string(e.state)) + " x " + std::string(to_string(e.event)));
    StateMachine m = machine_in(e.state);
    const Transition before = m.last_transition();
    const Transition t = m.handle(e.event, faults_for(e.event));
    EXPECT_EQ(t.outcome, e.outcome) << to_string(t.outcome);
    EXPECT_EQ(t.reason, e.reason) << to_string(t.reason);
    EXPECT_EQ(t.from, e.state);
    EXPECT_EQ(t.event, e.event);
    const State expected_state = e.outcome == O::kTransition ? e.next : e.state;
    EXPECT_EQ(t.to, expected_state);
    EXPECT_EQ(m.state(), expected_state);
    if (t.changed()) {
      EXPECT_EQ(m.last_transition().to, expected_state);
      EXPECT_EQ(m.last_transition().reason, e.reason);
    } else {
      EXPECT_EQ(m.last_transition().to, before.to);  // only changes are recorded
    }
    // The pure table agrees (RESET's guard aside).
    const Rule& r = rule(e.state, e.event);
    if (e.reason != R::kFaultStillPresent) {
      EXPECT_EQ(r.outcome, e.outcome);
      EXPECT_EQ(r.reason, e.reason);
    }
    EXPECT_FALSE(to_string(t.reason).empty());
    EXPECT_NE(to_string(t.reason), "unknown");
  }
}

TEST(StateMachineFault, ResetSucceedsOnlyOnceEveryCauseIsGone) {
  StateMachine m = machine_in(State::kHold);
  const FaultSet two = bit(Fault::kFollowingError) | bit(Fault::kPositionSensor);
  EXPECT_TRUE(m.handle(Event::kFaultDetected, two).changed());
  EXPECT_EQ(m.state(), State::kFault);
  EXPECT_EQ(m.active_faults(), two);
  EXPECT_EQ(m.latched_faults(), two);

  EXPECT_EQ(m.command(Command::kReset).reason, Reason::kFaultStillPresent);
  EXPECT_EQ(m.handle(Event::kFaultCleared, bit(Fault::kFollowingError)).outcome,
            Outcome::kNoChange);
  EXPECT_EQ(m.active_faults(), bit(Fault::kPositionSensor));
  EXPECT_EQ(m.latched_faults(), two);  // latched until the reset
  EXPECT_EQ(m.command(Command::kReset).reason, Reason::kFaultStillPresent);
  EXPECT_EQ(m.state(), State::kFault);

  m.handle(Event::kFaultCleared, bit(Fault::kPositionSensor));
  const Transition t = m.command(Command::kReset);
  EXPECT_TRUE(t.changed());
  EXPECT_EQ(t.to, State::kDisabled);  // never straight back into motion
  EXPECT_EQ(t.reason, Reason::kResetCommand);
  EXPECT_EQ(m.active_faults(), 0u);
  EXPECT_EQ(m.latched_faults(), 0u);
  EXPECT_EQ(m.last_transition().from, State::kFault);
}

TEST(StateMachineFault, FaultsDetectedInFaultLatchToo) {
  StateMachine m = machine_in(State::kFault);
  EXPECT_EQ(m.handle(Event::kFaultDetected, bit(Fault::kRtOverrun)).reason, Reason::kFaultLatched);
  EXPECT_EQ(m.latched_faults(), kFault | bit(Fault::kRtOverrun));
  m.handle(Event::kFaultCleared, kFault);
  EXPECT_EQ(m.command(Command::kReset).reason, Reason::kFaultStillPresent);
  m.handle(Event::kFaultCleared, bit(Fault::kRtOverrun));
  EXPECT_TRUE(m.command(Command::kReset).changed());
}

TEST(StateMachineFault, ACauseThatWentAwayBeforeResetStillNeedsTheReset) {
  StateMachine m = machine_in(State::kActive);
  m.handle(Event::kFaultDetected, kFault);
  m.handle(Event::kFaultCleared, kFault);
  EXPECT_EQ(m.state(), State::kFault);  // latched: no way out but RESET
  EXPECT_EQ(m.command(Command::kActivate).reason, Reason::kInFault);
  EXPECT_TRUE(m.command(Command::kReset).changed());
}

TEST(StateMachineFault, FaultEventsWithoutBitsAreRejected) {
  StateMachine m = machine_in(State::kActive);
  const Transition t = m.handle(Event::kFaultDetected, 0);
  EXPECT_TRUE(t.rejected());
  EXPECT_EQ(t.reason, Reason::kNoFaultGiven);
  EXPECT_EQ(m.state(), State::kActive);
  EXPECT_TRUE(m.handle(Event::kFaultCleared, 1u << 31).rejected());  // not a known fault
}

TEST(StateMachineQueries, ControllerSwitchOnlyInDisabledOrHold) {
  for (std::size_t s = 0; s < kStateCount; ++s) {
    const State state = static_cast<State>(s);
    EXPECT_EQ(controller_switch_allowed(state), state == State::kDisabled || state == State::kHold)
        << to_string(state);
    EXPECT_EQ(loop_closed(state),
              state == State::kHold || state == State::kActive || state == State::kStopping);
    EXPECT_EQ(tracking(state), state == State::kActive);
  }
}

TEST(StateMachineQueries, NamesAreStable) {
  EXPECT_EQ(to_string(State::kStopping), "STOPPING");
  EXPECT_EQ(to_string(Event::kQuickStop), "quick_stop");
  EXPECT_EQ(fault_name(Fault::kSupplyPressureLoss), "supply_pressure_loss");
  for (int i = 0; i < kFaultCount; ++i) {
    EXPECT_NE(fault_name(static_cast<Fault>(1u << i)), "unknown") << i;
  }
  for (std::size_t e = 0; e < kEventCount; ++e) {
    EXPECT_NE(to_string(static_cast<Event>(e)), "unknown") << e;
  }
}

TEST(StateMachineQueries, CommandsAreTheFirstEvents) {
  for (std::size_t c = 0; c < kCommandCount; ++c) {
    EXPECT_EQ(static_cast<std::size_t>(to_event(static_cast<Command>(c))), c);
  }
}

}  // namespace
}  // namespace isa::service
