// isa-fastdds-client: a foreign client of the frozen interface isa::v1, built with Fast DDS
// 2.9 from types fastddsgen generated out of idl/isa.idl (issue 10 item 7). It uses only
// what idl/README.md tells a foreign client: the topic names, the QoS per topic and the
// request/answer rules. It reads one Telemetry and one Status of the actuator, claims it,
// sends ENABLE and waits for the answer; one line per step on stdout, exit 0 when every step
// succeeded, 1 at the first that did not (saying which).
//
//   isa-fastdds-client DOMAIN ACTUATOR_ID [--default-liveliness]
//
// --default-liveliness: the writers offer Fast DDS's default liveliness (AUTOMATIC, infinite
// lease) instead of the 1 s lease the service requires; the requests are then never matched
// (the negative case: the service must log the refused writers).
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "isa.h"
#include "isaPubSubTypes.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr auto kTimeout = 15s;
// Discovery and matching take milliseconds on loopback: a writer not matched by then is
// refused (its QoS), not slow.
constexpr auto kMatchTimeout = 5s;

// The interface's QoS (idl/README.md, "What a foreign client must offer").
fdds::DataWriterQos writer_qos(bool reliable, bool transient_local, int depth,
                               bool default_liveliness) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind =
      reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind =
      transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  if (!default_liveliness) {
    qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(1, 0);
    qos.liveliness().announcement_period = eprosima::fastrtps::Duration_t(0, 500'000'000);
  }
  return qos;
}

fdds::DataReaderQos reader_qos(bool reliable, bool transient_local, int depth) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind =
      reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind =
      transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  return qos;
}

[[noreturn]] void fail(const std::string& what) {
  std::printf("FAILED %s\n", what.c_str());
  std::fflush(stdout);
  std::_Exit(1);
}

// Takes samples of `reader` until pred accepts one or the timeout passes.
template <class T>
bool take_until(fdds::DataReader* reader, const std::function<bool(const T&)>& pred) {
  const auto deadline = Clock::now() + kTimeout;
  T sample;
  fdds::SampleInfo info;
  while (Clock::now() < deadline) {
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && pred(sample)) return true;
    }
    reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 50'000'000));
  }
  return false;
}

bool wait_matched(fdds::DataWriter* writer) {
  const auto deadline = Clock::now() + kMatchTimeout;
  while (Clock::now() < deadline) {
    fdds::PublicationMatchedStatus status;
    writer->get_publication_matched_status(status);
    if (status.current_count > 0) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

class Client {
 public:
  explicit Client(int domain) {
    // Discovery by unicast on loopback, as the service's Cyclone configuration does (lo has
    // no multicast here): UDPv4 on 127.0.0.1 only, the first 20 participant ports as peers.
    fdds::DomainParticipantQos pqos = fdds::PARTICIPANT_QOS_DEFAULT;
    pqos.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.push_back("127.0.0.1");
    udp->maxInitialPeersRange = 20;
    pqos.transport().user_transports.push_back(udp);
    eprosima::fastrtps::rtps::Locator_t peer;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
    pqos.wire_protocol().builtin.initialPeersList.push_back(peer);
    pqos.name("isa-fastdds-client");
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(domain, pqos);
    if (participant_ == nullptr) fail("create_participant");
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  }
  ~Client() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  fdds::Topic* topic(const char* name, fdds::TopicDataType* type) {
    fdds::TypeSupport support(type);
    support.register_type(participant_);
    fdds::Topic* t =
        participant_->create_topic(name, support.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) fail(std::string("create_topic ") + name);
    return t;
  }
  fdds::DataReader* reader(fdds::Topic* t, const fdds::DataReaderQos& qos) {
    fdds::DataReader* r = subscriber_->create_datareader(t, qos);
    if (r == nullptr) fail("create_datareader " + t->get_name());
    return r;
  }
  fdds::DataWriter* writer(fdds::Topic* t, const fdds::DataWriterQos& qos) {
    fdds::DataWriter* w = publisher_->create_datawriter(t, qos);
    if (w == nullptr) fail("create_datawriter " + t->get_name());
    return w;
  }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s DOMAIN ACTUATOR_ID [--default-liveliness]\n", argv[0]);
    return 2;
  }
  const int domain = std::atoi(argv[1]);
  const auto actuator = static_cast<std::uint32_t>(std::strtoul(argv[2], nullptr, 10));
  const bool default_liveliness = argc > 3 && std::string(argv[3]) == "--default-liveliness";
  const std::uint64_t client_id = 0xFA57'0000'0000'0000ULL | static_cast<std::uint64_t>(getpid());

  Client client(domain);
  using namespace isa::v1;
  fdds::DataReader* telemetry = client.reader(
      client.topic("isa/v1/telemetry", new TelemetryPubSubType()), reader_qos(false, false, 32));
  fdds::DataReader* status = client.reader(client.topic("isa/v1/status", new StatusPubSubType()),
                                           reader_qos(true, true, 1));
  fdds::DataReader* ownership_status =
      client.reader(client.topic("isa/v1/ownership_status", new OwnershipStatusPubSubType()),
                    reader_qos(true, true, 1));
  fdds::DataReader* command_result =
      client.reader(client.topic("isa/v1/state_command_result", new StateCommandResultPubSubType()),
                    reader_qos(true, false, 16));
  fdds::DataWriter* ownership =
      client.writer(client.topic("isa/v1/ownership_request", new OwnershipRequestPubSubType()),
                    writer_qos(true, true, 1, default_liveliness));
  fdds::DataWriter* command =
      client.writer(client.topic("isa/v1/state_command", new StateCommandPubSubType()),
                    writer_qos(true, false, 16, default_liveliness));

  if (!take_until<Telemetry>(telemetry, [&](const Telemetry& t) {
        if (t.actuator_id() != actuator) return false;
        std::printf("telemetry sequence %llu position %.6f m state %d\n",
                    static_cast<unsigned long long>(t.sequence_number()), t.piston_position_m(),
                    static_cast<int>(t.state()));
        return std::isfinite(t.piston_position_m());
      }))
    fail("no Telemetry of actuator " + std::to_string(actuator));
  if (!take_until<Status>(status, [&](const Status& s) {
        if (s.actuator_id() != actuator) return false;
        std::printf("status name %s state %d version %s\n", s.actuator_name().c_str(),
                    static_cast<int>(s.state()), s.service_version().c_str());
        return true;
      }))
    fail("no Status of actuator " + std::to_string(actuator));

  if (!wait_matched(ownership) || !wait_matched(command))
    fail("the service's request readers did not match our writers");
  OwnershipRequest claim;
  claim.actuator_id(actuator);
  claim.client_id(client_id);
  claim.request_id(1);
  claim.action(OWNERSHIP_CLAIM);
  claim.client_name("isa-fastdds-client");
  ownership->write(&claim);
  if (!take_until<OwnershipStatus>(ownership_status, [&](const OwnershipStatus& o) {
        if (o.actuator_id() != actuator || o.last_client_id() != client_id ||
            o.last_request_id() != 1)
          return false;
        std::printf("claim code %d owner %s\n", static_cast<int>(o.last_code()),
                    o.owner_name().c_str());
        return true;
      }))
    fail("no answer to the claim");

  StateCommand enable;
  enable.actuator_id(actuator);
  enable.client_id(client_id);
  enable.request_id(2);
  enable.command(STATE_COMMAND_ENABLE);
  const auto sent = Clock::now();
  command->write(&enable);
  StateCommandResult result;
  if (!take_until<StateCommandResult>(command_result, [&](const StateCommandResult& r) {
        if (r.client_id() != client_id || r.request_id() != 2) return false;
        result = r;
        return true;
      }))
    fail("no answer to ENABLE");
  const double round_trip_ms =
      std::chrono::duration<double, std::milli>(Clock::now() - sent).count();
  std::printf("enable code %d state %d -> %d round trip %.2f ms\n", static_cast<int>(result.code()),
              static_cast<int>(result.state_before()), static_cast<int>(result.state_after()),
              round_trip_ms);
  std::fflush(stdout);
  return result.code() == RESULT_ACCEPTED && result.state_after() == STATE_HOLD ? 0 : 1;
}
