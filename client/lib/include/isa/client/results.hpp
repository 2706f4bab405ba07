// What the service answered to a request: a code, its reason text and what the kind of
// request adds (states, owner, sweep points). Values, copied out of the DDS samples.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "isa/idl/types.hpp"

namespace isa::client {

struct RequestResult {
  isa_v2_ResultCode code = isa_v2_RESULT_ACCEPTED;
  std::string reason;  // the service's text: why rejected or aborted (field, value, range)
  bool succeeded() const {
    return code == isa_v2_RESULT_ACCEPTED || code == isa_v2_RESULT_COMPLETED;
  }
};

struct StateCommandResult : RequestResult {
  isa_v2_ActuatorState state_before = isa_v2_STATE_INIT;
  isa_v2_ActuatorState state_after = isa_v2_STATE_INIT;  // equals state_before when rejected
};

struct OwnershipResult : RequestResult {
  std::uint64_t owner_client_id = 0;  // after the request: 0 when nobody holds the rights
  std::string owner_name;
};

struct TuningResult : RequestResult {};

// One actuator's answer to an all-stop (AllStopResult).
struct AllStopResult : StateCommandResult {
  std::uint32_t actuator_id = 0;
};

struct SweepPoint {
  double frequency_Hz = 0.0;
  double gain = 0.0;       // |Y / Y_d|
  double phase_rad = 0.0;  // negative when lagging
};

// The end of a motion command: COMPLETED (with the sweep's points for a SWEEP), ABORTED, or
// the single REJECTED_* it got instead of ACCEPTED.
struct MotionResult : RequestResult {
  std::vector<SweepPoint> sweep;
};

// Throws RejectedError("<what>: <code>: <reason>") unless the result succeeded.
void require_success(const RequestResult& result, const std::string& what);

}  // namespace isa::client
