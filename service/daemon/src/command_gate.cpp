#include "command_gate.hpp"

namespace isa::daemon {

namespace {

std::string owner_text(std::uint64_t owner, const std::string& name) {
  return "client " + std::to_string(owner) + (name.empty() ? "" : " (" + name + ")");
}

}  // namespace

Verdict CommandGate::claim(std::uint64_t client_id, const std::string& client_name,
                           std::uint64_t instance) {
  if (client_id == 0) {
    return {isa_v2_RESULT_REJECTED_INVALID, "client_id = 0 is reserved for \"nobody\""};
  }
  if (!conflict_.empty()) return refused_for_conflict();
  if (owner_ != 0 && owner_ != client_id) {
    return {isa_v2_RESULT_REJECTED_NOT_OWNER,
            "owned by " + owner_text(owner_, owner_name_) + ": wait for its release"};
  }
  if (owner_ != client_id) last_request_id_.fill(0);
  owner_ = client_id;
  owner_name_ = client_name;
  owner_instance_ = instance;
  return {isa_v2_RESULT_ACCEPTED, "command rights granted to " + owner_text(owner_, owner_name_)};
}

Verdict CommandGate::release(std::uint64_t client_id) {
  if (owner_ != client_id) {
    return {isa_v2_RESULT_REJECTED_NOT_OWNER, owner_ == 0
                                                  ? std::string("nobody holds command rights")
                                                  : "owned by " + owner_text(owner_, owner_name_)};
  }
  owner_ = 0;
  owner_name_.clear();
  owner_instance_ = 0;
  return {isa_v2_RESULT_ACCEPTED, "command rights released"};
}

bool CommandGate::instance_lost(std::uint64_t instance) {
  if (owner_ == 0 || instance != owner_instance_) return false;
  owner_ = 0;
  owner_name_.clear();
  owner_instance_ = 0;
  return true;
}

Verdict CommandGate::admit(std::uint64_t client_id, RequestTopic topic, std::uint64_t request_id) {
  if (!conflict_.empty()) return refused_for_conflict();
  if (owner_ == 0) {
    return {isa_v2_RESULT_REJECTED_NOT_OWNER, "nobody holds command rights: claim them first"};
  }
  if (client_id != owner_) {
    return {isa_v2_RESULT_REJECTED_NOT_OWNER, "client " + std::to_string(client_id) +
                                                  " is not the owner; owned by " +
                                                  owner_text(owner_, owner_name_)};
  }
  std::uint64_t& last = last_request_id_[static_cast<std::size_t>(topic)];
  if (request_id <= last) {
    return {isa_v2_RESULT_REJECTED_DUPLICATE, "request_id = " + std::to_string(request_id) +
                                                  " is not newer than the last one, " +
                                                  std::to_string(last)};
  }
  last = request_id;
  return {};
}

void CommandGate::set_conflict(std::optional<std::string> other, std::uint32_t actuator_id) {
  conflict_ = other.value_or("");
  conflict_reason_ = conflict_.empty()
                         ? std::string()
                         : "actuator id " + std::to_string(actuator_id) + " is also published by " +
                               conflict_ + ": refused until one of the two leaves the domain";
}

Verdict CommandGate::refused_for_conflict() const {
  return {isa_v2_RESULT_REJECTED_CONFLICT, conflict_reason_};
}

}  // namespace isa::daemon
