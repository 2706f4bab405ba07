// Names of the IDL's enumerations and bit sets, for people and for command lines: to_text()
// gives the lower-case name ("accepted", "rejected_not_owner", "active"), parse_*() reads it
// back (nullopt for anything else). A value outside the enumeration reads "unknown(<n>)".
#pragma once

#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>

#include "isa/idl/types.hpp"

namespace isa::client {

std::string to_text(isa_v2_ResultCode code);
std::string to_text(isa_v2_ActuatorState state);
std::string to_text(isa_v2_StateCommandKind command);
std::string to_text(isa_v2_MotionKind kind);
std::string to_text(isa_v2_ControllerKind kind);
std::string to_text(isa_v2_DemandSource source);
std::string to_text(isa_v2_BackendKind backend);

std::optional<isa_v2_StateCommandKind> parse_state_command(std::string_view text);
std::optional<isa_v2_ControllerKind> parse_controller_kind(std::string_view text);
std::optional<isa_v2_DemandSource> parse_demand_source(std::string_view text);

// A bounded IDL string field (char[N], terminated by the sender or not: never trusted) as text.
template <std::size_t N>
std::string text_of(const char (&field)[N]) {
  return std::string(field, strnlen(field, N));
}

// FAULT_* bits as "following_error|supply_pressure_loss" ("none" for 0; unnamed bits as hex).
std::string fault_text(std::uint32_t fault_bits);

}  // namespace isa::client
