// Conversions between the frozen interface isa::v1 and the development version isa::v2, for
// a service that publishes both side by side and answers v1 requests (see isa_v2.idl for
// what v2 adds). Not real-time: used by the DDS side only.
#pragma once

#include "isa/idl/types.hpp"

namespace isa::idl {

// v2 -> v1, for publication on the v1 topics. What v1 cannot carry is dropped; a v2-only
// result code becomes the v1 code closest in meaning (the reason text says the rest).
isa_v1_ResultCode to_v1(isa_v2_ResultCode code);
isa_v1_Telemetry to_v1(const isa_v2_Telemetry& in);
isa_v1_Status to_v1(const isa_v2_Status& in);
isa_v1_OwnershipStatus to_v1(const isa_v2_OwnershipStatus& in);
isa_v1_StateCommandResult to_v1(const isa_v2_StateCommandResult& in);
isa_v1_TuningResult to_v1(const isa_v2_TuningResult& in);
// The sweep points are borrowed, not copied: the result is valid while `in` is.
isa_v1_MotionResult to_v1(const isa_v2_MotionResult& in);

// v1 -> v2, for a request that arrived on a v1 topic. A v1 tuning request cannot name the
// SMC's gain inversion, so the caller says which one stays in force.
isa_v2_Setpoint to_v2(const isa_v1_Setpoint& in);
isa_v2_MotionCommand to_v2(const isa_v1_MotionCommand& in);
isa_v2_StateCommand to_v2(const isa_v1_StateCommand& in);
isa_v2_OwnershipRequest to_v2(const isa_v1_OwnershipRequest& in);
isa_v2_TuningRequest to_v2(const isa_v1_TuningRequest& in, isa_v2_GainInversion inversion);

}  // namespace isa::idl
