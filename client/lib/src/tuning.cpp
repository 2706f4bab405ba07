#include "isa/client/tuning.hpp"

#include "client_impl.hpp"
#include "isa/client/text.hpp"

namespace isa::client {

isa_v2_TuningRequest tuning_from(const isa_v2_Status& status) {
  isa_v2_TuningRequest request{};
  request.actuator_id = status.actuator_id;
  request.controller_kind = status.controller_kind;
  request.demand_source = status.demand_source;
  request.has_smc = false;
  request.smc = status.smc;
  request.has_linear = false;
  request.linear = status.linear;
  return request;
}

TuningResult to_result(const isa_v2_TuningResult& sample) {
  TuningResult result;
  result.code = sample.code;
  result.reason = text_of(sample.reason);
  return result;
}

TuningResult Client::tune(std::uint32_t actuator_id, const isa_v2_TuningRequest& tuning,
                          std::chrono::nanoseconds timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  impl_->require_actuator(actuator_id, deadline);
  TuningChannel& channel = impl_->tuning_channel;
  channel.connect(deadline);
  isa_v2_TuningRequest request = tuning;
  request.actuator_id = actuator_id;
  request.client_id = impl_->client_id;
  request.request_id = next_request_id();
  channel.send(request);
  const std::optional<TuningResult> result = channel.first_answer(request.request_id, deadline);
  channel.forget(request.request_id);
  if (!result) throw no_answer("tuning request", request.request_id, timeout);
  return *result;
}

}  // namespace isa::client
