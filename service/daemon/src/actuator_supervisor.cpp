#include "actuator_supervisor.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string_view>
#include <utility>

#include "isa/config/field_visitor.hpp"
#include "isa/idl/bounded_text.hpp"
#include "isa/rt/clock.hpp"

namespace isa::daemon {

namespace {

// A setpoint's time_ns must be 0 or this close to the service's clock.
constexpr std::int64_t kSetpointTimeWindow_ns = 10'000'000'000;

using idl::copy_text;
using rt::monotonic_now_ns;

// The numbering is checked next to the Telemetry's conversion (telemetry_message.cpp).
isa_v2_ActuatorState to_idl(service::State state) {
  return static_cast<isa_v2_ActuatorState>(state);
}

// State commands, motion kinds and the backend kind cross the wire by static_cast below.
static_assert(static_cast<int>(service::Command::kEnable) == isa_v2_STATE_COMMAND_ENABLE);
static_assert(static_cast<int>(service::Command::kHold) == isa_v2_STATE_COMMAND_HOLD);
static_assert(static_cast<int>(service::Command::kActivate) == isa_v2_STATE_COMMAND_ACTIVATE);
static_assert(static_cast<int>(service::Command::kDisable) == isa_v2_STATE_COMMAND_DISABLE);
static_assert(static_cast<int>(service::Command::kQuickStop) == isa_v2_STATE_COMMAND_QUICK_STOP);
static_assert(static_cast<int>(service::Command::kReset) == isa_v2_STATE_COMMAND_RESET);
static_assert(service::kCommandCount == isa_v2_STATE_COMMAND_RESET + 1);
static_assert(static_cast<int>(motion::MotionKind::kMoveTo) == isa_v2_MOTION_MOVE_TO);
static_assert(static_cast<int>(motion::MotionKind::kStep) == isa_v2_MOTION_STEP);
static_assert(static_cast<int>(motion::MotionKind::kSine) == isa_v2_MOTION_SINE);
static_assert(static_cast<int>(motion::MotionKind::kSweep) == isa_v2_MOTION_SWEEP);
static_assert(static_cast<int>(motion::MotionKind::kStop) == isa_v2_MOTION_STOP);
static_assert(motion::kMotionKindCount == isa_v2_MOTION_STOP + 1);
static_assert(motion::kMaxSweepPoints == isa_v2_MAX_SWEEP_POINTS);
static_assert(static_cast<int>(service::BackendKind::kSimulated) == isa_v2_BACKEND_SIMULATED);
static_assert(static_cast<int>(service::BackendKind::kHardware) == isa_v2_BACKEND_HARDWARE);

ActiveTuning initial_tuning(const Actuator& actuator) {
  const service::InitialTuning& t = actuator.config().tuning;
  return {t.controller, t.demand_source, t.smc, t.linear,
          control::design_linear_controller(actuator.model(), t.linear)};
}

motion::MotionBounds motion_bounds(const service::ActuatorConfig& config) {
  motion::MotionBounds bounds;
  bounds.min_position_m = config.soft_limits.min_position_m;
  bounds.max_position_m = config.soft_limits.max_position_m;
  return bounds;  // the generator's caps: its defaults, as the RT side uses them
}

}  // namespace

ActuatorSupervisor::ActuatorSupervisor(Actuator& actuator)
    : actuator_(actuator),
      sender_(actuator.inbox()),
      tuning_(initial_tuning(actuator)),
      motion_bounds_(motion_bounds(actuator.config())) {}

void ActuatorSupervisor::apply(const service::Transition& t, const std::string& detail) {
  if (!t.changed()) return;
  ++epoch_;
  transition_time_ns_ = monotonic_now_ns();
  status_changed_ = true;
  watchdog_armed_ = false;
  transition_detail_ = t.reason == service::Reason::kStopComplete ? stop_detail_ : detail;
  if (t.to == service::State::kStopping) stop_detail_ = detail;
  const supervision::SupervisionLimits& s = actuator_.config().supervision;
  const double decel = t.event == service::Event::kQuickStop ? s.quick_stop_deceleration_m_s2
                                                             : s.stop_deceleration_m_s2;
  stop_deceleration_m_s2_ = decel;
  sender_.send(loop::ModeCommand{t.to, epoch_, decel});
  spdlog::info("actuator {} ({}): {} -> {} ({}{}{})", id(), actuator_.config().name,
               service::to_string(t.from), service::to_string(t.to), service::to_string(t.reason),
               transition_detail_.empty() ? "" : ": ", transition_detail_);
}

isa_v2_AllStopResult ActuatorSupervisor::on_all_stop(const isa_v2_AllStop& stop) {
  isa_v2_AllStopResult r{};
  r.actuator_id = id();
  r.client_id = stop.client_id;
  r.request_id = stop.request_id;
  r.code = isa_v2_RESULT_ACCEPTED;
  r.state_before = to_idl(machine_.state());
  const std::string sender = "all-stop from " +
                             (stop.client_name[0] != '\0' ? std::string(stop.client_name)
                                                          : std::string("an unnamed client")) +
                             " (client " + std::to_string(stop.client_id) + ")";
  const double quick = actuator_.config().supervision.quick_stop_deceleration_m_s2;
  std::string outcome;
  if (machine_.state() == service::State::kStopping) {
    // Already braking, maybe gentler (a hold): brake at the quick-stop rate from here on.
    if (stop_deceleration_m_s2_ < quick) {
      ++epoch_;
      stop_deceleration_m_s2_ = quick;
      sender_.send(loop::ModeCommand{service::State::kStopping, epoch_, quick});
    }
    stop_detail_ = transition_detail_ = sender;
    status_changed_ = true;
    outcome = "already stopping: now at the quick-stop deceleration";
    spdlog::warn("actuator {}: {}: {}", id(), sender, outcome);
  } else {
    const service::Transition t = machine_.handle(service::Event::kQuickStop);
    apply(t, sender);
    outcome = t.changed() ? std::string(service::to_string(t.reason))
                          : "stays " + std::string(service::to_string(t.from)) + " (" +
                                std::string(service::to_string(t.reason)) + ")";
    if (!t.changed()) spdlog::info("actuator {}: {}: {}", id(), sender, outcome);
  }
  r.state_after = to_idl(machine_.state());
  copy_text(r.reason, outcome + "; " + sender);
  return r;
}

void ActuatorSupervisor::set_conflict(const std::optional<std::string>& other) {
  if (other.value_or("") == gate_.conflict()) return;
  gate_.set_conflict(other, id());
  status_changed_ = true;
  if (!other) {
    spdlog::warn("actuator {}: id conflict ended: commands accepted again", id());
    return;
  }
  spdlog::error("actuator {}: id conflict: {}; its commands are refused", id(), *other);
  // Two services moving on one id's commands: bring the motion to rest here.
  if (machine_.state() == service::State::kActive)
    apply(machine_.handle(service::Event::kHold), "actuator id conflict with " + *other);
}

void ActuatorSupervisor::handle(service::Event event) {
  apply(machine_.handle(event));
}

void ActuatorSupervisor::backend_started(const std::string& error) {
  if (error.empty()) {
    apply(machine_.handle(service::Event::kInitComplete));
    return;
  }
  fault_detail_ = "backend did not start: " + error;
  spdlog::error("actuator {}: {}", id(), fault_detail_);
  apply(machine_.handle(service::Event::kFaultDetected, service::bit(service::Fault::kBackendLink)),
        fault_detail_);
}

isa_v2_StateCommandResult ActuatorSupervisor::on_state_command(const isa_v2_StateCommand& command) {
  isa_v2_StateCommandResult r{};
  r.actuator_id = command.actuator_id;
  r.client_id = command.client_id;
  r.request_id = command.request_id;
  r.state_before = r.state_after = to_idl(machine_.state());
  const auto kind = static_cast<unsigned>(command.command);
  if (kind >= service::kCommandCount) {
    r.code = isa_v2_RESULT_REJECTED_INVALID;
    copy_text(r.reason, "command = " + std::to_string(kind) + " is not a StateCommandKind [0, " +
                            std::to_string(service::kCommandCount - 1) + "]");
    return r;
  }
  const Verdict verdict = gate_.admit(command.client_id, RequestTopic::kState, command.request_id);
  if (!verdict.accepted()) {
    r.code = verdict.code;
    copy_text(r.reason, verdict.reason);
    return r;
  }
  const service::Transition t = machine_.command(static_cast<service::Command>(kind));
  r.code = t.rejected() ? isa_v2_RESULT_REJECTED_STATE : isa_v2_RESULT_ACCEPTED;
  r.state_after = to_idl(t.rejected() ? t.from : t.to);
  copy_text(r.reason, service::to_string(t.reason));
  apply(t);
  return r;
}

isa_v2_TuningResult ActuatorSupervisor::on_tuning(const isa_v2_TuningRequest& request) {
  isa_v2_TuningResult r{};
  r.actuator_id = request.actuator_id;
  r.client_id = request.client_id;
  r.request_id = request.request_id;
  Verdict verdict = gate_.admit(request.client_id, RequestTopic::kTuning, request.request_id);
  if (verdict.accepted()) {
    TuningDecision decision = decide_tuning(request, tuning_, machine_.state(), actuator_.model(),
                                            actuator_.config().tuning.lambda_max_rad_s);
    verdict = std::move(decision.verdict);
    if (verdict.accepted()) {
      tuning_ = decision.tuning;
      sender_.send(loop::TuningCommand{tuning_});
      status_changed_ = true;
    }
  }
  r.code = verdict.code;
  copy_text(r.reason, verdict.reason);
  return r;
}

isa_v2_OwnershipStatus ActuatorSupervisor::on_ownership(const isa_v2_OwnershipRequest& request,
                                                        std::uint64_t instance) {
  const std::uint64_t owner_before = gate_.owner();
  switch (request.action) {
    case isa_v2_OWNERSHIP_CLAIM:
      last_ownership_verdict_ = gate_.claim(request.client_id, request.client_name, instance);
      break;
    case isa_v2_OWNERSHIP_RELEASE:
      last_ownership_verdict_ = gate_.release(request.client_id);
      break;
    default:
      last_ownership_verdict_ = {isa_v2_RESULT_REJECTED_INVALID,
                                 "action = " + std::to_string(static_cast<int>(request.action)) +
                                     " is not an OwnershipAction [0, 1]"};
  }
  last_ownership_client_ = request.client_id;
  last_ownership_request_ = request.request_id;
  if (gate_.owner() != owner_before) {
    status_changed_ = true;
    spdlog::info("actuator {}: {}", id(), last_ownership_verdict_.reason);
    if (owner_before != 0) apply(machine_.handle(service::Event::kOwnerLost));
  }
  return ownership_status();
}

std::optional<isa_v2_OwnershipStatus> ActuatorSupervisor::on_instance_lost(std::uint64_t instance) {
  const std::uint64_t owner = gate_.owner();
  if (!gate_.instance_lost(instance)) return std::nullopt;
  last_ownership_client_ = owner;
  last_ownership_request_ = 0;
  last_ownership_verdict_ = {isa_v2_RESULT_ACCEPTED,
                             "owner gone (released, disposed or liveliness lost)"};
  spdlog::warn("actuator {}: owner client {} gone: command rights free", id(), owner);
  status_changed_ = true;
  apply(machine_.handle(service::Event::kOwnerLost));
  return ownership_status();
}

std::optional<std::string> ActuatorSupervisor::on_setpoint(const isa_v2_Setpoint& sp) {
  std::optional<std::string> rejected = check_setpoint(sp);
  if (rejected) {
    ++rejected_setpoints_;
    last_rejected_setpoint_client_ = sp.client_id;
    // A flood of the same rejection changes Status once; the 2 Hz Status carries the count.
    if (*rejected != last_setpoint_rejection_) status_changed_ = true;
    last_setpoint_rejection_ = *rejected;
  }
  return rejected;
}

std::optional<std::string> ActuatorSupervisor::check_setpoint(const isa_v2_Setpoint& sp) {
  const motion::SoftLimits& limits = actuator_.config().soft_limits;
  if (!std::isfinite(sp.position_m) || sp.position_m < limits.min_position_m ||
      sp.position_m > limits.max_position_m) {
    return config::out_of_range("position_m", sp.position_m,
                                {limits.min_position_m, limits.max_position_m}) +
           " (soft limits)";
  }
  if (sp.has_feed_forward &&
      (!std::isfinite(sp.velocity_m_s) || !std::isfinite(sp.acceleration_m_s2))) {
    return "feed-forward velocity_m_s / acceleration_m_s2 is not finite";
  }
  const Verdict verdict = gate_.admit(sp.client_id, RequestTopic::kSetpoint, sp.sequence_number);
  if (verdict.code == isa_v2_RESULT_REJECTED_DUPLICATE) return std::nullopt;
  if (!verdict.accepted()) return verdict.reason;
  if (!service::tracking(machine_.state())) {
    return "the actuator is " + std::string(service::to_string(machine_.state())) +
           ": setpoints are followed in ACTIVE";
  }
  if (!pending_motions_.empty()) {
    // The rule (issue 10 item 3): a motion command owns the demand until it ends; a setpoint
    // meanwhile is refused here, so it neither arms the watchdog nor reaches the RT side.
    const PendingMotion& m = pending_motions_.front();
    return "a motion command (request " + std::to_string(m.request_id) + " of client " +
           std::to_string(m.client_id) + ") runs: setpoints are refused until it ends";
  }
  const std::int64_t now = monotonic_now_ns();
  if (sp.time_ns != 0 && std::llabs(sp.time_ns - now) > kSetpointTimeWindow_ns) {
    return "time_ns = " + std::to_string(sp.time_ns) + " is more than 10 s from the service's " +
           "clock (now " + std::to_string(now) + "); 0 means now";
  }
  const motion::TimedSetpoint timed{sp.time_ns,      sp.position_m,        sp.has_feed_forward,
                                    sp.velocity_m_s, sp.acceleration_m_s2, sp.use_generator};
  // No room in the inbox (the RT side is far behind): dropped and counted, in Status.
  if (!sender_.send_setpoint(loop::SetpointCommand{timed, now})) return std::nullopt;
  last_setpoint_ns_ = now;
  watchdog_armed_ = true;
  return std::nullopt;
}

const isa_v2_MotionResult& MotionReply::bind() {
  message.sweep._buffer = sweep.empty() ? nullptr : sweep.data();
  message.sweep._length = static_cast<std::uint32_t>(sweep.size());
  message.sweep._maximum = message.sweep._length;
  message.sweep._release = false;
  return message;
}

MotionReply ActuatorSupervisor::on_motion(const isa_v2_MotionCommand& c) {
  MotionReply reply;
  isa_v2_MotionResult& r = reply.message;
  r.actuator_id = c.actuator_id;
  r.client_id = c.client_id;
  r.request_id = c.request_id;
  const Verdict verdict = gate_.admit(c.client_id, RequestTopic::kMotion, c.request_id);
  if (!verdict.accepted()) {
    r.code = verdict.code;
    copy_text(r.reason, verdict.reason);
    return reply;
  }
  if (!service::tracking(machine_.state())) {
    r.code = isa_v2_RESULT_REJECTED_STATE;
    copy_text(r.reason, "motion commands run in ACTIVE; the actuator is " +
                            std::string(service::to_string(machine_.state())));
    return reply;
  }
  const motion::MotionSpec spec{static_cast<motion::MotionKind>(c.kind),
                                c.start_time_ns,
                                c.target_position_m,
                                c.max_velocity_m_s,
                                c.max_acceleration_m_s2,
                                c.max_jerk_m_s3,
                                c.centre_position_m,
                                c.amplitude_m,
                                c.frequency_Hz,
                                c.duration_s,
                                c.start_frequency_Hz,
                                c.stop_frequency_Hz,
                                c.frequency_count,
                                c.settle_cycles,
                                c.measure_cycles};
  if (const std::optional<std::string> problem = motion::validate(spec, motion_bounds_)) {
    r.code = isa_v2_RESULT_REJECTED_INVALID;
    copy_text(r.reason, *problem);
    return reply;
  }
  const std::uint64_t tag = ++motion_tag_;
  sender_.send(loop::MotionCommand{spec, tag});
  pending_motions_.push_back({tag, c.client_id, c.request_id});
  watchdog_armed_ = false;  // the service generates the demand now, not a stream
  r.code = isa_v2_RESULT_ACCEPTED;
  copy_text(r.reason, "motion queued");
  return reply;
}

void ActuatorSupervisor::collect_motion_updates() {
  MotionUpdate update;
  while (actuator_.motion_out.try_pop(update)) {
    if (update.phase != motion::MotionPhase::kCompleted &&
        update.phase != motion::MotionPhase::kAborted)
      continue;  // waiting, running: ACCEPTED was already sent
    const auto pending = std::find_if(pending_motions_.begin(), pending_motions_.end(),
                                      [&](const PendingMotion& p) { return p.tag == update.tag; });
    if (pending == pending_motions_.end()) continue;
    MotionReply reply;
    isa_v2_MotionResult& r = reply.message;
    r.actuator_id = id();
    r.client_id = pending->client_id;
    r.request_id = pending->request_id;
    r.code = update.phase == motion::MotionPhase::kCompleted ? isa_v2_RESULT_COMPLETED
                                                             : isa_v2_RESULT_ABORTED;
    copy_text(r.reason, update.reason);
    const SweepResult& sweep = actuator_.sweep_out.read();
    if (r.code == isa_v2_RESULT_COMPLETED && sweep.tag == update.tag) {
      for (std::uint32_t i = 0; i < sweep.count; ++i) {
        const motion::SweepPoint& p = sweep.points[i];
        reply.sweep.push_back({p.frequency_Hz, p.gain, p.phase_rad});
      }
    }
    pending_motions_.erase(pending);
    motion_results_.push_back(std::move(reply));
  }
}

std::vector<MotionReply> ActuatorSupervisor::take_motion_results() {
  return std::exchange(motion_results_, {});
}

void ActuatorSupervisor::poll() {
  sender_.flush();
  collect_motion_updates();
  const RtFeedback& fb = actuator_.feedback_out.read();
  rt_refused_setpoints_ = fb.rt_refused_setpoints;
  link_ = fb.link;
  frame_age_max_ns_ = fb.frame_age_max_ns;
  // A fault the RT side latched may be gone again by the time this runs (the feedback is a
  // 1 kHz latest value): its latched set tells, once it runs the current epoch (right after a
  // RESET its latched set is still the old one).
  const service::FaultSet detected =
      fb.active_faults | (fb.epoch == epoch_ ? fb.latched_faults : 0);
  const service::FaultSet appeared = detected & ~machine_.latched_faults();
  if (appeared != 0) {
    for (int b = 0; b < service::kFaultCount; ++b) {
      const auto fault = static_cast<service::Fault>(1u << b);
      if ((appeared & service::bit(fault)) != 0)
        spdlog::error("actuator {}: fault {}", id(), service::fault_name(fault));
    }
    fault_detail_ = fb.epoch == epoch_ ? fb.fault_reason.data() : "";
    if (!fault_detail_.empty()) spdlog::error("actuator {}: {}", id(), fault_detail_);
    apply(machine_.handle(service::Event::kFaultDetected, appeared));
    status_changed_ = true;
  }
  const service::FaultSet gone = machine_.active_faults() & ~fb.active_faults;
  if (gone != 0) {
    machine_.handle(service::Event::kFaultCleared, gone);
    status_changed_ = true;
  }
  const service::State state = machine_.state();
  if (state == service::State::kActive && watchdog_armed_ &&
      monotonic_now_ns() - last_setpoint_ns_ >
          std::llround(actuator_.config().supervision.setpoint_timeout_s * 1e9)) {
    apply(machine_.handle(service::Event::kSetpointTimeout));
  }
  if (state == service::State::kStopping && fb.epoch == epoch_ && fb.at_rest) {
    apply(machine_.handle(service::Event::kStopComplete));
  }
}

void ActuatorSupervisor::fill_status(isa_v2_Status& st) const {
  const service::ActuatorConfig& c = actuator_.config();
  st.actuator_id = c.id;
  copy_text(st.actuator_name, c.name);
  st.time_ns = monotonic_now_ns();
  st.state = to_idl(machine_.state());
  const service::Transition& last = machine_.last_transition();
  st.previous_state = to_idl(last.from);
  st.transition_time_ns = transition_time_ns_;
  std::string reason(service::to_string(last.reason));
  if (last.reason == service::Reason::kFaultDetected && !fault_detail_.empty())
    reason += " (" + fault_detail_ + ")";
  if (!transition_detail_.empty()) reason += " (" + transition_detail_ + ")";
  copy_text(st.transition_reason, reason);
  st.active_faults = machine_.active_faults();
  st.latched_faults = machine_.latched_faults();
  st.rejected_setpoints = rejected_setpoints_;
  st.last_rejected_setpoint_client_id = last_rejected_setpoint_client_;
  copy_text(st.last_setpoint_rejection, last_setpoint_rejection_);
  st.rt_refused_setpoints = rt_refused_setpoints_;
  st.backend_link.fresh_frames = link_.fresh;
  st.backend_link.stale_reads = link_.stale;
  st.backend_link.frames_lost = link_.frames_lost;
  st.backend_link.device_faults = link_.device_faults;
  st.backend_link.frame_age_max_ns = frame_age_max_ns_;
  st.dropped_setpoints = sender_.dropped_setpoints();
  st.owner_client_id = gate_.owner();
  copy_text(st.owner_name, gate_.owner_name());
  st.controller_kind = static_cast<isa_v2_ControllerKind>(tuning_.controller);
  st.demand_source = static_cast<isa_v2_DemandSource>(tuning_.demand_source);
  to_idl(tuning_.smc, st.smc);
  to_idl(tuning_.linear, st.linear);
  copy_text(st.tuning_warning, tuning_warning(tuning_, c.tuning.lambda_max_rad_s));
  st.backend = static_cast<isa_v2_BackendKind>(c.backend);
  copy_text(st.service_version, ISA_VERSION);
  copy_text(st.git_revision, ISA_GIT_REVISION);
  copy_text(st.plant_parameter_file, c.plant_parameter_file);
  copy_text(st.conflict, gate_.conflict());
}

isa_v2_OwnershipStatus ActuatorSupervisor::ownership_status() const {
  isa_v2_OwnershipStatus s{};
  s.actuator_id = id();
  s.owner_client_id = gate_.owner();
  copy_text(s.owner_name, gate_.owner_name());
  s.last_client_id = last_ownership_client_;
  s.last_request_id = last_ownership_request_;
  s.last_code = last_ownership_verdict_.code;
  copy_text(s.last_reason, last_ownership_verdict_.reason);
  return s;
}

bool ActuatorSupervisor::take_status_changed() {
  const bool changed = status_changed_;
  status_changed_ = false;
  return changed;
}

}  // namespace isa::daemon
