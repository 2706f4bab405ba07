// An in-process stand-in for isa-service on a loopback domain: publishes Status and answers
// requests with whatever a test hands it, so the client library's matching of results to
// requests can be checked without the real service. Answers run on a thread of its own.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "isa/idl/dds.hpp"

namespace isa::client::test {

struct MotionAnswer {
  std::uint64_t request_id = 0;
  isa_v2_ResultCode code = isa_v2_RESULT_ACCEPTED;
  std::vector<isa_v2_SweepPoint> sweep;
};

class FakeService {
 public:
  using StateAnswers =
      std::function<std::vector<isa_v2_StateCommandResult>(const isa_v2_StateCommand&)>;
  using MotionAnswers = std::function<std::vector<MotionAnswer>(const isa_v2_MotionCommand&)>;
  // OwnershipStatus samples written in order, kOwnershipPause apart (a late older one first
  // can be told from the answer).
  using OwnershipAnswers =
      std::function<std::vector<isa_v2_OwnershipStatus>(const isa_v2_OwnershipRequest&)>;
  using AllStopAnswers = std::function<std::vector<isa_v2_AllStopResult>(const isa_v2_AllStop&)>;
  static constexpr auto kOwnershipPause = std::chrono::milliseconds(50);

  // Empty answer functions: that topic is not read at all (no service for it).
  FakeService(dds_domainid_t domain, StateAnswers state, MotionAnswers motion,
              OwnershipAnswers ownership, AllStopAnswers all_stop = nullptr);
  ~FakeService();

  // A Status of `actuator_id` (DISABLED) from this fake; instance_id: its service_instance_id.
  void publish_status(std::uint32_t actuator_id, std::uint64_t instance_id = 0);
  std::vector<std::uint64_t> request_ids() const;  // as received, every kind

 private:
  void serve();

  idl::Participant participant_;
  idl::Topic<isa_v2_Status> status_topic_{participant_};
  idl::Writer<isa_v2_Status> status_writer_{participant_, status_topic_};
  idl::Topic<isa_v2_StateCommand> state_topic_{participant_};
  idl::Topic<isa_v2_StateCommandResult> state_result_topic_{participant_};
  idl::Topic<isa_v2_MotionCommand> motion_topic_{participant_};
  idl::Topic<isa_v2_MotionResult> motion_result_topic_{participant_};
  idl::Topic<isa_v2_OwnershipRequest> ownership_topic_{participant_};
  idl::Topic<isa_v2_OwnershipStatus> ownership_status_topic_{participant_};
  idl::Topic<isa_v2_AllStop> all_stop_topic_{participant_};
  idl::Topic<isa_v2_AllStopResult> all_stop_result_topic_{participant_};
  StateAnswers state_;
  MotionAnswers motion_;
  OwnershipAnswers ownership_;
  AllStopAnswers all_stop_;
  std::unique_ptr<idl::Reader<isa_v2_StateCommand>> state_reader_;
  std::unique_ptr<idl::Writer<isa_v2_StateCommandResult>> state_writer_;
  std::unique_ptr<idl::Reader<isa_v2_MotionCommand>> motion_reader_;
  std::unique_ptr<idl::Writer<isa_v2_MotionResult>> motion_writer_;
  std::unique_ptr<idl::Reader<isa_v2_OwnershipRequest>> ownership_reader_;
  std::unique_ptr<idl::Writer<isa_v2_OwnershipStatus>> ownership_writer_;
  std::unique_ptr<idl::Reader<isa_v2_AllStop>> all_stop_reader_;
  std::unique_ptr<idl::Writer<isa_v2_AllStopResult>> all_stop_writer_;
  idl::GuardCondition stop_{participant_};
  mutable std::mutex mutex_;
  std::vector<std::uint64_t> request_ids_;
  std::thread thread_;
};

}  // namespace isa::client::test
