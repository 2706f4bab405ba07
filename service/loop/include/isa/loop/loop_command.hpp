// What the non-RT side sends the closed loop, in one ordered queue per actuator (issue 12
// item 3): a state to run in, a setpoint, a motion, a tuning. The RT side takes them in the
// order they were sent, every cycle before the demand and the controllers run (after the
// frame and the estimate, which an entered state latches), so a QUICK_STOP sent after a
// burst of setpoints is applied after them and in the same cycle, never overtaken nor
// delayed. The non-RT side validates everything before it sends (ranges, the state machine,
// ownership); the RT side refuses only what its own state forbids since (a fault it latched,
// a motion running) and reports that back (ClosedLoop::refused_setpoints(), an ABORTED
// motion). Trivially copyable, fixed size: the queue is an rt::SpscRing.
#pragma once

#include <cstdint>
#include <type_traits>
#include <variant>

#include "isa/loop/active_tuning.hpp"
#include "isa/motion/motion_spec.hpp"
#include "isa/motion/setpoint_interpolator.hpp"
#include "isa/rt/spsc_ring.hpp"
#include "isa/service/state_machine.hpp"

namespace isa::loop {

// The state to run in, after a transition of the state machine.
struct ModeCommand {
  service::State state = service::State::kInit;
  std::uint64_t epoch = 0;              // +1 per transition: the RT feedback says which it runs
  double stop_deceleration_m_s2 = 2.0;  // STOPPING: how hard to brake
};

// A validated setpoint, taken by the non-RT side at `arrival_ns` (the loop's time base).
struct SetpointCommand {
  motion::TimedSetpoint setpoint;
  std::int64_t arrival_ns = 0;
};

// A validated motion, `tag`ged for its results.
struct MotionCommand {
  motion::MotionSpec spec;
  std::uint64_t tag = 0;
};

// A validated tuning, applied bumplessly at the cycle it is taken.
struct TuningCommand {
  ActiveTuning tuning;
};

using LoopCommand = std::variant<ModeCommand, SetpointCommand, MotionCommand, TuningCommand>;
static_assert(std::is_trivially_copyable_v<LoopCommand>);

// One per actuator. 256 deep: a cycle's worth of a setpoint flood (the service has taken
// 53-67 k setpoints/s, 5-7 per 100 us cycle) many times over, with room kept for the
// commands that are never dropped (CommandSender).
inline constexpr std::size_t kInboxCapacity = 256;
using CommandInbox = rt::SpscRing<LoopCommand, kInboxCapacity>;

}  // namespace isa::loop
