#include "isa/client/setpoint_stream.hpp"

namespace isa::client {

SetpointStream::SetpointStream(const Client& client, std::uint32_t actuator_id)
    : topic_(client.participant()),
      writer_(client.participant(), topic_),
      actuator_id_(actuator_id),
      client_id_(client.client_id()) {}

bool SetpointStream::wait_for_service(std::chrono::nanoseconds timeout) const {
  return writer_.wait_for_readers(1, timeout.count());
}

dds_return_t SetpointStream::send(const SetpointSample& sample) {
  isa_v2_Setpoint setpoint{};
  setpoint.actuator_id = actuator_id_;
  setpoint.client_id = client_id_;
  setpoint.sequence_number = ++sequence_number_;
  setpoint.time_ns = sample.time_ns;
  setpoint.position_m = sample.position_m;
  setpoint.has_feed_forward = sample.has_feed_forward;
  setpoint.velocity_m_s = sample.velocity_m_s;
  setpoint.acceleration_m_s2 = sample.acceleration_m_s2;
  setpoint.use_generator = sample.use_generator;
  return writer_.write(setpoint);
}

}  // namespace isa::client
