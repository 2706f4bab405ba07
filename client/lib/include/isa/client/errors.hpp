// The errors of the client library. Configuration-time and request calls throw them; the
// streaming calls (SetpointStream::send, TelemetrySubscription::take) never throw.
//
//   ClientError            base: a DDS failure or anything else the library cannot go on from
//   ├ UnknownActuatorError no Status of that actuator_id seen on the domain within the timeout
//   ├ TimeoutError         no service matched, or no answer to a request within the timeout
//   └ RejectedError        the service answered with a REJECTED_* (or ABORTED) code
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "isa/idl/types.hpp"

namespace isa::client {

class ClientError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class UnknownActuatorError : public ClientError {
 public:
  UnknownActuatorError(std::uint32_t actuator_id, double waited_s);
  std::uint32_t actuator_id() const { return actuator_id_; }

 private:
  std::uint32_t actuator_id_;
};

class TimeoutError : public ClientError {
 public:
  using ClientError::ClientError;
};

class RejectedError : public ClientError {
 public:
  // "<what>: <code text>: <reason>"
  RejectedError(const std::string& what, isa_v2_ResultCode code, const std::string& reason);
  isa_v2_ResultCode code() const { return code_; }
  const std::string& reason() const { return reason_; }

 private:
  isa_v2_ResultCode code_;
  std::string reason_;
};

}  // namespace isa::client
