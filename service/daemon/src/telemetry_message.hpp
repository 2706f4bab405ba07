// The RT side's telemetry sample as the Telemetry topic's message. Not RT (DDS side).
#pragma once

#include <cstdint>

#include "actuator.hpp"
#include "isa/idl/types.hpp"

namespace isa::daemon {

isa_v2_Telemetry to_message(const TelemetrySample& sample, std::uint32_t actuator_id);

}  // namespace isa::daemon
