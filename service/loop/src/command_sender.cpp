#include "isa/loop/command_sender.hpp"

namespace isa::loop {

void CommandSender::send(const LoopCommand& command) {
  if (flush() && inbox_->try_push(command)) return;
  waiting_.push_back(command);
}

bool CommandSender::send_setpoint(const SetpointCommand& setpoint) {
  const bool room = flush() && inbox_->size() + kSetpointHeadroom < kInboxCapacity &&
                    inbox_->try_push(LoopCommand{setpoint});
  if (!room) ++dropped_setpoints_;
  return room;
}

bool CommandSender::flush() {
  while (!waiting_.empty() && inbox_->try_push(waiting_.front())) waiting_.pop_front();
  return waiting_.empty();
}

}  // namespace isa::loop
