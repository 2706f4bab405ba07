// All-stop (isa_v2.idl AllStop / AllStopResult): any client, no claim. Each service answers
// once per addressed actuator it hosts; for ALL_ACTUATORS the client cannot know how many
// answers to expect except from the Status it has seen, so it waits until each of those
// actuators answered (or the timeout).
#include <algorithm>
#include <set>

#include "client_impl.hpp"
#include "isa/client/text.hpp"
#include "isa/idl/bounded_text.hpp"

namespace isa::client {

namespace {

// After the first answer to an all-actuator stop, how long to wait for actuators not yet known.
constexpr auto kDiscoveryQuiet = std::chrono::milliseconds(300);

}  // namespace

AllStopResult to_result(const isa_v2_AllStopResult& sample) {
  AllStopResult result;
  result.code = sample.code;
  result.reason = text_of(sample.reason);
  result.state_before = sample.state_before;
  result.state_after = sample.state_after;
  result.actuator_id = sample.actuator_id;
  return result;
}

std::vector<AllStopResult> Client::all_stop(std::uint32_t actuator_id,
                                            std::chrono::nanoseconds timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  std::set<std::uint32_t> expected;
  if (actuator_id == isa_v2_ALL_ACTUATORS) {
    for (const ActuatorInfo& info : discover(timeout, kDiscoveryQuiet))
      expected.insert(info.status.actuator_id);
  } else {
    impl_->require_actuator(actuator_id, deadline);
    expected.insert(actuator_id);
  }
  AllStopChannel& channel = impl_->all_stop_channel;
  channel.connect(deadline);
  isa_v2_AllStop request{};
  request.actuator_id = actuator_id;
  request.client_id = impl_->client_id;
  request.request_id = next_request_id();
  idl::copy_text(request.client_name, impl_->name);
  channel.send(request);
  const auto all_answered = [&](const std::vector<AllStopResult>& results) {
    std::set<std::uint32_t> answered;
    for (const AllStopResult& r : results) answered.insert(r.actuator_id);
    return std::includes(answered.begin(), answered.end(), expected.begin(), expected.end());
  };
  channel.wait_until(request.request_id, deadline, all_answered);
  std::vector<AllStopResult> results = channel.results(request.request_id);
  if (results.empty())
    if (const std::optional<AllStopResult> not_hosted = channel.not_hosted(request.request_id))
      results.push_back(*not_hosted);
  channel.forget(request.request_id);
  if (results.empty()) throw no_answer("all-stop", request.request_id, timeout);
  return results;
}

}  // namespace isa::client
