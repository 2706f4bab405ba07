// The RAII layer and the QoS table on a real Cyclone domain: two participants in this
// process, on loopback, on a domain id of this process's own. No sleeps: every wait is a
// waitset with a timeout.
#include "isa/idl/dds.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <thread>

#include "loopback.hpp"

namespace isa::idl {
namespace {

using test::kTimeout_ns;

class IdlDds : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { domain_ = test::use_private_loopback_domain(); }
  static dds_domainid_t domain_;
};
dds_domainid_t IdlDds::domain_ = 0;

isa_v2_Telemetry make_telemetry() {
  isa_v2_Telemetry t{};
  t.actuator_id = 7;
  t.sequence_number = 123456789012ull;
  t.sample_time_ns = -42;  // any value on the service's time base
  t.plant_time_s = 1.25;
  t.piston_position_m = 0.0123;
  t.position_sample_count = 99;
  t.spool_position_m = -1.5e-4;
  t.force_N = -2500.5;
  t.supply_pressure_Pa = 210e5;
  t.return_pressure_Pa = 1e5;
  t.chamber_pressure_1_Pa = 120e5;
  t.chamber_pressure_2_Pa = 80e5;
  t.motor_current_A = 0.35;
  t.sensor_saturation = isa_v2_SATURATED_FORCE | isa_v2_SATURATED_MOTOR_CURRENT;
  t.estimated_position_m = 0.0124;
  t.estimated_velocity_m_s = 0.1;
  t.estimated_acceleration_m_s2 = -3.0;
  t.estimated_mass_ratio = 1.05;
  t.demand_position_m = 0.02;
  t.demand_velocity_m_s = 0.2;
  t.demand_acceleration_m_s2 = 4.0;
  t.demand_jerk_m_s3 = 500.0;
  t.controller_kind = isa_v2_CONTROLLER_LINEAR;
  t.spool_command_m = 2e-4;
  t.transfer_offset_m = -1e-6;
  t.surface_m_s2 = 12.5;
  t.boundary_layer_m_s2 = 3.5;
  t.switching_gain_m_s3 = 800.0;
  t.equivalent_control_m_s3 = -60.0;
  t.inversion_region = 4;
  t.state = isa_v2_STATE_STOPPING;
  t.active_faults = isa_v2_FAULT_FOLLOWING_ERROR;
  t.limit_flags = isa_v2_LIMIT_SPOOL_SATURATED | isa_v2_LIMIT_SOFT_STROKE;
  return t;
}

void expect_equal(const isa_v2_Telemetry& a, const isa_v2_Telemetry& b) {
#define ISA_EXPECT_FIELD(f) EXPECT_EQ(a.f, b.f) << #f
  ISA_EXPECT_FIELD(actuator_id);
  ISA_EXPECT_FIELD(sequence_number);
  ISA_EXPECT_FIELD(sample_time_ns);
  ISA_EXPECT_FIELD(plant_time_s);
  ISA_EXPECT_FIELD(piston_position_m);
  ISA_EXPECT_FIELD(position_sample_count);
  ISA_EXPECT_FIELD(spool_position_m);
  ISA_EXPECT_FIELD(force_N);
  ISA_EXPECT_FIELD(supply_pressure_Pa);
  ISA_EXPECT_FIELD(return_pressure_Pa);
  ISA_EXPECT_FIELD(chamber_pressure_1_Pa);
  ISA_EXPECT_FIELD(chamber_pressure_2_Pa);
  ISA_EXPECT_FIELD(motor_current_A);
  ISA_EXPECT_FIELD(sensor_saturation);
  ISA_EXPECT_FIELD(estimated_position_m);
  ISA_EXPECT_FIELD(estimated_velocity_m_s);
  ISA_EXPECT_FIELD(estimated_acceleration_m_s2);
  ISA_EXPECT_FIELD(estimated_mass_ratio);
  ISA_EXPECT_FIELD(demand_position_m);
  ISA_EXPECT_FIELD(demand_velocity_m_s);
  ISA_EXPECT_FIELD(demand_acceleration_m_s2);
  ISA_EXPECT_FIELD(demand_jerk_m_s3);
  ISA_EXPECT_FIELD(controller_kind);
  ISA_EXPECT_FIELD(spool_command_m);
  ISA_EXPECT_FIELD(transfer_offset_m);
  ISA_EXPECT_FIELD(surface_m_s2);
  ISA_EXPECT_FIELD(boundary_layer_m_s2);
  ISA_EXPECT_FIELD(switching_gain_m_s3);
  ISA_EXPECT_FIELD(equivalent_control_m_s3);
  ISA_EXPECT_FIELD(inversion_region);
  ISA_EXPECT_FIELD(state);
  ISA_EXPECT_FIELD(active_faults);
  ISA_EXPECT_FIELD(limit_flags);
#undef ISA_EXPECT_FIELD
}

TEST_F(IdlDds, TelemetryRoundTripBetweenTwoParticipants) {
  Participant service(domain_);
  Participant client(domain_);
  Topic<isa_v2_Telemetry> service_topic(service);
  Topic<isa_v2_Telemetry> client_topic(client);
  Writer<isa_v2_Telemetry> writer(service, service_topic);
  Reader<isa_v2_Telemetry> reader(client, client_topic, 8);

  ASSERT_TRUE(writer.wait_for_readers(1, kTimeout_ns));
  ASSERT_TRUE(reader.wait_for_writers(1, kTimeout_ns));

  const isa_v2_Telemetry sent = make_telemetry();
  ASSERT_EQ(writer.write(sent), DDS_RETCODE_OK);
  ASSERT_TRUE(test::wait_for_data(client, reader.handle(), kTimeout_ns));
  ASSERT_EQ(reader.take(), 1);
  ASSERT_TRUE(reader.valid(0));
  expect_equal(reader.sample(0), sent);

  int valid = 0;
  reader.for_each_valid([&](const isa_v2_Telemetry& t, const dds_sample_info_t&) {
    EXPECT_EQ(t.actuator_id, 7u);
    ++valid;
  });
  EXPECT_EQ(valid, 1);
  EXPECT_EQ(reader.take(), 0);  // nothing left
}

TEST_F(IdlDds, StatusWrittenBeforeALateReaderJoinsIsReceived) {
  Participant service(domain_);
  Topic<isa_v2_Status> service_topic(service);
  Writer<isa_v2_Status> writer(service, service_topic);

  isa_v2_Status status{};
  status.actuator_id = 3;
  std::strcpy(status.actuator_name, "left-knee");
  status.state = isa_v2_STATE_HOLD;
  status.previous_state = isa_v2_STATE_DISABLED;
  std::strcpy(status.transition_reason, "enable command");
  status.latched_faults = isa_v2_FAULT_SUPPLY_PRESSURE_LOSS;
  status.smc.lambda_rad_s = 282.7;
  status.linear.dual_gain_compensation = true;
  status.backend = isa_v2_BACKEND_SIMULATED;
  status.loop.period_ns = 100'000;
  status.loop.late_cycles = 17;
  ASSERT_EQ(writer.write(status), DDS_RETCODE_OK);  // nobody listens yet

  Participant client(domain_);
  Topic<isa_v2_Status> client_topic(client);
  Reader<isa_v2_Status> reader(client, client_topic, 4);
  ASSERT_TRUE(test::wait_for_data(client, reader.handle(), kTimeout_ns));
  ASSERT_EQ(reader.take(), 1);
  ASSERT_TRUE(reader.valid(0));
  const isa_v2_Status& got = reader.sample(0);
  EXPECT_EQ(got.actuator_id, 3u);
  EXPECT_STREQ(got.actuator_name, "left-knee");
  EXPECT_EQ(got.state, isa_v2_STATE_HOLD);
  EXPECT_EQ(got.previous_state, isa_v2_STATE_DISABLED);
  EXPECT_STREQ(got.transition_reason, "enable command");
  EXPECT_EQ(got.latched_faults, static_cast<uint32_t>(isa_v2_FAULT_SUPPLY_PRESSURE_LOSS));
  EXPECT_EQ(got.smc.lambda_rad_s, 282.7);
  EXPECT_TRUE(got.linear.dual_gain_compensation);
  EXPECT_EQ(got.backend, isa_v2_BACKEND_SIMULATED);
  EXPECT_EQ(got.loop.period_ns, 100'000);
  EXPECT_EQ(got.loop.late_cycles, 17u);
}

TEST_F(IdlDds, BoundedSequenceRoundTripsAndAnOverlongOneIsRejected) {
  Participant service(domain_);
  Participant client(domain_);
  Topic<isa_v2_MotionResult> service_topic(service);
  Topic<isa_v2_MotionResult> client_topic(client);
  Writer<isa_v2_MotionResult> writer(service, service_topic);
  Reader<isa_v2_MotionResult> reader(client, client_topic, 4);
  ASSERT_TRUE(writer.wait_for_readers(1, kTimeout_ns));

  std::vector<isa_v2_SweepPoint> points(isa_v2_MAX_SWEEP_POINTS + 1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    points[i] = {1.0 + static_cast<double>(i), 1.0 / (1.0 + static_cast<double>(i)), -0.01 * i};
  }
  isa_v2_MotionResult result{};
  result.actuator_id = 1;
  result.request_id = 5;
  result.code = isa_v2_RESULT_COMPLETED;
  result.sweep._buffer = points.data();
  result.sweep._length = isa_v2_MAX_SWEEP_POINTS + 1;
  result.sweep._maximum = isa_v2_MAX_SWEEP_POINTS + 1;
  result.sweep._release = false;
  EXPECT_EQ(writer.write(result), DDS_RETCODE_BAD_PARAMETER);  // bound enforced, no throw

  result.sweep._length = 3;
  ASSERT_EQ(writer.write(result), DDS_RETCODE_OK);
  ASSERT_TRUE(test::wait_for_data(client, reader.handle(), kTimeout_ns));
  ASSERT_EQ(reader.take(), 1);
  const isa_v2_MotionResult& got = reader.sample(0);
  ASSERT_EQ(got.sweep._length, 3u);
  EXPECT_EQ(got.sweep._buffer[2].frequency_Hz, 3.0);
  EXPECT_EQ(got.sweep._buffer[2].phase_rad, -0.02);
  EXPECT_EQ(got.code, isa_v2_RESULT_COMPLETED);
}

TEST_F(IdlDds, GuardConditionWakesAWaitSetForShutdown) {
  Participant participant(domain_);
  GuardCondition shutdown(participant);
  WaitSet waitset(participant);
  waitset.attach(shutdown.handle(), 42);

  EXPECT_EQ(waitset.wait(DDS_MSECS(1)), 0);  // nothing yet: times out
  std::thread stopper([&] { shutdown.trigger(); });
  const dds_return_t n = waitset.wait(kTimeout_ns);
  stopper.join();
  ASSERT_EQ(n, 1);
  EXPECT_EQ(waitset.triggered(0), 42);
  EXPECT_TRUE(shutdown.triggered());
  EXPECT_EQ(shutdown.reset(), DDS_RETCODE_OK);
  EXPECT_FALSE(shutdown.triggered());
}

TEST_F(IdlDds, ConstructionErrorsThrowWithCycloneText) {
  try {
    check(DDS_RETCODE_BAD_PARAMETER, "dds_create_writer");
    FAIL() << "no throw";
  } catch (const DdsError& e) {
    EXPECT_EQ(e.code(), DDS_RETCODE_BAD_PARAMETER);
    EXPECT_NE(std::string(e.what()).find("dds_create_writer: Bad Parameter"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(check(5, "positive handles pass"), 5);
  EXPECT_THROW(Participant(DDS_DOMAIN_DEFAULT - 5), DdsError);
}

// A client that is killed (no clean unregister) loses its claim's liveliness within about a
// second: the ownership lease the service relies on.
TEST_F(IdlDds, KilledWriterIsNoticedWithinTheLivelinessLease) {
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The client: claims actuator 9 and then waits to be killed.
    close(ready[0]);
    Participant participant(domain_);
    Topic<isa_v2_OwnershipRequest> topic(participant);
    Writer<isa_v2_OwnershipRequest> writer(participant, topic);
    isa_v2_OwnershipRequest claim{};
    claim.actuator_id = 9;
    claim.client_id = 0x1234;
    claim.action = isa_v2_OWNERSHIP_CLAIM;
    std::strcpy(claim.client_name, "killed-client");
    if (writer.write(claim) != DDS_RETCODE_OK) _exit(1);
    const char byte = 1;
    if (write(ready[1], &byte, 1) != 1) _exit(2);
    for (;;) pause();
  }
  close(ready[1]);
  char byte = 0;
  ASSERT_EQ(read(ready[0], &byte, 1), 1);
  close(ready[0]);

  Participant service(domain_);
  Topic<isa_v2_OwnershipRequest> topic(service);
  Reader<isa_v2_OwnershipRequest> reader(service, topic, 4);
  // Transient-local: the claim written before this reader existed arrives.
  ASSERT_TRUE(test::wait_for_data(service, reader.handle(), kTimeout_ns));
  ASSERT_EQ(reader.take(), 1);
  ASSERT_TRUE(reader.valid(0));
  EXPECT_EQ(reader.sample(0).client_id, 0x1234u);
  EXPECT_STREQ(reader.sample(0).client_name, "killed-client");

  const auto killed = std::chrono::steady_clock::now();
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int wstatus = 0;
  ASSERT_EQ(waitpid(child, &wstatus, 0), child);

  // When the lease expires the instance stops being alive: an invalid sample. (Cyclone
  // reports NOT_ALIVE_DISPOSED: the lost writer auto-disposes its instances.)
  ASSERT_TRUE(test::wait_for_data(service, reader.handle(), kTimeout_ns));
  const double noticed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  ASSERT_EQ(reader.take(), 1);
  EXPECT_FALSE(reader.valid(0));
  EXPECT_NE(reader.info(0).instance_state, DDS_IST_ALIVE);
  EXPECT_LT(noticed_s, 2.0);
  std::printf("killed writer noticed after %.3f s (lease 1 s)\n", noticed_s);
}

}  // namespace
}  // namespace isa::idl
