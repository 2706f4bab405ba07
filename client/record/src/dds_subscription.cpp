#include "dds_subscription.hpp"

namespace isa::record {
namespace {

// 1 kHz per actuator with keep-last 32: a batch of 256 holds several actuators' backlog.
constexpr std::size_t kTelemetryBatch = 256;
constexpr std::size_t kStatusBatch = 64;

dds_entity_t any_sample_condition(dds_entity_t reader) {
  // Deleted with its reader.
  return idl::check(dds_create_readcondition(reader, DDS_ANY_STATE), "dds_create_readcondition");
}

}  // namespace

DdsSubscription::DdsSubscription(dds_domainid_t domain)
    : participant_(domain),
      telemetry_topic_(participant_),
      status_topic_(participant_),
      telemetry_reader_(participant_, telemetry_topic_, kTelemetryBatch),
      status_reader_(participant_, status_topic_, kStatusBatch),
      stop_condition_(participant_),
      waitset_(participant_) {
  waitset_.attach(any_sample_condition(telemetry_reader_.handle()), 1);
  waitset_.attach(any_sample_condition(status_reader_.handle()), 2);
  waitset_.attach(stop_condition_.handle(), 3);
}

void DdsSubscription::wait(dds_duration_t timeout_ns) {
  const dds_return_t rc = waitset_.wait(timeout_ns);
  if (rc < 0) throw idl::DdsError(rc, "dds_waitset_wait");
}

void DdsSubscription::stop() {
  stopped_.store(true);
  stop_condition_.trigger();
}

}  // namespace isa::record
