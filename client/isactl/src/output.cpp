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

Json tuning_json(const isa_v2_Status& s) {
  return {{"controller", to_text(s.controller_kind)},
          {"demand_source", to_text(s.demand_source)},
          {"smc",
           {{"lambda_rad_s", s.smc.lambda_rad_s},
            {"eta_m_s3", s.smc.eta_m_s3},
            {"gain_bound", s.smc.gain_bound},
            {"g_factor", s.smc.g_factor}}},
          {"linear",
           {{"damping_ratio", s.linear.damping_ratio},
            {"phase_margin_rad", s.linear.phase_margin_rad},
            {"dual_gain_compensation", static_cast<bool>(s.linear.dual_gain_compensation)}}}};
}

Json loop_json(const isa_v2_LoopStatistics& l) {
  return {{"period_ns", l.period_ns},
          {"cycles", l.cycles},
          {"wakeup_latency_p50_ns", l.wakeup_latency_p50_ns},
          {"wakeup_latency_p99_ns", l.wakeup_latency_p99_ns},
          {"wakeup_latency_max_ns", l.wakeup_latency_max_ns},
          {"execution_time_p50_ns", l.execution_time_p50_ns},
          {"execution_time_p99_ns", l.execution_time_p99_ns},
          {"execution_time_max_ns", l.execution_time_max_ns},
          {"late_cycles", l.late_cycles},
          {"telemetry_drops", l.telemetry_drops}};
}

Json summary_json(const ActuatorInfo& info) {
  const isa_v2_Status& s = info.status;
  return {{"actuator_id", s.actuator_id},
          {"name", text_of(s.actuator_name)},
          {"state", to_text(s.state)},
          {"owner_client_id", owner_id_of(info)},
          {"owner", owner_of(info)},
          {"active_faults", isa::client::fault_text(s.active_faults)},
          {"latched_faults", isa::client::fault_text(s.latched_faults)},
          {"conflict", conflict_of(info)}};
}

}  // namespace

std::string owner_of(const ActuatorInfo& info) {
  if (owner_id_of(info) == 0) return "nobody";
  const std::string name =
      info.ownership ? text_of(info.ownership->owner_name) : text_of(info.status.owner_name);
  return name.empty() ? format("client %016llx", static_cast<unsigned long long>(owner_id_of(info)))
                      : name;
}

std::string conflict_of(const ActuatorInfo& info) {
  std::string text = text_of(info.status.conflict);
  for (const isa_v2_Status& other : info.other_publishers) {
    if (!text.empty()) text += "; ";
    text +=
        format("also published by %s pid %u (service %016llx)", text_of(other.service_host).c_str(),
               other.service_pid, static_cast<unsigned long long>(other.service_instance_id));
  }
  return text;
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
    // Two services hosting one id: a wiring mistake, shown on a line of its own.
    if (const std::string conflict = conflict_of(info); !conflict.empty())
      out += format("       CONFLICT: %s\n", conflict.c_str());
  }
  return out;
}

std::string list_json(const std::vector<ActuatorInfo>& actuators) {
  Json list = Json::array();
  for (const ActuatorInfo& info : actuators) list.push_back(summary_json(info));
  return line_of(list);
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
  if (const std::string conflict = conflict_of(info); !conflict.empty())
    out += "  CONFLICT    " + conflict + "\n";
  out += format("  service     %s pid %u (instance %016llx)\n", text_of(s.service_host).c_str(),
                s.service_pid, static_cast<unsigned long long>(s.service_instance_id));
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
  Json o = summary_json(info);
  o["previous_state"] = to_text(s.previous_state);
  o["transition_time_ns"] = s.transition_time_ns;
  o["transition_reason"] = text_of(s.transition_reason);
  o["active_fault_bits"] = s.active_faults;
  o["latched_fault_bits"] = s.latched_faults;
  o["rejected_setpoints"] = s.rejected_setpoints;
  o["last_setpoint_rejection"] = text_of(s.last_setpoint_rejection);
  o["backend"] = to_text(s.backend);
  o["tuning"] = tuning_json(s);
  o["loop"] = loop_json(s.loop);
  o["service_version"] = text_of(s.service_version);
  o["git_revision"] = text_of(s.git_revision);
  o["plant_parameter_file"] = text_of(s.plant_parameter_file);
  o["service_host"] = text_of(s.service_host);
  o["service_pid"] = s.service_pid;
  o["service_instance_id"] = s.service_instance_id;
  o["time_ns"] = s.time_ns;
  return line_of(o);
}

Json result_json(const std::string& command, std::uint32_t actuator_id,
                 const isa::client::RequestResult& result) {
  return {{"command", command},
          {"actuator_id", actuator_id},
          {"code", to_text(result.code)},
          {"reason", result.reason}};
}

std::string result_text(const std::string& command, const isa::client::RequestResult& result) {
  std::string text = command + ": " + to_text(result.code);
  if (!result.reason.empty()) text += ": " + result.reason;
  return text;
}

}  // namespace isactl
