// Command rights for one actuator: who owns it, and which request ids it has used.
//
// Ownership (isa.idl, OwnershipRequest): one client at a time holds command rights. A claim
// is granted when nobody holds them (or the claimer already does); a claim by another
// client is refused with the owner's name. The owner gives them back by RELEASE, by
// disposing or unregistering its claim instance, or by dying (its liveliness lease runs
// out): the service calls instance_lost() with the claim's instance handle in all three.
//
// Requests (state, motion and tuning commands, setpoints) are admitted only from the owner,
// and only with a request id newer than the last one the owner used on that topic: a
// repeated or older id is a duplicate (a retransmission, or a client restarted with the
// same id). The ids are kept for the current owner only; a new owner starts afresh. Keeping
// nothing per non-owner means a flood of requests from ever-new client ids costs no memory.
//
// An id conflict (another service publishes this actuator id, conflict_monitor.hpp) suspends
// every command right: claims and requests are refused with REJECTED_CONFLICT and a reason
// naming the other service until the conflict ends. A RELEASE is still taken (giving rights
// back is harmless), and the owner keeps its claim through the conflict.
//
// Not RT: runs on the service's DDS thread (the reasons are std::string).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "isa/idl/types.hpp"

namespace isa::daemon {

enum class RequestTopic : std::uint8_t { kState, kMotion, kTuning, kSetpoint };
inline constexpr std::size_t kRequestTopicCount = 4;

struct Verdict {
  isa_v2_ResultCode code = isa_v2_RESULT_ACCEPTED;
  std::string reason;

  bool accepted() const { return code == isa_v2_RESULT_ACCEPTED; }
};

class CommandGate {
 public:
  // `instance` identifies the claim's DDS instance (for instance_lost()).
  Verdict claim(std::uint64_t client_id, const std::string& client_name, std::uint64_t instance);
  Verdict release(std::uint64_t client_id);
  // The claim instance stopped being alive (disposed, unregistered, lease expired): true
  // if that freed the actuator.
  bool instance_lost(std::uint64_t instance);
  // The owner, and only with a request id newer than its last one on `topic`. An accepted
  // request's id becomes the last one.
  Verdict admit(std::uint64_t client_id, RequestTopic topic, std::uint64_t request_id);
  // `other`: the service that also publishes this id (nullopt: no conflict, or it ended).
  void set_conflict(std::optional<std::string> other, std::uint32_t actuator_id);
  // The other service while a conflict lasts (empty: none).
  const std::string& conflict() const { return conflict_; }

  std::uint64_t owner() const { return owner_; }  // 0: nobody
  const std::string& owner_name() const { return owner_name_; }

 private:
  std::uint64_t owner_ = 0;
  std::string owner_name_;
  std::uint64_t owner_instance_ = 0;
  std::array<std::uint64_t, kRequestTopicCount> last_request_id_{};
  std::string conflict_;
  std::string conflict_reason_;
  Verdict refused_for_conflict() const;
};

}  // namespace isa::daemon
