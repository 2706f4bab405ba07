// A stream of position setpoints to one actuator (isa.idl Setpoint), for a client that holds
// the actuator's command rights and closes its own outer loop. The stream numbers the
// setpoints (+1 each) and stamps the client_id; the service follows them only in ACTIVE and
// takes the actuator ACTIVE -> STOPPING -> HOLD when they stop for its setpoint timeout.
//
// send() is allocation-free and never throws (tests/client prove the first), so it can run in
// a user's periodic loop; like every DDS call it may take a lock inside Cyclone, so not from
// a hard real-time thread.
#pragma once

#include <chrono>
#include <cstdint>

#include "isa/client/client.hpp"
#include "isa/idl/dds.hpp"

namespace isa::client {

struct SetpointSample {
  double position_m = 0.0;
  std::int64_t time_ns = 0;   // when it applies, on the service's time base; 0: now
  bool use_generator = true;  // through the configured demand source (else raw)
  bool has_feed_forward = false;
  double velocity_m_s = 0.0;
  double acceleration_m_s2 = 0.0;
};

class SetpointStream {
 public:
  // Not real-time: creates the writer.
  SetpointStream(const Client& client, std::uint32_t actuator_id);

  // Waits for the service's setpoint reader; false on timeout (setpoints sent before are lost:
  // the topic is best-effort and volatile).
  bool wait_for_service(std::chrono::nanoseconds timeout) const;

  // The next setpoint: returns Cyclone's code (negative: not sent). Allocation-free.
  dds_return_t send(const SetpointSample& sample);
  dds_return_t send(double position_m) { return send(SetpointSample{.position_m = position_m}); }

  std::uint32_t actuator_id() const { return actuator_id_; }
  std::uint64_t last_sequence_number() const { return sequence_number_; }

 private:
  idl::Topic<isa_v2_Setpoint> topic_;
  idl::Writer<isa_v2_Setpoint> writer_;
  std::uint32_t actuator_id_;
  std::uint64_t client_id_;
  std::uint64_t sequence_number_ = 0;
};

}  // namespace isa::client
