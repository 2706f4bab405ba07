// What isactl prints: text for people, or JSON (--json) for scripts.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "isa/client/client.hpp"
#include "json.hpp"

namespace isactl {

// "isactl@host:1234" or "nobody".
std::string owner_of(const isa::client::ActuatorInfo& info);
// An actuator id hosted twice on the domain (Status.conflict, or Status of it from two
// services): who else publishes it; empty when nobody does.
std::string conflict_of(const isa::client::ActuatorInfo& info);

std::string list_text(const std::vector<isa::client::ActuatorInfo>& actuators);
std::string list_json(const std::vector<isa::client::ActuatorInfo>& actuators);

std::string status_text(const isa::client::ActuatorInfo& info);
std::string status_json(const isa::client::ActuatorInfo& info);

// {"command": ..., "actuator_id": ..., "code": ..., "reason": ...} to extend with more fields.
Json result_json(const std::string& command, std::uint32_t actuator_id,
                 const isa::client::RequestResult& result);
// "<command>: <code>[: <reason>]"
std::string result_text(const std::string& command, const isa::client::RequestResult& result);

}  // namespace isactl
