#include "isa/client/errors.hpp"

#include <cstdio>

#include "isa/client/results.hpp"
#include "isa/client/text.hpp"

namespace isa::client {

namespace {
std::string unknown_actuator_message(std::uint32_t actuator_id, double waited_s) {
  char text[160];
  std::snprintf(text, sizeof text,
                "unknown actuator: actuator_id = %u was not seen on the domain within %.3g s "
                "(no Status from any service)",
                actuator_id, waited_s);
  return text;
}
}  // namespace

UnknownActuatorError::UnknownActuatorError(std::uint32_t actuator_id, double waited_s)
    : ClientError(unknown_actuator_message(actuator_id, waited_s)), actuator_id_(actuator_id) {}

RejectedError::RejectedError(const std::string& what, isa_v2_ResultCode code,
                             const std::string& reason)
    : ClientError(what + ": " + to_text(code) + (reason.empty() ? "" : ": " + reason)),
      code_(code),
      reason_(reason) {}

void require_success(const RequestResult& result, const std::string& what) {
  if (!result.succeeded()) throw RejectedError(what, result.code, result.reason);
}

}  // namespace isa::client
