// The non-RT side's end of a CommandInbox. States, motions and tunings are never dropped:
// setpoints may use the inbox only up to kSetpointHeadroom slots short of full, so there is
// always room for the others; if the RT side has stopped taking commands and even that room
// is used up, they wait here, in order, and go first at the next send() or flush(). A
// setpoint that finds no room is dropped and counted (Status.dropped_setpoints); a setpoint
// never overtakes a waiting command.
// Not RT-safe (the overflow list allocates); one thread only (the inbox's producer).
#pragma once

#include <cstdint>
#include <deque>

#include "isa/loop/loop_command.hpp"

namespace isa::loop {

class CommandSender {
 public:
  // Slots a setpoint leaves free for the commands that must not be dropped.
  static constexpr std::size_t kSetpointHeadroom = 32;

  explicit CommandSender(CommandInbox& inbox) : inbox_(&inbox) {}

  // A state, motion or tuning: queued, never dropped.
  void send(const LoopCommand& command);
  // A setpoint: false (dropped, counted) if the inbox has no room for it.
  bool send_setpoint(const SetpointCommand& setpoint);
  // Moves waiting commands into the inbox as room allows; true if none waits any more.
  bool flush();

  std::uint64_t dropped_setpoints() const { return dropped_setpoints_; }
  std::size_t waiting() const { return waiting_.size(); }

 private:
  CommandInbox* inbox_;
  std::deque<LoopCommand> waiting_;
  std::uint64_t dropped_setpoints_ = 0;
};

}  // namespace isa::loop
