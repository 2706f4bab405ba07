#include "output.hpp"

#include <cstdio>
#include <numbers>

#include "isa/client/text.hpp"

namespace isactl {

namespace {

using isa::client::ActuatorInfo;
using isa::client::text_of;
using isa::client::to_text;

std::string format(const char* pattern, auto... values) {
  char text[256];
  std::snprintf(text, sizeof text, pattern, values...);
  return text;
}

std::uint64_t owner_id_of(const ActuatorInfo& info) {
  return info.ownership ? info.ownership->owner_client_id : info.status.owner_client_id;
}

JsonObject tuning_json(const isa_v2_Status& s) {
  JsonObject smc;
  smc.number("lambda_rad_s", s.smc.lambda_rad_s)
      .number("eta_m_s3", s.smc.eta_m_s3)
      .number("gain_bound", s.smc.gain_bound)
      .number("g_factor", s.smc.g_factor);
  JsonObject linear;
  linear.number("damping_ratio", s.linear.damping_ratio)
      .number("phase_margin_rad", s.linear.phase_margin_rad)
      .boolean("dual_gain_compensation", s.linear.dual_gain_compensation);
  JsonObject tuning;
  tuning.text("controller", to_text(s.controller_kind))
      .text("demand_source", to_text(s.demand_source))
      .raw("smc", smc.str())
      .raw("linear", linear.str());
  return tuning;
}

JsonObject loop_json(const isa_v2_LoopStatistics& l) {
  JsonObject loop;
  loop.integer("period_ns", l.period_ns)
      .unsigned_integer("cycles", l.cycles)
      .integer("wakeup_latency_p50_ns", l.wakeup_latency_p50_ns)
      .integer("wakeup_latency_p99_ns", l.wakeup_latency_p99_ns)
      .integer("wakeup_latency_max_ns", l.wakeup_latency_max_ns)
      .integer("execution_time_p50_ns", l.execution_time_p50_ns)
      .integer("execution_time_p99_ns", l.execution_time_p99_ns)
      .integer("execution_time_max_ns", l.execution_time_max_ns)
      .unsigned_integer("late_cycles", l.late_cycles)
      .unsigned_integer("telemetry_drops", l.telemetry_drops);
  return loop;
}

JsonObject summary_json(const ActuatorInfo& info) {
  const isa_v2_Status& s = info.status;
  JsonObject o;
  o.unsigned_integer("actuator_id", s.actuator_id)
      .text("name", text_of(s.actuator_name))
      .text("state", to_text(s.state))
      .unsigned_integer("owner_client_id", owner_id_of(info))
      .text("owner", owner_of(info))
      .text("active_faults", isa::client::fault_text(s.active_faults))
      .text("latched_faults", isa::client::fault_text(s.latched_faults));
  return o;
}

}  // namespace

std::string owner_of(const ActuatorInfo& info) {
  if (owner_id_of(info) == 0) return "nobody";
  const std::string name =
      info.ownership ? text_of(info.ownership->owner_name) : text_of(info.status.owner_name);
  return name.empty() ? format("client %016llx", static_cast<unsigned long long>(owner_id_of(info)))
                      : name;
}

std::string list_text(const std::vector<ActuatorInfo>& actuators) {
  std::string out = format("%-6s %-16s %-10s %-24s %s\n", "id", "name", "state", "owner", "faults");
  for (const ActuatorInfo& info : actuators) {
    const isa_v2_Status& s = info.status;
    // A latched fault whose cause has gone still keeps the actuator in FAULT: show it.
    std::string faults = isa::client::fault_text(s.active_faults);
    if (s.latched_faults != s.active_faults)
      faults += " (latched " + isa::client::fault_text(s.latched_faults) + ")";
    out += format("%-6u %-16s %-10s %-24s %s\n", s.actuator_id, text_of(s.actuator_name).c_str(),
                  to_text(s.state).c_str(), owner_of(info).c_str(), faults.c_str());
  }
  return out;
}

std::string list_json(const std::vector<ActuatorInfo>& actuators) {
  std::vector<std::string> elements;
  for (const ActuatorInfo& info : actuators) elements.push_back(summary_json(info).str());
  return json_array(elements);
}

std::string status_text(const ActuatorInfo& info) {
  const isa_v2_Status& s = info.status;
  const isa_v2_LoopStatistics& l = s.loop;
  std::string out;
  out += format("actuator %u (%s), %s backend\n", s.actuator_id, text_of(s.actuator_name).c_str(),
                to_text(s.backend).c_str());
  out += format("  state       %s (from %s: %s)\n", to_text(s.state).c_str(),
                to_text(s.previous_state).c_str(), text_of(s.transition_reason).c_str());
  out += format("  faults      active %s, latched %s\n",
                isa::client::fault_text(s.active_faults).c_str(),
                isa::client::fault_text(s.latched_faults).c_str());
  out += format("  owner       %s\n", owner_of(info).c_str());
  if (s.rejected_setpoints > 0) {
    out += format("  setpoints   %llu rejected, the last from client %llu: %s\n",
                  static_cast<unsigned long long>(s.rejected_setpoints),
                  static_cast<unsigned long long>(s.last_rejected_setpoint_client_id),
                  text_of(s.last_setpoint_rejection).c_str());
  }
  out += format("  controller  %s, demand %s\n", to_text(s.controller_kind).c_str(),
                to_text(s.demand_source).c_str());
  out += format("  smc         lambda %.4g rad/s (%.4g Hz), eta %.4g m/s^3, B %.4g, G %.4g\n",
                s.smc.lambda_rad_s, s.smc.lambda_rad_s / (2.0 * std::numbers::pi), s.smc.eta_m_s3,
                s.smc.gain_bound, s.smc.g_factor);
  out += format("  linear      damping %.3g, phase margin %.3g deg, dual gain %s\n",
                s.linear.damping_ratio, s.linear.phase_margin_rad * 180.0 / std::numbers::pi,
                s.linear.dual_gain_compensation ? "on" : "off");
  out += format(
      "  loop        period %lld ns, %llu cycles, wake-up p50/p99/max %lld/%lld/%lld us, "
      "exec p50/p99/max %lld/%lld/%lld us, %llu late, %llu telemetry drops\n",
      static_cast<long long>(l.period_ns), static_cast<unsigned long long>(l.cycles),
      static_cast<long long>(l.wakeup_latency_p50_ns / 1000),
      static_cast<long long>(l.wakeup_latency_p99_ns / 1000),
      static_cast<long long>(l.wakeup_latency_max_ns / 1000),
      static_cast<long long>(l.execution_time_p50_ns / 1000),
      static_cast<long long>(l.execution_time_p99_ns / 1000),
      static_cast<long long>(l.execution_time_max_ns / 1000),
      static_cast<unsigned long long>(l.late_cycles),
      static_cast<unsigned long long>(l.telemetry_drops));
  out += format("  service     %s (%s), plant %s\n", text_of(s.service_version).c_str(),
                text_of(s.git_revision).c_str(), text_of(s.plant_parameter_file).c_str());
  return out;
}

std::string status_json(const ActuatorInfo& info) {
  const isa_v2_Status& s = info.status;
  JsonObject o = summary_json(info);
  o.text("previous_state", to_text(s.previous_state))
      .integer("transition_time_ns", s.transition_time_ns)
      .text("transition_reason", text_of(s.transition_reason))
      .unsigned_integer("active_fault_bits", s.active_faults)
      .unsigned_integer("latched_fault_bits", s.latched_faults)
      .unsigned_integer("rejected_setpoints", s.rejected_setpoints)
      .text("last_setpoint_rejection", text_of(s.last_setpoint_rejection))
      .text("backend", to_text(s.backend))
      .raw("tuning", tuning_json(s).str())
      .raw("loop", loop_json(s.loop).str())
      .text("service_version", text_of(s.service_version))
      .text("git_revision", text_of(s.git_revision))
      .text("plant_parameter_file", text_of(s.plant_parameter_file))
      .integer("time_ns", s.time_ns);
  return o.str();
}

JsonObject result_json(const std::string& command, std::uint32_t actuator_id,
                       const isa::client::RequestResult& result) {
  JsonObject o;
  o.text("command", command)
      .unsigned_integer("actuator_id", actuator_id)
      .text("code", to_text(result.code))
      .text("reason", result.reason);
  return o;
}

std::string result_text(const std::string& command, const isa::client::RequestResult& result) {
  std::string text = command + ": " + to_text(result.code);
  if (!result.reason.empty()) text += ": " + result.reason;
  return text;
}

}  // namespace isactl
