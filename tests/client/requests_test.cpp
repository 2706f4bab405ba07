// Requests and their results against an in-process fake service: results are matched by
// client_id + request_id (others' results and stale ids are ignored), request ids strictly
// increase over all kinds, a motion's ACCEPTED and end are told apart even when they arrive
// together, an unknown actuator and a silent service give their own errors.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <mutex>

#include "fake_service.hpp"
#include "isa/client/client.hpp"
#include "isa/client/errors.hpp"
#include "loopback.hpp"

namespace {

using namespace std::chrono_literals;
using isa::client::test::FakeService;
using isa::client::test::MotionAnswer;

constexpr std::uint32_t kActuator = 1;
constexpr std::uint64_t kOtherClient = 0xabcdef;

isa_v2_StateCommandResult state_result(const isa_v2_StateCommand& c, std::uint64_t client,
                                       std::uint64_t request, isa_v2_ResultCode code) {
  isa_v2_StateCommandResult r{};
  r.actuator_id = c.actuator_id;
  r.client_id = client;
  r.request_id = request;
  r.code = code;
  r.state_before = isa_v2_STATE_DISABLED;
  r.state_after = code == isa_v2_RESULT_ACCEPTED ? isa_v2_STATE_HOLD : isa_v2_STATE_DISABLED;
  return r;
}

class ClientRequests : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { domain_ = isa::idl::test::use_private_loopback_domain(); }
  static dds_domainid_t domain_;
};
dds_domainid_t ClientRequests::domain_ = 0;

TEST_F(ClientRequests, StateResultMatchedByClientAndRequestId) {
  // Every command gets a result for another client, one with a later request id, and one
  // from a service that does not host the actuator (all REJECTED: must be ignored) before
  // its own.
  FakeService service(
      domain_,
      [](const isa_v2_StateCommand& c) {
        return std::vector{
            state_result(c, kOtherClient, c.request_id, isa_v2_RESULT_REJECTED_STATE),
            state_result(c, c.client_id, c.request_id + 100, isa_v2_RESULT_REJECTED_BUSY),
            state_result(c, c.client_id, c.request_id, isa_v2_RESULT_REJECTED_UNKNOWN_ACTUATOR),
            state_result(c, c.client_id, c.request_id, isa_v2_RESULT_ACCEPTED)};
      },
      nullptr, nullptr);
  service.publish_status(kActuator);
  isa::client::Client client(domain_, "test");
  for (int i = 0; i < 3; ++i) {
    const isa::client::StateCommandResult r =
        client.command(kActuator, isa_v2_STATE_COMMAND_ENABLE, 5s);
    EXPECT_EQ(r.code, isa_v2_RESULT_ACCEPTED) << r.reason;
    EXPECT_EQ(r.state_after, isa_v2_STATE_HOLD);
  }
  EXPECT_EQ(service.request_ids(), (std::vector<std::uint64_t>{1, 2, 3}));
}

TEST_F(ClientRequests, OnlyANotHostedAnswerIsReturnedAtTheDeadline) {
  FakeService service(
      domain_,
      [](const isa_v2_StateCommand& c) {
        return std::vector{
            state_result(c, c.client_id, c.request_id, isa_v2_RESULT_REJECTED_UNKNOWN_ACTUATOR)};
      },
      nullptr, nullptr);
  service.publish_status(kActuator);
  isa::client::Client client(domain_);
  const isa::client::StateCommandResult r =
      client.command(kActuator, isa_v2_STATE_COMMAND_ENABLE, 300ms);
  EXPECT_EQ(r.code, isa_v2_RESULT_REJECTED_UNKNOWN_ACTUATOR);
}

TEST_F(ClientRequests, UnknownActuatorIsNamed) {
  FakeService service(
      domain_,
      [](const isa_v2_StateCommand& c) {
        return std::vector{state_result(c, c.client_id, c.request_id, isa_v2_RESULT_ACCEPTED)};
      },
      nullptr, nullptr);
  service.publish_status(kActuator);
  isa::client::Client client(domain_);
  ASSERT_TRUE(client.wait_for_status(kActuator, 5s).has_value());
  try {
    client.command(7, isa_v2_STATE_COMMAND_ENABLE, 300ms);
    FAIL() << "no UnknownActuatorError";
  } catch (const isa::client::UnknownActuatorError& e) {
    EXPECT_EQ(e.actuator_id(), 7u);
    EXPECT_NE(std::string(e.what()).find("actuator_id = 7"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(service.request_ids().empty());  // nothing was sent
}

TEST_F(ClientRequests, SilentServiceTimesOut) {
  // Reads state commands but never answers; publishes Status, so the actuator is known.
  FakeService service(
      domain_, [](const isa_v2_StateCommand&) { return std::vector<isa_v2_StateCommandResult>{}; },
      nullptr, nullptr);
  service.publish_status(kActuator);
  isa::client::Client client(domain_);
  try {
    client.command(kActuator, isa_v2_STATE_COMMAND_ENABLE, 300ms);
    FAIL() << "no TimeoutError";
  } catch (const isa::client::TimeoutError& e) {
    EXPECT_NE(std::string(e.what()).find("no answer"), std::string::npos) << e.what();
  }
}

TEST_F(ClientRequests, NoServiceForTheTopicTimesOut) {
  FakeService service(domain_, nullptr, nullptr, nullptr);  // Status only
  service.publish_status(kActuator);
  isa::client::Client client(domain_);
  try {
    client.command(kActuator, isa_v2_STATE_COMMAND_ENABLE, 300ms);
    FAIL() << "no TimeoutError";
  } catch (const isa::client::TimeoutError& e) {
    EXPECT_NE(std::string(e.what()).find("isa/v2/state_command"), std::string::npos) << e.what();
  }
}

TEST_F(ClientRequests, MotionAcceptedThenCompletedWithSweepPoints) {
  FakeService service(
      domain_, nullptr,
      [](const isa_v2_MotionCommand& c) {
        MotionAnswer done{c.request_id,
                          isa_v2_RESULT_COMPLETED,
                          {{2.0, 1.0, -0.1}, {20.0, 0.9, -0.8}, {80.0, 0.5, -2.0}}};
        return std::vector{MotionAnswer{c.request_id, isa_v2_RESULT_ACCEPTED, {}}, done};
      },
      nullptr);
  service.publish_status(kActuator);
  isa::client::Client client(domain_);
  const isa::client::MotionResult r =
      client.run_motion(kActuator, isa::client::sweep(0.05, 0.001, 2.0, 80.0, 3), 5s, 5s);
  EXPECT_EQ(r.code, isa_v2_RESULT_COMPLETED) << r.reason;
  ASSERT_EQ(r.sweep.size(), 3u);
  EXPECT_DOUBLE_EQ(r.sweep[1].frequency_Hz, 20.0);
  EXPECT_DOUBLE_EQ(r.sweep[1].gain, 0.9);
  EXPECT_DOUBLE_EQ(r.sweep[2].phase_rad, -2.0);
}

TEST_F(ClientRequests, StopDoesNotSwallowTheEndOfTheMotionItStops) {
  // A sine is only ACCEPTED; the STOP's answers carry the sine's ABORTED first.
  std::atomic<std::uint64_t> sine_request{0};
  FakeService service(
      domain_, nullptr,
      [&](const isa_v2_MotionCommand& c) {
        if (c.kind == isa_v2_MOTION_SINE) {
          sine_request = c.request_id;
          return std::vector{MotionAnswer{c.request_id, isa_v2_RESULT_ACCEPTED, {}}};
        }
        return std::vector{MotionAnswer{sine_request, isa_v2_RESULT_ABORTED, {}},
                           MotionAnswer{c.request_id, isa_v2_RESULT_ACCEPTED, {}},
                           MotionAnswer{c.request_id, isa_v2_RESULT_COMPLETED, {}}};
      },
      nullptr);
  service.publish_status(kActuator);
  isa::client::Client client(domain_);
  isa::client::PendingMotion sine =
      client.start_motion(kActuator, isa::client::sine(0.05, 0.001, 5.0, 0.0), 5s);
  ASSERT_TRUE(sine.accepted());
  EXPECT_FALSE(client.poll_motion(sine));
  const isa::client::MotionResult stop = client.run_motion(kActuator, isa::client::stop(), 5s, 5s);
  EXPECT_EQ(stop.code, isa_v2_RESULT_COMPLETED);
  EXPECT_EQ(client.wait_motion(sine, 1s).code, isa_v2_RESULT_ABORTED);
}

TEST_F(ClientRequests, ClaimAcceptedAndRejectedWithTheOwnersName) {
  std::atomic<std::uint64_t> owner{0};
  FakeService service(domain_, nullptr, nullptr, [&](const isa_v2_OwnershipRequest& request) {
    isa_v2_OwnershipStatus s{};
    s.actuator_id = request.actuator_id;
    s.last_client_id = request.client_id;
    s.last_request_id = request.request_id;
    if (owner == 0 || owner == request.client_id) {
      owner = request.client_id;
      s.last_code = isa_v2_RESULT_ACCEPTED;
    } else {
      s.last_code = isa_v2_RESULT_REJECTED_NOT_OWNER;
      std::snprintf(s.last_reason, sizeof s.last_reason, "owned by first");
    }
    s.owner_client_id = owner;
    std::snprintf(s.owner_name, sizeof s.owner_name, "first");
    return std::vector{s};
  });
  service.publish_status(kActuator);
  isa::client::Client first(domain_, "first");
  isa::client::Client second(domain_, "second");
  const isa::client::OwnershipResult claimed = first.claim(kActuator, 5s);
  EXPECT_EQ(claimed.code, isa_v2_RESULT_ACCEPTED);
  EXPECT_EQ(claimed.owner_client_id, first.client_id());
  const isa::client::OwnershipResult refused = second.claim(kActuator, 5s);
  EXPECT_EQ(refused.code, isa_v2_RESULT_REJECTED_NOT_OWNER);
  EXPECT_EQ(refused.reason, "owned by first");
  EXPECT_EQ(refused.owner_client_id, first.client_id());
  EXPECT_EQ(first.claim(kActuator, 5s).code, isa_v2_RESULT_ACCEPTED);  // idempotent
}

TEST_F(ClientRequests, ReleaseIsAnsweredOnlyByTheAnswerToIt) {
  // Issue 10 item 11: a non-owner's release. The fake first writes an older status (another
  // client owns it, after that client's own request), then, 50 ms later, the answer to ours:
  // REJECTED_NOT_OWNER. The older one must not be taken for the answer.
  FakeService service(domain_, nullptr, nullptr, [&](const isa_v2_OwnershipRequest& request) {
    isa_v2_OwnershipStatus older{};
    older.actuator_id = request.actuator_id;
    older.owner_client_id = kOtherClient;
    older.last_client_id = kOtherClient;
    older.last_request_id = 7;
    older.last_code = isa_v2_RESULT_ACCEPTED;
    isa_v2_OwnershipStatus answer = older;
    answer.last_client_id = request.client_id;
    answer.last_request_id = request.request_id;
    answer.last_code = isa_v2_RESULT_REJECTED_NOT_OWNER;
    std::snprintf(answer.last_reason, sizeof answer.last_reason, "owned by another");
    return std::vector{older, answer};
  });
  service.publish_status(kActuator);
  isa::client::Client client(domain_, "not-the-owner");
  const isa::client::OwnershipResult released = client.release(kActuator, 5s);
  EXPECT_EQ(released.code, isa_v2_RESULT_REJECTED_NOT_OWNER) << released.reason;
  EXPECT_EQ(released.reason, "owned by another");
  EXPECT_EQ(released.owner_client_id, kOtherClient);
}

isa_v2_AllStopResult stopped(const isa_v2_AllStop& stop, std::uint32_t actuator_id,
                             std::uint64_t client_id) {
  isa_v2_AllStopResult r{};
  r.actuator_id = actuator_id;
  r.client_id = client_id;
  r.request_id = stop.request_id;
  r.code = isa_v2_RESULT_ACCEPTED;
  r.state_before = isa_v2_STATE_ACTIVE;
  r.state_after = isa_v2_STATE_STOPPING;
  return r;
}

TEST_F(ClientRequests, AllStopCollectsAnAnswerPerActuator) {
  // Two actuators; every all-stop is also answered for another client (to be ignored).
  std::vector<std::uint32_t> addressed;
  std::mutex mutex;
  FakeService service(domain_, nullptr, nullptr, nullptr, [&](const isa_v2_AllStop& stop) {
    std::lock_guard lock(mutex);
    addressed.push_back(stop.actuator_id);
    std::vector<isa_v2_AllStopResult> answers{stopped(stop, kActuator, kOtherClient)};
    for (const std::uint32_t id : {kActuator, kActuator + 1})
      if (stop.actuator_id == isa_v2_ALL_ACTUATORS || stop.actuator_id == id)
        answers.push_back(stopped(stop, id, stop.client_id));
    return answers;
  });
  service.publish_status(kActuator);
  service.publish_status(kActuator + 1);
  isa::client::Client client(domain_, "operator");
  const std::vector<isa::client::AllStopResult> all = client.all_stop(isa_v2_ALL_ACTUATORS, 5s);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_NE(all[0].actuator_id, all[1].actuator_id);
  for (const isa::client::AllStopResult& r : all) {
    EXPECT_EQ(r.code, isa_v2_RESULT_ACCEPTED);
    EXPECT_EQ(r.state_after, isa_v2_STATE_STOPPING);
  }
  const std::vector<isa::client::AllStopResult> one = client.all_stop(kActuator + 1, 5s);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].actuator_id, kActuator + 1);
  std::lock_guard lock(mutex);
  EXPECT_EQ(addressed, (std::vector<std::uint32_t>{isa_v2_ALL_ACTUATORS, kActuator + 1}));
}

TEST_F(ClientRequests, TwoServicesPublishingOneIdAreSeen) {
  FakeService first(domain_, nullptr, nullptr, nullptr);
  FakeService second(domain_, nullptr, nullptr, nullptr);
  isa::client::Client client(domain_, "observer");
  std::vector<isa::client::ActuatorInfo> seen;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  do {  // both publish again and again, as services do (every 0.5 s, each at its own phase)
    first.publish_status(kActuator, 11);
    client.discover(200ms, 100ms);
    second.publish_status(kActuator, 22);
    seen = client.discover(200ms, 100ms);
  } while ((seen.empty() || seen[0].other_publishers.empty()) &&
           std::chrono::steady_clock::now() < deadline);
  ASSERT_EQ(seen.size(), 1u);
  ASSERT_EQ(seen[0].other_publishers.size(), 1u);
  EXPECT_NE(seen[0].other_publishers[0].service_instance_id, seen[0].status.service_instance_id);
}

}  // namespace
