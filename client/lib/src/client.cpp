#include "isa/client/client.hpp"

#include <cstdio>
#include <cstring>

#include "client_impl.hpp"
#include "isa/client/identity.hpp"
#include "isa/client/text.hpp"

namespace isa::client {

namespace {

constexpr std::size_t kStatusBatch = 64;  // the QoS table's instance limit per topic

// Who published a Status: its service_instance_id (random per service run), or the DDS writer
// where a publisher leaves it 0 (a v1 service mapped to v2).
std::uint64_t publisher_of(const isa_v2_Status& status, const dds_sample_info_t& info) {
  return status.service_instance_id != 0 ? status.service_instance_id : info.publication_handle;
}

double seconds(std::chrono::nanoseconds d) {
  return std::chrono::duration<double>(d).count();
}

}  // namespace

TimeoutError no_answer(const std::string& what, std::uint64_t request_id,
                       std::chrono::nanoseconds timeout) {
  char text[96];
  std::snprintf(text, sizeof text, " (request_id %llu): no answer from the service within %.3g s",
                static_cast<unsigned long long>(request_id), seconds(timeout));
  return TimeoutError(what + text);
}

Client::Impl::Impl(dds_domainid_t domain_id, std::string client_name, std::uint64_t id)
    : participant(domain_id),
      client_id(id != 0 ? id : random_client_id()),
      name(client_name.empty() ? default_client_name("isa-client") : std::move(client_name)),
      domain(domain_id),
      state_channel(participant, client_id, &to_result),
      tuning_channel(participant, client_id, &to_result),
      motion_channel(participant, client_id, &to_result),
      all_stop_channel(participant, client_id, &to_result),
      status_topic(participant),
      status_reader(participant, status_topic, kStatusBatch),
      status_wait(participant, status_reader.handle()),
      ownership_topic(participant),
      ownership_reader(participant, ownership_topic, kStatusBatch),
      ownership_wait(participant, ownership_reader.handle()) {}

void Client::Impl::take_statuses() {
  while (status_reader.take() > 0) {
    for (std::size_t i = 0; i < status_reader.count(); ++i) {
      const isa_v2_Status& status = status_reader.sample(i);
      if (status_reader.valid(i)) {
        const std::uint64_t publisher = publisher_of(status, status_reader.info(i));
        statuses[status.actuator_id] = status;
        latest_publisher[status.actuator_id] = publisher;
        publishers[status.actuator_id][publisher] = {status, Clock::now()};
      } else if (status_reader.info(i).instance_state != DDS_IST_ALIVE) {
        statuses.erase(status.actuator_id);  // invalid samples carry the key
        publishers.erase(status.actuator_id);
        latest_publisher.erase(status.actuator_id);
      }
    }
    if (status_reader.count() < status_reader.capacity()) break;
  }
}

std::vector<isa_v2_Status> Client::Impl::other_publishers(std::uint32_t actuator_id) const {
  std::vector<isa_v2_Status> others;
  const auto latest = latest_publisher.find(actuator_id);
  const auto all = publishers.find(actuator_id);
  if (latest == latest_publisher.end() || all == publishers.end()) return others;
  const Clock::time_point fresh = Clock::now() - kPublisherFresh;
  for (const auto& [key, published] : all->second)
    if (key != latest->second && published.seen >= fresh) others.push_back(published.status);
  return others;
}

std::optional<isa_v2_Status> Client::Impl::wait_for_status(std::uint32_t actuator_id,
                                                           Clock::time_point deadline) {
  for (;;) {
    take_statuses();
    if (auto it = statuses.find(actuator_id); it != statuses.end()) return it->second;
    if (!status_wait.wait_until(deadline)) {
      take_statuses();
      if (auto it = statuses.find(actuator_id); it != statuses.end()) return it->second;
      return std::nullopt;
    }
  }
}

isa_v2_Status Client::Impl::require_actuator(std::uint32_t actuator_id,
                                             Clock::time_point deadline) {
  const Clock::time_point start = Clock::now();
  std::optional<isa_v2_Status> status = wait_for_status(actuator_id, deadline);
  if (!status) throw UnknownActuatorError(actuator_id, seconds(deadline - start));
  return *status;
}

Client::Client(dds_domainid_t domain, std::string name, std::uint64_t client_id)
    : impl_(std::make_unique<Impl>(domain, std::move(name), client_id)) {}
Client::~Client() = default;

std::uint64_t Client::client_id() const {
  return impl_->client_id;
}
const std::string& Client::name() const {
  return impl_->name;
}
dds_domainid_t Client::domain() const {
  return impl_->domain;
}
const idl::Participant& Client::participant() const {
  return impl_->participant;
}
std::uint64_t Client::next_request_id() {
  return ++impl_->last_request_id;
}

std::vector<ActuatorInfo> Client::actuators() {
  impl_->take_statuses();
  std::vector<ActuatorInfo> list;
  for (const auto& [id, status] : impl_->statuses) {
    ActuatorInfo info;
    info.status = status;
    info.ownership = ownership(id);
    info.other_publishers = impl_->other_publishers(id);
    list.push_back(info);
  }
  return list;
}

std::vector<ActuatorInfo> Client::discover(std::chrono::nanoseconds timeout,
                                           std::chrono::nanoseconds quiet) {
  const Clock::time_point deadline = Clock::now() + timeout;
  Clock::time_point quiet_until = deadline;
  // Publishers of each id count: a second service publishing an id already seen is news.
  const auto publishers_seen = [&] {
    std::size_t count = 0;
    for (const auto& [id, by_publisher] : impl_->publishers) count += by_publisher.size();
    return count;
  };
  std::size_t seen = 0;
  for (;;) {
    impl_->take_statuses();
    if (publishers_seen() > seen) {
      seen = publishers_seen();
      quiet_until = std::min(deadline, Clock::now() + quiet);
    }
    if (!impl_->status_wait.wait_until(quiet_until)) break;
  }
  return actuators();
}

std::optional<isa_v2_Status> Client::wait_for_status(std::uint32_t actuator_id,
                                                     std::chrono::nanoseconds timeout) {
  return impl_->wait_for_status(actuator_id, Clock::now() + timeout);
}

isa_v2_Status Client::require_actuator(std::uint32_t actuator_id,
                                       std::chrono::nanoseconds timeout) {
  return impl_->require_actuator(actuator_id, Clock::now() + timeout);
}

std::optional<isa_v2_OwnershipStatus> Client::ownership(std::uint32_t actuator_id) {
  impl_->take_ownerships();
  if (auto it = impl_->ownerships.find(actuator_id); it != impl_->ownerships.end())
    return it->second;
  return std::nullopt;
}

StateCommandResult to_result(const isa_v2_StateCommandResult& sample) {
  StateCommandResult result;
  result.code = sample.code;
  result.reason = text_of(sample.reason);
  result.state_before = sample.state_before;
  result.state_after = sample.state_after;
  return result;
}

StateCommandResult Client::command(std::uint32_t actuator_id, isa_v2_StateCommandKind command,
                                   std::chrono::nanoseconds timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  impl_->require_actuator(actuator_id, deadline);
  StateChannel& channel = impl_->state_channel;
  channel.connect(deadline);
  const isa_v2_StateCommand request{actuator_id, impl_->client_id, next_request_id(), command};
  channel.send(request);
  const std::optional<StateCommandResult> result =
      channel.first_answer(request.request_id, deadline);
  channel.forget(request.request_id);
  if (!result) throw no_answer("state command", request.request_id, timeout);
  return *result;
}

}  // namespace isa::client
