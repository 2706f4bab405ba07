// Test support for the real isa-service process: a generated configuration on a private
// loopback domain, the process spawned and always stopped, and a client on the same domain
// that speaks the interface through the one QoS table (claim, state commands, tuning,
// setpoints, all-stop), waiting on waitsets rather than sleeping.
//
// Tests run in parallel (ctest -j) must never meet: a service on one test's domain with the
// same actuator id as another's would be an id conflict (each service refuses that id's
// commands). So each test process holds a domain of its own (an flock on
// /tmp/isa-service-test-domain-N.lock, N in 201..230, held until the process exits) and hosts
// an actuator id of its own (kActuatorId, random per process).
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "isa/idl/dds.hpp"

namespace isa::test {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// This test process's actuator id (random, >= 1000; printed by SetUp).
extern const std::uint32_t kActuatorId;

std::string read_text_file(const std::string& path);
// Whether a bounded IDL string (a reason, a name) contains `part`.
inline bool contains(const char* text, const std::string& part) {
  return std::strstr(text, part.c_str()) != nullptr;
}
// Spawns argv with the current environment; the pid, or -1.
pid_t spawn(const std::vector<std::string>& args);
// Waits for the child to exit, up to `timeout`; its wait status, or nullopt on timeout.
std::optional<int> wait_exit(pid_t pid, std::chrono::milliseconds timeout);
std::int64_t monotonic_ns();

// Waits on a waitset for samples of `reader`, calling pred on each valid one, until pred has
// returned true (for a sample of the batch just taken); false on timeout.
template <class T, class Pred>
bool wait_for(idl::Reader<T>& reader, const idl::Participant& participant,
              std::chrono::milliseconds timeout, Pred&& pred) {
  idl::WaitSet waitset(participant);
  const dds_entity_t condition =
      idl::check(dds_create_readcondition(reader.handle(), DDS_ANY_STATE), "readcondition");
  waitset.attach(condition, 1);
  const auto deadline = Clock::now() + timeout;
  bool found = false;
  while (!found && Clock::now() < deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now());
    waitset.wait(left.count());
    while (!found && reader.take() > 0) {
      // Every sample of the batch goes to pred (it may keep them): the batch is taken.
      reader.for_each_valid([&](const T& sample, const dds_sample_info_t&) {
        if (pred(sample)) found = true;
      });
    }
  }
  dds_delete(condition);
  return found;
}

// One client of the service: its own participant, every endpoint it needs, matched.
// A MotionResult copied out of the reader's buffers.
struct MotionOutcome {
  isa_v2_ResultCode code = isa_v2_RESULT_ACCEPTED;
  std::string reason;
  std::vector<isa_v2_SweepPoint> sweep;
};

class TestClient {
 public:
  // `actuator`: the one its requests and waits are about unless a call names another.
  TestClient(dds_domainid_t domain, std::uint64_t client_id, std::string name,
             std::uint32_t actuator = kActuatorId);

  // Waits until the service's endpoints have matched ours; false on timeout.
  bool connect(std::chrono::milliseconds timeout);
  // Claim / release; the OwnershipStatus that answered this request (nullopt: no answer).
  std::optional<isa_v2_OwnershipStatus> ownership(isa_v2_OwnershipAction action,
                                                  std::optional<std::uint32_t> actuator = {});
  // A state command and its result (nullopt: no result within the timeout).
  std::optional<isa_v2_StateCommandResult> command(isa_v2_StateCommandKind kind,
                                                   std::optional<std::uint32_t> actuator = {},
                                                   std::optional<std::uint64_t> request_id = {},
                                                   std::chrono::milliseconds timeout = 10s);
  // A state command and every result of it that arrives within `timeout`, up to `count` (one
  // per service that answers).
  std::vector<isa_v2_StateCommandResult> command_results(isa_v2_StateCommandKind kind,
                                                         std::size_t count,
                                                         std::chrono::milliseconds timeout);
  std::optional<isa_v2_TuningResult> tune(isa_v2_TuningRequest request,
                                          std::chrono::milliseconds timeout = 10s);
  // Sends a motion command; its first result (ACCEPTED or a rejection), and with
  // `until_end` then its end (COMPLETED / ABORTED). nullopt: nothing within the timeout.
  std::optional<MotionOutcome> motion(isa_v2_MotionCommand command, bool until_end,
                                      std::chrono::milliseconds timeout = 10s);
  // The end of the motion with this request id.
  std::optional<MotionOutcome> motion_end(std::uint64_t request_id,
                                          std::chrono::milliseconds timeout);
  // Claim, enable, activate: true when ACTIVE.
  bool claim_and_activate();
  void send_setpoint(double position_m, std::optional<std::uint32_t> actuator = {});
  // Sends an all-stop (no claim needed) for `actuator` (ALL_ACTUATORS: every one); the request
  // id it used.
  std::uint64_t send_all_stop(std::uint32_t actuator);
  // The AllStopResults of request `request_id` that arrive within `timeout`, up to `count`.
  std::vector<isa_v2_AllStopResult> all_stop_results(std::uint64_t request_id, std::size_t count,
                                                     std::chrono::milliseconds timeout);
  // The next Status of the actuator that satisfies pred.
  std::optional<isa_v2_Status> wait_status(std::chrono::milliseconds timeout,
                                           const std::function<bool(const isa_v2_Status&)>& pred);
  // The next telemetry sample of the actuator (the oldest the reader holds).
  std::optional<isa_v2_Telemetry> next_telemetry(std::chrono::milliseconds timeout);
  // A sample published after this call: the reader's backlog is dropped first.
  std::optional<isa_v2_Telemetry> fresh_telemetry(std::chrono::milliseconds timeout);

  std::uint64_t client_id() const { return client_id_; }
  std::uint64_t next_request_id() { return ++request_id_; }
  std::uint64_t last_request_id() const { return request_id_; }
  idl::Participant& participant() { return participant_; }
  idl::Writer<isa_v2_Setpoint>& setpoint_writer() { return setpoint_writer_; }

 private:
  std::uint64_t client_id_;
  std::string name_;
  std::uint32_t actuator_;
  std::uint64_t request_id_ = 0;
  std::uint64_t setpoint_sequence_ = 0;
  // Every MotionResult of ours taken so far, by request id (a wait for one takes others).
  std::vector<std::pair<std::uint64_t, MotionOutcome>> motion_results_;
  std::optional<MotionOutcome> find_motion_result(std::uint64_t request_id, bool end) const;
  void take_motion_results(std::chrono::milliseconds timeout, std::uint64_t request_id, bool end);
  idl::Participant participant_;
  idl::Topic<isa_v2_Status> status_topic_{participant_};
  idl::Topic<isa_v2_Telemetry> telemetry_topic_{participant_};
  idl::Topic<isa_v2_StateCommand> command_topic_{participant_};
  idl::Topic<isa_v2_StateCommandResult> result_topic_{participant_};
  idl::Topic<isa_v2_Setpoint> setpoint_topic_{participant_};
  idl::Topic<isa_v2_TuningRequest> tuning_topic_{participant_};
  idl::Topic<isa_v2_TuningResult> tuning_result_topic_{participant_};
  idl::Topic<isa_v2_OwnershipRequest> ownership_topic_{participant_};
  idl::Topic<isa_v2_OwnershipStatus> ownership_status_topic_{participant_};
  idl::Topic<isa_v2_MotionCommand> motion_topic_{participant_};
  idl::Topic<isa_v2_MotionResult> motion_result_topic_{participant_};
  idl::Reader<isa_v2_Status> status_reader_{participant_, status_topic_, 16};
  idl::Reader<isa_v2_Telemetry> telemetry_reader_{participant_, telemetry_topic_, 64};
  idl::Reader<isa_v2_StateCommandResult> result_reader_{participant_, result_topic_, 16};
  idl::Reader<isa_v2_TuningResult> tuning_result_reader_{participant_, tuning_result_topic_, 16};
  idl::Reader<isa_v2_OwnershipStatus> ownership_status_reader_{participant_,
                                                               ownership_status_topic_, 16};
  idl::Writer<isa_v2_StateCommand> command_writer_{participant_, command_topic_};
  idl::Writer<isa_v2_Setpoint> setpoint_writer_{participant_, setpoint_topic_};
  idl::Writer<isa_v2_TuningRequest> tuning_writer_{participant_, tuning_topic_};
  idl::Writer<isa_v2_OwnershipRequest> ownership_writer_{participant_, ownership_topic_};
  idl::Writer<isa_v2_MotionCommand> motion_writer_{participant_, motion_topic_};
  idl::Reader<isa_v2_MotionResult> motion_result_reader_{participant_, motion_result_topic_, 16};
  idl::Topic<isa_v2_AllStop> all_stop_topic_{participant_};
  idl::Topic<isa_v2_AllStopResult> all_stop_result_topic_{participant_};
  idl::Writer<isa_v2_AllStop> all_stop_writer_{participant_, all_stop_topic_};
  idl::Reader<isa_v2_AllStopResult> all_stop_result_reader_{participant_, all_stop_result_topic_,
                                                            16};
};

class ServiceProcess : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;

  // Edits the generated configuration (before start_service()).
  void edit_config(const std::string& pattern, const std::string& replacement);
  // Appends a copy of the configuration's actuator with another id and name.
  void add_actuator(std::uint32_t id, const std::string& name);
  // Starts isa-service on the configuration; `extra_args` go on its command line.
  void start_service(const std::vector<std::string>& extra_args = {});
  // Sends `signal` and returns the exit status (nullopt: it did not exit in time).
  std::optional<int> stop_service(int signal = SIGTERM);

  // The command line of one service on the configuration.
  std::vector<std::string> service_command(const std::vector<std::string>& extra_args) const;

  std::string xml_path_, config_path_;
  dds_domainid_t domain_ = 0;
  pid_t pid_ = -1;
  // Further services on the same configuration (start_other_service), always stopped.
  std::vector<pid_t> other_pids_;
  pid_t start_other_service();
};

}  // namespace isa::test
