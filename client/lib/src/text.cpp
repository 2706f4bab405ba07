#include "isa/client/text.hpp"

#include <array>
#include <cstdio>

namespace isa::client {

namespace {

// Enumerations are ordinal on the wire (isa.idl): the names are listed in that order.
constexpr std::array<std::string_view, 10> kResultCodes{
    "accepted",           "completed",        "rejected_not_owner",
    "rejected_state",     "rejected_invalid", "rejected_unknown_actuator",
    "rejected_duplicate", "rejected_busy",    "aborted",
    "rejected_conflict"};
static_assert(kResultCodes.size() == isa_v2_RESULT_REJECTED_CONFLICT + 1);
constexpr std::array<std::string_view, 6> kStates{"init",   "disabled", "hold",
                                                  "active", "stopping", "fault"};
constexpr std::array<std::string_view, 6> kStateCommands{"enable",  "hold",       "activate",
                                                         "disable", "quick-stop", "reset"};
constexpr std::array<std::string_view, 5> kMotionKinds{"move_to", "step", "sine", "sweep", "stop"};
constexpr std::array<std::string_view, 2> kControllerKinds{"sliding_mode", "linear"};
constexpr std::array<std::string_view, 3> kDemandSources{"raw", "linear_filter",
                                                         "constrained_trajectory"};
constexpr std::array<std::string_view, 2> kBackends{"simulated", "hardware"};

struct FaultName {
  std::uint32_t bit;
  std::string_view name;
};
constexpr std::array<FaultName, 12> kFaults{{
    {isa_v2_FAULT_FOLLOWING_ERROR, "following_error"},
    {isa_v2_FAULT_SUPPLY_PRESSURE_LOSS, "supply_pressure_loss"},
    {isa_v2_FAULT_POSITION_SENSOR, "position_sensor"},
    {isa_v2_FAULT_SPOOL_SENSOR, "spool_sensor"},
    {isa_v2_FAULT_FORCE_SENSOR, "force_sensor"},
    {isa_v2_FAULT_PRESSURE_SENSOR, "pressure_sensor"},
    {isa_v2_FAULT_HARD_STROKE_LIMIT, "hard_stroke_limit"},
    {isa_v2_FAULT_ESTIMATOR_DIVERGED, "estimator_diverged"},
    {isa_v2_FAULT_CONTROLLER_OUTPUT, "controller_output"},
    {isa_v2_FAULT_BACKEND_LINK, "backend_link"},
    {isa_v2_FAULT_RT_OVERRUN, "rt_overrun"},
    {isa_v2_FAULT_SUSTAINED_OSCILLATION, "sustained_oscillation"},
}};

template <std::size_t N>
std::string name_of(const std::array<std::string_view, N>& names, int value) {
  if (value >= 0 && static_cast<std::size_t>(value) < N)
    return std::string(names[static_cast<std::size_t>(value)]);
  return "unknown(" + std::to_string(value) + ")";
}

template <class Enum, std::size_t N>
std::optional<Enum> parse(const std::array<std::string_view, N>& names, std::string_view text) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == text) return static_cast<Enum>(i);
  }
  return std::nullopt;
}

}  // namespace

std::string to_text(isa_v2_ResultCode code) {
  return name_of(kResultCodes, code);
}
std::string to_text(isa_v2_ActuatorState state) {
  return name_of(kStates, state);
}
std::string to_text(isa_v2_StateCommandKind command) {
  return name_of(kStateCommands, command);
}
std::string to_text(isa_v2_MotionKind kind) {
  return name_of(kMotionKinds, kind);
}
std::string to_text(isa_v2_ControllerKind kind) {
  return name_of(kControllerKinds, kind);
}
std::string to_text(isa_v2_DemandSource source) {
  return name_of(kDemandSources, source);
}
std::string to_text(isa_v2_BackendKind backend) {
  return name_of(kBackends, backend);
}

std::optional<isa_v2_StateCommandKind> parse_state_command(std::string_view text) {
  return parse<isa_v2_StateCommandKind>(kStateCommands, text);
}
std::optional<isa_v2_ControllerKind> parse_controller_kind(std::string_view text) {
  return parse<isa_v2_ControllerKind>(kControllerKinds, text);
}
std::optional<isa_v2_DemandSource> parse_demand_source(std::string_view text) {
  return parse<isa_v2_DemandSource>(kDemandSources, text);
}

std::string fault_text(std::uint32_t fault_bits) {
  if (fault_bits == 0) return "none";
  std::string text;
  auto append = [&text](std::string_view name) {
    if (!text.empty()) text += '|';
    text += name;
  };
  std::uint32_t unnamed = fault_bits;
  for (const FaultName& fault : kFaults) {
    if ((fault_bits & fault.bit) == 0) continue;
    append(fault.name);
    unnamed &= ~fault.bit;
  }
  if (unnamed != 0) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%x", unnamed);
    append(hex);
  }
  return text;
}

}  // namespace isa::client
