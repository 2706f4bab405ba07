// The non-RT half of one hosted actuator: its state machine, command rights, tuning in
// force, setpoint watchdog and the bookkeeping behind Status. It turns each request from the
// network into a decision (and the reply to publish), and drives the RT half (Actuator)
// only through its mailboxes, with values already validated.
//
// DDS-free: the Service reads the topics, hands samples here and writes what comes back.
// Not RT: runs on the service's DDS thread (replies carry std::string reasons).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "actuator.hpp"
#include "command_gate.hpp"
#include "isa/idl/types.hpp"
#include "isa/loop/command_sender.hpp"
#include "isa/service/state_machine.hpp"
#include "tuning.hpp"

namespace isa::daemon {

// A MotionResult and the storage its sweep sequence points into.
struct MotionReply {
  isa_v2_MotionResult message{};
  std::vector<isa_v2_SweepPoint> sweep;

  // The message, its sequence pointing at `sweep` (valid while this reply lives).
  const isa_v2_MotionResult& bind();
};

class ActuatorSupervisor {
 public:
  explicit ActuatorSupervisor(Actuator& actuator);

  // ---- requests (each returns what to publish) ----
  isa_v2_StateCommandResult on_state_command(const isa_v2_StateCommand& command);
  isa_v2_TuningResult on_tuning(const isa_v2_TuningRequest& request);
  // `instance`: the request's DDS instance handle (its loss releases the claim).
  isa_v2_OwnershipStatus on_ownership(const isa_v2_OwnershipRequest& request,
                                      std::uint64_t instance);
  // A claim instance is no longer alive; the new OwnershipStatus if that freed the actuator.
  std::optional<isa_v2_OwnershipStatus> on_instance_lost(std::uint64_t instance);
  // Validates and forwards a setpoint; the rejection reason (for the log, and counted in
  // Status) or nothing. Stale or repeated sequence numbers are dropped silently (isa.idl).
  std::optional<std::string> on_setpoint(const isa_v2_Setpoint& setpoint);
  // ACCEPTED (handed to the RT side) or REJECTED_* with the reason; the end of an accepted
  // motion (COMPLETED / ABORTED) comes later through take_motion_results().
  MotionReply on_motion(const isa_v2_MotionCommand& command);
  // An all-stop (any client, no claim, never refused for ownership or a conflict: an
  // emergency stop must always act): ACTIVE and STOPPING go through QUICK_STOP to HOLD at the
  // quick-stop deceleration, HOLD, DISABLED and FAULT stay. The transition reason names the
  // sender. Always ACCEPTED.
  isa_v2_AllStopResult on_all_stop(const isa_v2_AllStop& stop);
  // Motion results that poll() collected from the RT side since the last call.
  std::vector<MotionReply> take_motion_results();

  // ---- internal events, called on every pass of the service's command loop ----
  // The setpoint watchdog, STOPPING's completion, faults reported by the RT side.
  void poll();
  // The transition that shut-down needs (disable).
  void handle(service::Event event);
  // The backend's lifecycle at start-up (Actuator::start_backend()): "" is init complete (to
  // DISABLED), an error a backend-link fault naming it (to FAULT).
  void backend_started(const std::string& error);
  // Another service publishes this actuator id (nullopt: none, or no longer). On a change:
  // logged, the command gate suspended or resumed, Status.conflict set, and a running
  // motion decelerated to HOLD.
  void set_conflict(const std::optional<std::string>& other);

  // ---- what Status and OwnershipStatus publish ----
  void fill_status(isa_v2_Status& status) const;
  isa_v2_OwnershipStatus ownership_status() const;
  // Set by every transition and ownership change; cleared by take_status_changed().
  bool take_status_changed();

  service::State state() const { return machine_.state(); }
  const ActiveTuning& tuning() const { return tuning_; }
  std::uint32_t id() const { return actuator_.config().id; }

 private:
  // `detail`: said after the transition's reason in Status (e.g. who sent an all-stop); a
  // STOPPING's detail stays with the HOLD it ends in.
  void apply(const service::Transition& transition, const std::string& detail = {});
  void collect_motion_updates();
  std::optional<std::string> check_setpoint(const isa_v2_Setpoint& setpoint);

  Actuator& actuator_;
  loop::CommandSender sender_;  // into the actuator's RT inbox, in order
  service::StateMachine machine_;
  CommandGate gate_;
  ActiveTuning tuning_;
  motion::MotionBounds motion_bounds_;
  std::uint64_t epoch_ = 0;
  std::int64_t transition_time_ns_ = 0;
  std::string fault_detail_;  // the RT side's text of the first fault, for Status
  std::string transition_detail_, stop_detail_;  // see apply()
  double stop_deceleration_m_s2_ = 0.0;          // of the STOPPING in progress
  bool status_changed_ = true;
  // Watchdog: armed by the first setpoint of an ACTIVE epoch.
  std::int64_t last_setpoint_ns_ = 0;
  bool watchdog_armed_ = false;
  // Refused setpoints, for Status.
  std::uint64_t rejected_setpoints_ = 0;
  std::uint64_t last_rejected_setpoint_client_ = 0;
  std::string last_setpoint_rejection_;
  std::uint64_t rt_refused_setpoints_ = 0;  // the RT side's count, from its feedback
  supervision::LinkCheck::Counts link_;     // the backend's frames, from the feedback
  std::int64_t frame_age_max_ns_ = 0;
  // Motions handed to the RT side and not yet ended: tag -> who asked.
  struct PendingMotion {
    std::uint64_t tag, client_id, request_id;
  };
  std::vector<PendingMotion> pending_motions_;
  std::uint64_t motion_tag_ = 0;
  std::vector<MotionReply> motion_results_;
  // The last ownership request handled, for OwnershipStatus.
  std::uint64_t last_ownership_client_ = 0;
  std::uint64_t last_ownership_request_ = 0;
  Verdict last_ownership_verdict_;
};

}  // namespace isa::daemon
