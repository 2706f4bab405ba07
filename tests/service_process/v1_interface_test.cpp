// The frozen interface isa::v1 keeps working beside isa::v2: a client that speaks only v1
// (as one built from idl/isa.idl before v2 existed) reads Telemetry and Status, claims,
// commands and tunes, and is answered on the v1 topics; with dds.publish_v1: false the
// service is silent on them.
#include <cmath>

#include "isa/idl/bounded_text.hpp"
#include "service_fixture.hpp"

namespace isa::test {
namespace {

constexpr std::uint64_t kClientId = 0x5eed'0001;

// Every v1 endpoint such a client needs, on its own participant.
struct V1Client {
  explicit V1Client(dds_domainid_t domain) : participant(domain) {}

  idl::Participant participant;
  idl::Topic<isa_v1_Status> status_topic{participant};
  idl::Topic<isa_v1_Telemetry> telemetry_topic{participant};
  idl::Topic<isa_v1_OwnershipRequest> ownership_topic{participant};
  idl::Topic<isa_v1_OwnershipStatus> ownership_status_topic{participant};
  idl::Topic<isa_v1_StateCommand> command_topic{participant};
  idl::Topic<isa_v1_StateCommandResult> result_topic{participant};
  idl::Topic<isa_v1_TuningRequest> tuning_topic{participant};
  idl::Topic<isa_v1_TuningResult> tuning_result_topic{participant};
  idl::Reader<isa_v1_Status> status{participant, status_topic, 16};
  idl::Reader<isa_v1_Telemetry> telemetry{participant, telemetry_topic, 64};
  idl::Reader<isa_v1_OwnershipStatus> ownership_status{participant, ownership_status_topic, 16};
  idl::Reader<isa_v1_StateCommandResult> results{participant, result_topic, 16};
  idl::Reader<isa_v1_TuningResult> tuning_results{participant, tuning_result_topic, 16};
  idl::Writer<isa_v1_OwnershipRequest> ownership{participant, ownership_topic};
  idl::Writer<isa_v1_StateCommand> commands{participant, command_topic};
  idl::Writer<isa_v1_TuningRequest> tuning{participant, tuning_topic};
};

TEST_F(ServiceProcess, V1ClientReadsClaimsCommandsAndTunes) {
  start_service();
  V1Client c(domain_);
  ASSERT_TRUE(c.commands.wait_for_readers(1, DDS_SECS(20)));
  ASSERT_TRUE(c.ownership.wait_for_readers(1, DDS_SECS(20)));
  ASSERT_TRUE(c.tuning.wait_for_readers(1, DDS_SECS(20)));

  ASSERT_TRUE(wait_for(c.status, c.participant, 20s, [](const isa_v1_Status& s) {
    return s.actuator_id == kActuatorId && s.state == isa_v1_STATE_DISABLED &&
           s.loop.period_ns == 100'000 && std::string(s.actuator_name) == "rig";
  })) << "no v1 Status";
  std::uint64_t last_sequence = 0;
  int samples = 0;
  ASSERT_TRUE(wait_for(c.telemetry, c.participant, 5s, [&](const isa_v1_Telemetry& t) {
    EXPECT_GT(t.sequence_number, last_sequence);
    last_sequence = t.sequence_number;
    return t.actuator_id == kActuatorId && ++samples >= 50 && t.state == isa_v1_STATE_DISABLED &&
           t.piston_position_m > 0.0;
  })) << "no v1 Telemetry";

  isa_v1_OwnershipRequest claim{};
  claim.actuator_id = kActuatorId;
  claim.client_id = kClientId;
  claim.request_id = 1;
  claim.action = isa_v1_OWNERSHIP_CLAIM;
  idl::copy_text(claim.client_name, "v1-client");
  ASSERT_EQ(c.ownership.write(claim), DDS_RETCODE_OK);
  ASSERT_TRUE(wait_for(c.ownership_status, c.participant, 10s, [](const isa_v1_OwnershipStatus& o) {
    return o.owner_client_id == kClientId && o.last_code == isa_v1_RESULT_ACCEPTED;
  })) << "v1 claim not answered";

  isa_v1_StateCommand enable{};
  enable.actuator_id = kActuatorId;
  enable.client_id = kClientId;
  enable.request_id = 2;
  enable.command = isa_v1_STATE_COMMAND_ENABLE;
  ASSERT_EQ(c.commands.write(enable), DDS_RETCODE_OK);
  std::optional<isa_v1_StateCommandResult> result;
  ASSERT_TRUE(wait_for(c.results, c.participant, 10s, [&](const isa_v1_StateCommandResult& r) {
    if (r.client_id == kClientId && r.request_id == 2) result = r;
    return result.has_value();
  })) << "v1 state command not answered";
  EXPECT_EQ(result->code, isa_v1_RESULT_ACCEPTED) << result->reason;
  EXPECT_EQ(result->state_after, isa_v1_STATE_HOLD);

  // A v1 tuning request with an out-of-range lambda: rejected on the v1 result topic, naming
  // the field.
  isa_v1_TuningRequest tune{};
  tune.actuator_id = kActuatorId;
  tune.client_id = kClientId;
  tune.request_id = 3;
  tune.controller_kind = isa_v1_CONTROLLER_SLIDING_MODE;
  tune.demand_source = isa_v1_DEMAND_CONSTRAINED_TRAJECTORY;
  tune.has_smc = true;
  tune.smc = {2000.0, 500.0, 1.48, 0.32};
  ASSERT_EQ(c.tuning.write(tune), DDS_RETCODE_OK);
  std::optional<isa_v1_TuningResult> tuned;
  ASSERT_TRUE(wait_for(c.tuning_results, c.participant, 10s, [&](const isa_v1_TuningResult& r) {
    if (r.client_id == kClientId && r.request_id == 3) tuned = r;
    return tuned.has_value();
  })) << "v1 tuning request not answered";
  EXPECT_EQ(tuned->code, isa_v1_RESULT_REJECTED_INVALID) << tuned->reason;
  EXPECT_NE(std::string(tuned->reason).find("lambda_rad_s"), std::string::npos) << tuned->reason;

  // The same service state is on v2, with the publishing service named.
  TestClient v2(domain_, kClientId + 1, "v2-observer");
  ASSERT_TRUE(v2.wait_status(20s, [&](const isa_v2_Status& s) {
    return s.state == isa_v2_STATE_HOLD && s.owner_client_id == kClientId &&
           s.service_pid == static_cast<std::uint32_t>(pid_) && s.service_instance_id != 0 &&
           s.service_host[0] != '\0';
  }));
}

// v2 selects the SMC's gain inversion; Status shows it on v2; a v1 retune of the gains keeps
// it (v1 cannot name it).
TEST_F(ServiceProcess, GainInversionSelectedOverV2IsKeptByAV1Retune) {
  start_service();
  TestClient owner(domain_, kClientId, "v2-owner");
  ASSERT_TRUE(owner.connect(20s));
  ASSERT_TRUE(owner.ownership(isa_v2_OWNERSHIP_CLAIM));
  isa_v2_TuningRequest tune{};
  tune.actuator_id = kActuatorId;
  tune.controller_kind = isa_v2_CONTROLLER_SLIDING_MODE;
  tune.demand_source = isa_v2_DEMAND_CONSTRAINED_TRAJECTORY;
  tune.has_smc = true;
  tune.smc = {2 * M_PI * 40.0, 500.0, 1.48, 0.32, isa_v2_INVERSION_EXACT};
  const auto tuned = owner.tune(tune);
  ASSERT_TRUE(tuned);
  ASSERT_EQ(tuned->code, isa_v2_RESULT_ACCEPTED) << tuned->reason;
  ASSERT_TRUE(owner.wait_status(5s, [](const isa_v2_Status& s) {
    return s.smc.inversion == isa_v2_INVERSION_EXACT;
  })) << "Status does not show the exact inversion";
  ASSERT_TRUE(owner.ownership(isa_v2_OWNERSHIP_RELEASE));

  V1Client c(domain_);
  ASSERT_TRUE(c.ownership.wait_for_readers(1, DDS_SECS(20)));
  ASSERT_TRUE(c.tuning.wait_for_readers(1, DDS_SECS(20)));
  isa_v1_OwnershipRequest claim{};
  claim.actuator_id = kActuatorId;
  claim.client_id = kClientId + 7;
  claim.request_id = 1;
  claim.action = isa_v1_OWNERSHIP_CLAIM;
  ASSERT_EQ(c.ownership.write(claim), DDS_RETCODE_OK);
  ASSERT_TRUE(wait_for(c.ownership_status, c.participant, 10s, [](const isa_v1_OwnershipStatus& o) {
    return o.owner_client_id == kClientId + 7;
  }));
  isa_v1_TuningRequest v1{};
  v1.actuator_id = kActuatorId;
  v1.client_id = kClientId + 7;
  v1.request_id = 2;
  v1.controller_kind = isa_v1_CONTROLLER_SLIDING_MODE;
  v1.demand_source = isa_v1_DEMAND_CONSTRAINED_TRAJECTORY;
  v1.has_smc = true;
  v1.smc = {2 * M_PI * 42.0, 450.0, 1.48, 0.32};
  ASSERT_EQ(c.tuning.write(v1), DDS_RETCODE_OK);
  std::optional<isa_v1_TuningResult> result;
  ASSERT_TRUE(wait_for(c.tuning_results, c.participant, 10s, [&](const isa_v1_TuningResult& r) {
    if (r.client_id == kClientId + 7 && r.request_id == 2) result = r;
    return result.has_value();
  }));
  ASSERT_EQ(result->code, isa_v1_RESULT_ACCEPTED) << result->reason;
  EXPECT_TRUE(owner.wait_status(5s, [](const isa_v2_Status& s) {
    return std::abs(s.smc.eta_m_s3 - 450.0) < 1e-9 && s.smc.inversion == isa_v2_INVERSION_EXACT;
  })) << "the v1 retune reset the inversion";
}

TEST_F(ServiceProcess, PublishV1OffLeavesTheV1TopicsSilent) {
  edit_config("publish_v1: true", "publish_v1: false");
  start_service();
  V1Client c(domain_);
  TestClient v2(domain_, kClientId, "v2-observer");
  ASSERT_TRUE(
      v2.wait_status(20s, [](const isa_v2_Status& s) { return s.state == isa_v2_STATE_DISABLED; }));
  ASSERT_TRUE(v2.next_telemetry(5s).has_value());
  // Status is published at least every 0.5 s and telemetry at 1 kHz: 1.5 s of silence on v1
  // while v2 talks means v1 is off.
  EXPECT_FALSE(
      wait_for(c.status, c.participant, 1500ms, [](const isa_v1_Status&) { return true; }));
  EXPECT_FALSE(
      wait_for(c.telemetry, c.participant, 100ms, [](const isa_v1_Telemetry&) { return true; }));
  EXPECT_FALSE(c.commands.wait_for_readers(1, DDS_MSECS(100)));
}

}  // namespace
}  // namespace isa::test
