#include "actuator_supervisor.hpp"

#include <spdlog/spdlog.h>
#include <time.h>

#include <cmath>
#include <cstring>
#include <string_view>

#include "isa/config/field_visitor.hpp"

namespace isa::daemon {

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

namespace {

template <std::size_t N>
void copy_text(char (&out)[N], std::string_view text) {
  const std::size_t n = std::min(text.size(), N - 1);
  std::memcpy(out, text.data(), n);
  out[n] = '\0';
}

isa_v1_ActuatorState to_idl(service::State state) {
  return static_cast<isa_v1_ActuatorState>(state);
}

ActiveTuning initial_tuning(const Actuator& actuator) {
  const service::InitialTuning& t = actuator.config().tuning;
  return {t.controller, t.demand_source, t.smc, t.linear,
          control::design_linear_controller(actuator.model(), t.linear)};
}

}  // namespace

ActuatorSupervisor::ActuatorSupervisor(Actuator& actuator)
    : actuator_(actuator), tuning_(initial_tuning(actuator)) {}

Verdict ActuatorSupervisor::admit(std::uint64_t client_id, RequestTopic topic,
                                  std::uint64_t request_id) {
  return gate_.admit(client_id, topic, request_id);
}

void ActuatorSupervisor::apply(const service::Transition& t) {
  if (!t.changed()) return;
  ++epoch_;
  previous_state_ = t.from;
  transition_time_ns_ = monotonic_ns();
  transition_reason_ = t.reason;
  status_changed_ = true;
  watchdog_armed_ = false;
  const service::Supervision& s = actuator_.config().supervision;
  const double decel = t.event == service::Event::kQuickStop ? s.quick_stop_deceleration_m_s2
                                                             : s.stop_deceleration_m_s2;
  actuator_.mode_in.write(ModeCommand{t.to, epoch_, decel});
  spdlog::info("actuator {} ({}): {} -> {} ({})", id(), actuator_.config().name,
               service::to_string(t.from), service::to_string(t.to), service::to_string(t.reason));
}

void ActuatorSupervisor::handle(service::Event event) {
  apply(machine_.handle(event));
}

isa_v1_StateCommandResult ActuatorSupervisor::on_state_command(const isa_v1_StateCommand& command) {
  isa_v1_StateCommandResult r{};
  r.actuator_id = command.actuator_id;
  r.client_id = command.client_id;
  r.request_id = command.request_id;
  r.state_before = r.state_after = to_idl(machine_.state());
  const auto kind = static_cast<unsigned>(command.command);
  if (kind >= service::kCommandCount) {
    r.code = isa_v1_RESULT_REJECTED_INVALID;
    copy_text(r.reason, "command = " + std::to_string(kind) + " is not a StateCommandKind [0, " +
                            std::to_string(service::kCommandCount - 1) + "]");
    return r;
  }
  const Verdict verdict = admit(command.client_id, RequestTopic::kState, command.request_id);
  if (!verdict.accepted()) {
    r.code = verdict.code;
    copy_text(r.reason, verdict.reason);
    return r;
  }
  const service::Transition t = machine_.command(static_cast<service::Command>(kind));
  r.code = t.rejected() ? isa_v1_RESULT_REJECTED_STATE : isa_v1_RESULT_ACCEPTED;
  r.state_after = to_idl(t.rejected() ? t.from : t.to);
  copy_text(r.reason, service::to_string(t.reason));
  apply(t);
  return r;
}

isa_v1_TuningResult ActuatorSupervisor::on_tuning(const isa_v1_TuningRequest& request) {
  isa_v1_TuningResult r{};
  r.actuator_id = request.actuator_id;
  r.client_id = request.client_id;
  r.request_id = request.request_id;
  Verdict verdict = admit(request.client_id, RequestTopic::kTuning, request.request_id);
  if (verdict.accepted()) {
    TuningDecision decision = decide_tuning(request, tuning_, machine_.state(), actuator_.model());
    verdict = std::move(decision.verdict);
    if (verdict.accepted()) {
      tuning_ = decision.tuning;
      actuator_.tuning_in.write(TuningCommand{tuning_, ++tuning_serial_});
      status_changed_ = true;
    }
  }
  r.code = verdict.code;
  copy_text(r.reason, verdict.reason);
  return r;
}

isa_v1_OwnershipStatus ActuatorSupervisor::on_ownership(const isa_v1_OwnershipRequest& request,
                                                        std::uint64_t instance) {
  const std::uint64_t owner_before = gate_.owner();
  switch (request.action) {
    case isa_v1_OWNERSHIP_CLAIM:
      last_ownership_verdict_ = gate_.claim(request.client_id, request.client_name, instance);
      break;
    case isa_v1_OWNERSHIP_RELEASE:
      last_ownership_verdict_ = gate_.release(request.client_id);
      break;
    default:
      last_ownership_verdict_ = {isa_v1_RESULT_REJECTED_INVALID,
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

std::optional<isa_v1_OwnershipStatus> ActuatorSupervisor::on_instance_lost(std::uint64_t instance) {
  const std::uint64_t owner = gate_.owner();
  if (!gate_.instance_lost(instance)) return std::nullopt;
  last_ownership_client_ = owner;
  last_ownership_request_ = 0;
  last_ownership_verdict_ = {isa_v1_RESULT_ACCEPTED,
                             "owner gone (released, disposed or liveliness lost)"};
  spdlog::warn("actuator {}: owner client {} gone: command rights free", id(), owner);
  status_changed_ = true;
  apply(machine_.handle(service::Event::kOwnerLost));
  return ownership_status();
}

std::optional<std::string> ActuatorSupervisor::on_setpoint(const isa_v1_Setpoint& sp) {
  const service::SoftLimits& limits = actuator_.config().soft_limits;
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
  const Verdict verdict = admit(sp.client_id, RequestTopic::kSetpoint, sp.sequence_number);
  if (verdict.code == isa_v1_RESULT_REJECTED_DUPLICATE) return std::nullopt;
  if (!verdict.accepted()) return verdict.reason;
  if (!service::tracking(machine_.state())) {
    return "the actuator is " + std::string(service::to_string(machine_.state())) +
           ": setpoints are followed in ACTIVE";
  }
  last_setpoint_ns_ = monotonic_ns();
  watchdog_armed_ = true;
  setpoint_sequence_ = sp.sequence_number;
  actuator_.setpoint_in.write(SetpointCommand{sp.position_m, epoch_, true});
  return std::nullopt;
}

void ActuatorSupervisor::poll() {
  const RtFeedback& fb = actuator_.feedback_out.read();
  const service::FaultSet known = machine_.active_faults();
  const service::FaultSet appeared = fb.active_faults & ~known;
  const service::FaultSet gone = known & ~fb.active_faults;
  if (appeared != 0) {
    for (int b = 0; b < service::kFaultCount; ++b) {
      const auto fault = static_cast<service::Fault>(1u << b);
      if ((appeared & service::bit(fault)) != 0)
        spdlog::error("actuator {}: fault {}", id(), service::fault_name(fault));
    }
    apply(machine_.handle(service::Event::kFaultDetected, appeared));
    status_changed_ = true;
  }
  if (gone != 0) {
    machine_.handle(service::Event::kFaultCleared, gone);
    status_changed_ = true;
  }
  const service::State state = machine_.state();
  if (state == service::State::kActive && watchdog_armed_ &&
      monotonic_ns() - last_setpoint_ns_ >
          std::llround(actuator_.config().supervision.setpoint_timeout_s * 1e9)) {
    apply(machine_.handle(service::Event::kSetpointTimeout));
  }
  if (state == service::State::kStopping && fb.epoch == epoch_ && fb.at_rest) {
    apply(machine_.handle(service::Event::kStopComplete));
  }
}

void ActuatorSupervisor::fill_status(isa_v1_Status& st) const {
  const service::ActuatorConfig& c = actuator_.config();
  st.actuator_id = c.id;
  copy_text(st.actuator_name, c.name);
  st.time_ns = monotonic_ns();
  st.state = to_idl(machine_.state());
  st.previous_state = to_idl(previous_state_);
  st.transition_time_ns = transition_time_ns_;
  copy_text(st.transition_reason, service::to_string(transition_reason_));
  st.active_faults = machine_.active_faults();
  st.latched_faults = machine_.latched_faults();
  st.owner_client_id = gate_.owner();
  copy_text(st.owner_name, gate_.owner_name());
  st.controller_kind = static_cast<isa_v1_ControllerKind>(tuning_.controller);
  st.demand_source = static_cast<isa_v1_DemandSource>(tuning_.demand_source);
  to_idl(tuning_.smc, st.smc);
  to_idl(tuning_.linear, st.linear);
  st.backend = static_cast<isa_v1_BackendKind>(c.backend);
  copy_text(st.service_version, ISA_VERSION);
  copy_text(st.git_revision, ISA_GIT_REVISION);
  copy_text(st.plant_parameter_file, c.plant_parameter_file);
}

isa_v1_OwnershipStatus ActuatorSupervisor::ownership_status() const {
  isa_v1_OwnershipStatus s{};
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
