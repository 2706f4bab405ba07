#include "isa/client/telemetry_subscription.hpp"

#include <algorithm>

#include "isa/client/errors.hpp"
#include "reader_wait.hpp"

namespace isa::client {

struct TelemetrySubscription::Impl {
  Impl(const Client& client, std::vector<std::uint32_t> ids, std::size_t batch)
      : topic(client.participant()),
        reader(client.participant(), topic, batch),
        guard(client.participant()),
        wait(client.participant(), reader.handle()),
        actuator_ids(std::move(ids)) {
    wait.attach(guard.handle());
    selected.reserve(batch);
  }

  bool wanted(std::uint32_t actuator_id) const {
    return actuator_ids.empty() ||
           std::find(actuator_ids.begin(), actuator_ids.end(), actuator_id) != actuator_ids.end();
  }

  idl::Topic<isa_v2_Telemetry> topic;
  idl::Reader<isa_v2_Telemetry> reader;
  idl::GuardCondition guard;
  ReaderWait wait;
  std::vector<std::uint32_t> actuator_ids;
  std::vector<isa_v2_Telemetry> selected;
};

TelemetrySubscription::TelemetrySubscription(const Client& client,
                                             std::vector<std::uint32_t> actuator_ids,
                                             std::size_t batch)
    : impl_(std::make_unique<Impl>(client, std::move(actuator_ids), batch)) {}

TelemetrySubscription::~TelemetrySubscription() = default;

bool TelemetrySubscription::wait_for_service(std::chrono::nanoseconds timeout) const {
  return impl_->reader.wait_for_writers(1, timeout.count());
}

bool TelemetrySubscription::wait(std::chrono::nanoseconds timeout) {
  if (interrupted()) return false;
  return impl_->wait.wait_until(Clock::now() + timeout) && !interrupted();
}

void TelemetrySubscription::interrupt() {
  impl_->guard.trigger();
}

bool TelemetrySubscription::interrupted() const {
  return impl_->guard.triggered();
}

std::span<const isa_v2_Telemetry> TelemetrySubscription::take() {
  Impl& s = *impl_;
  s.selected.clear();
  // A full batch of unselected actuators' samples says nothing about what is still waiting.
  while (s.selected.empty() && s.reader.take() > 0) {
    s.reader.for_each_valid([&](const isa_v2_Telemetry& t, const dds_sample_info_t&) {
      if (s.wanted(t.actuator_id)) s.selected.push_back(t);
    });
    if (s.reader.count() < s.reader.capacity()) break;
  }
  return s.selected;
}

}  // namespace isa::client
