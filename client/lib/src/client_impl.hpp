// The inside of a Client: the participant, the request channels, and the Status and
// OwnershipStatus caches.
//
// Why the channels are created first, before the Status reader: results are volatile, so the
// service's result writer must know our result reader before it answers, and our reader
// matching the writer does not prove that (discovery runs both ways, separately). Our readers
// are announced in creation order on one reliable discovery stream, which the service takes
// in order; so once it delivers Status to our Status reader (which require_actuator waits
// for before every request), it has matched our result readers too.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "isa/client/client.hpp"
#include "reader_wait.hpp"
#include "request_channel.hpp"

namespace isa::client {

StateCommandResult to_result(const isa_v2_StateCommandResult& sample);
TuningResult to_result(const isa_v2_TuningResult& sample);
MotionResult to_result(const isa_v2_MotionResult& sample);
AllStopResult to_result(const isa_v2_AllStopResult& sample);

using StateChannel =
    RequestChannel<isa_v2_StateCommand, isa_v2_StateCommandResult, StateCommandResult>;
using TuningChannel = RequestChannel<isa_v2_TuningRequest, isa_v2_TuningResult, TuningResult>;
using MotionChannel = RequestChannel<isa_v2_MotionCommand, isa_v2_MotionResult, MotionResult>;
using AllStopChannel = RequestChannel<isa_v2_AllStop, isa_v2_AllStopResult, AllStopResult>;

struct Client::Impl {
  Impl(dds_domainid_t domain, std::string name, std::uint64_t client_id);

  // Takes the Status / OwnershipStatus samples that arrived into the caches; an instance
  // that is no longer alive (its service went away) leaves the Status cache.
  void take_statuses();
  // Returns the OwnershipStatus samples that arrived (oldest first), after caching them.
  std::vector<isa_v2_OwnershipStatus> take_ownerships();
  std::optional<isa_v2_Status> wait_for_status(std::uint32_t actuator_id,
                                               Clock::time_point deadline);
  isa_v2_Status require_actuator(std::uint32_t actuator_id, Clock::time_point deadline);
  OwnershipResult ownership_request(std::uint32_t actuator_id, isa_v2_OwnershipAction action,
                                    std::chrono::nanoseconds timeout);

  idl::Participant participant;
  std::uint64_t client_id;
  std::string name;
  dds_domainid_t domain;
  std::uint64_t last_request_id = 0;

  StateChannel state_channel;
  TuningChannel tuning_channel;
  MotionChannel motion_channel;
  AllStopChannel all_stop_channel;

  idl::Topic<isa_v2_Status> status_topic;
  idl::Reader<isa_v2_Status> status_reader;
  ReaderWait status_wait;
  std::map<std::uint32_t, isa_v2_Status> statuses;
  // Every service's latest Status per actuator id, by publisher key (publisher_of()).
  struct Published {
    isa_v2_Status status;
    Clock::time_point seen;
  };
  std::map<std::uint32_t, std::map<std::uint64_t, Published>> publishers;
  std::map<std::uint32_t, std::uint64_t> latest_publisher;  // of statuses[id]
  // The other services publishing `actuator_id` recently (ActuatorInfo::other_publishers).
  std::vector<isa_v2_Status> other_publishers(std::uint32_t actuator_id) const;

  idl::Topic<isa_v2_OwnershipStatus> ownership_topic;
  idl::Reader<isa_v2_OwnershipStatus> ownership_reader;
  ReaderWait ownership_wait;
  std::map<std::uint32_t, isa_v2_OwnershipStatus> ownerships;

  std::unique_ptr<idl::Topic<isa_v2_OwnershipRequest>> ownership_request_topic;
  std::unique_ptr<idl::Writer<isa_v2_OwnershipRequest>> ownership_writer;
};

// "<what> (request_id N): no answer from the service within X s"
TimeoutError no_answer(const std::string& what, std::uint64_t request_id,
                       std::chrono::nanoseconds timeout);

}  // namespace isa::client
