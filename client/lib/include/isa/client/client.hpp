// A client of the ISA actuator service on one DDS domain: one participant, a random
// client_id and a name for the run, the actuators seen (their latest Status and
// OwnershipStatus), and the requests with their results.
//
//   isa::client::Client client(/*domain=*/0, "my-tool");
//   client.require_actuator(1, 5s);                         // UnknownActuatorError if absent
//   require_success(client.claim(1, 5s), "claim");          // command rights
//   client.command(1, isa_v2_STATE_COMMAND_ENABLE, 5s);
//   client.command(1, isa_v2_STATE_COMMAND_ACTIVATE, 5s);
//   MotionResult r = client.run_motion(1, isa::client::move_to(0.05), 5s, 10s);
//
// Requests block the calling thread until the service answers or the timeout passes
// (TimeoutError); a rejection is a result (code + the service's reason), not an exception
// (require_success() turns it into RejectedError). Every request of any kind gets the next
// request_id of this client (one counter from 1, as the service requires).
//
// Command rights live as long as the Client: the claim is written on this client's own
// writer, and when the Client is destroyed (or the process dies, after the 1 s liveliness
// lease) the service releases them.
//
// Not thread-safe: use a Client from one thread (TelemetrySubscription::interrupt() is the
// exception). Not real-time: it allocates and blocks.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "isa/client/motion.hpp"
#include "isa/client/results.hpp"
#include "isa/idl/dds.hpp"

namespace isa::client {

// What the domain says about one actuator.
struct ActuatorInfo {
  isa_v2_Status status{};
  std::optional<isa_v2_OwnershipStatus> ownership;  // once the service published one
  // The latest Status of the same actuator id from every other service that published one in
  // the last kPublisherFresh (told apart by Status.service_instance_id, else by the DDS
  // writer): a wiring mistake, two services hosting one id. Empty in a sound deployment.
  std::vector<isa_v2_Status> other_publishers;
};

// A service publishes Status every 0.5 s: one not heard from for this long has gone.
inline constexpr std::chrono::seconds kPublisherFresh{2};

class Client {
 public:
  // On `domain` (the service's dds.domain_id; the network comes from CYCLONEDDS_URI). `name`
  // is for people (OwnershipStatus.owner_name; empty: "isa-client@host:pid"); a client_id of
  // 0 means a random one (the normal case). Throws idl::DdsError if DDS cannot start.
  explicit Client(dds_domainid_t domain, std::string name = {}, std::uint64_t client_id = 0);
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  std::uint64_t client_id() const;
  const std::string& name() const;
  dds_domainid_t domain() const;
  const idl::Participant& participant() const;

  // ---- discovery ---------------------------------------------------------------------------
  // Actuators whose Status has been received (a service that went away takes its own with it),
  // by actuator_id. Takes what has arrived; does not wait.
  std::vector<ActuatorInfo> actuators();
  // Waits `timeout` for the domain's Status (transient-local: a live service's arrives once
  // discovery matched), returning early `quiet` after the last new actuator appeared.
  std::vector<ActuatorInfo> discover(std::chrono::nanoseconds timeout,
                                     std::chrono::nanoseconds quiet);
  // The latest Status of `actuator_id`, waiting up to `timeout` for it; nullopt if none came.
  std::optional<isa_v2_Status> wait_for_status(std::uint32_t actuator_id,
                                               std::chrono::nanoseconds timeout);
  // As wait_for_status, but throws UnknownActuatorError if it never came.
  isa_v2_Status require_actuator(std::uint32_t actuator_id, std::chrono::nanoseconds timeout);
  std::optional<isa_v2_OwnershipStatus> ownership(std::uint32_t actuator_id);

  // ---- requests (each waits for the actuator's Status first: UnknownActuatorError) ----------
  std::uint64_t next_request_id();

  // Command rights: ACCEPTED (also when already ours) or REJECTED_NOT_OWNER naming the owner.
  OwnershipResult claim(std::uint32_t actuator_id, std::chrono::nanoseconds timeout);
  OwnershipResult release(std::uint32_t actuator_id, std::chrono::nanoseconds timeout);

  StateCommandResult command(std::uint32_t actuator_id, isa_v2_StateCommandKind command,
                             std::chrono::nanoseconds timeout);

  // All-stop (isa/v2/all_stop): needs no claim; every addressed actuator goes through
  // QUICK_STOP to HOLD. `actuator_id` is one actuator (its Status is waited for:
  // UnknownActuatorError) or isa_v2_ALL_ACTUATORS (0: every actuator on the domain). Returns
  // the answers, one per actuator, in arrival order: for one actuator its answer; for all,
  // every answer until each actuator seen in Status has answered or `timeout` passed.
  // TimeoutError when none answered.
  std::vector<AllStopResult> all_stop(std::uint32_t actuator_id, std::chrono::nanoseconds timeout);

  TuningResult tune(std::uint32_t actuator_id, const isa_v2_TuningRequest& request,
                    std::chrono::nanoseconds timeout);

  // Sends `command` and waits up to `timeout` for its first answer (ACCEPTED or REJECTED_*).
  PendingMotion start_motion(std::uint32_t actuator_id, const isa_v2_MotionCommand& command,
                             std::chrono::nanoseconds timeout);
  // Takes what has arrived, waiting up to `wait` for the end: true once the motion has ended
  // (pending.end is set).
  bool poll_motion(PendingMotion& pending,
                   std::chrono::nanoseconds wait = std::chrono::nanoseconds::zero());
  // Waits up to `timeout` for the end: COMPLETED / ABORTED (or the rejection).
  MotionResult wait_motion(PendingMotion& pending, std::chrono::nanoseconds timeout);
  // start_motion, then (if accepted) wait_motion.
  MotionResult run_motion(std::uint32_t actuator_id, const isa_v2_MotionCommand& command,
                          std::chrono::nanoseconds accept_timeout,
                          std::chrono::nanoseconds end_timeout);

  struct Impl;  // src/client_impl.hpp

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace isa::client
