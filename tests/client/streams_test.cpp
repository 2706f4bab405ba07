// The setpoint stream and the telemetry subscription on loopback, in process: sequence
// numbers and client_id stamped, actuators selected, interrupt() ends a wait, and the
// streaming calls allocate nothing (AllocationCounter counts operator new; Cyclone itself is
// C and allocates with malloc, which this does not see).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "allocation_counter.hpp"
#include "isa/client/client.hpp"
#include "isa/client/setpoint_stream.hpp"
#include "isa/client/telemetry_subscription.hpp"
#include "loopback.hpp"

namespace {

using namespace std::chrono_literals;
using isa::control::testing::AllocationCounter;

class ClientStreams : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { domain_ = isa::idl::test::use_private_loopback_domain(); }
  static dds_domainid_t domain_;
};
dds_domainid_t ClientStreams::domain_ = 0;

TEST_F(ClientStreams, SetpointsNumberedAndStampedWithoutAllocating) {
  isa::idl::Participant service(domain_);
  isa::idl::Topic<isa_v2_Setpoint> topic(service);
  isa::idl::Reader<isa_v2_Setpoint> reader(service, topic, 64);
  isa::client::Client client(domain_);
  isa::client::SetpointStream stream(client, 3);
  ASSERT_TRUE(stream.wait_for_service(5s));
  ASSERT_TRUE(reader.wait_for_writers(1, DDS_SECS(5)));

  constexpr int kCount = 20;
  AllocationCounter allocations;
  for (int i = 0; i < kCount; ++i) {
    isa::client::SetpointSample sample;
    sample.position_m = 0.05 + i * 1e-4;
    sample.use_generator = false;
    ASSERT_GE(stream.send(sample), 0);
  }
  EXPECT_EQ(allocations.allocations(), 0);
  EXPECT_EQ(stream.last_sequence_number(), static_cast<std::uint64_t>(kCount));

  std::vector<isa_v2_Setpoint> received;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (received.size() < kCount && std::chrono::steady_clock::now() < deadline) {
    isa::idl::test::wait_for_data(service, reader.handle(), DDS_MSECS(100));
    reader.take();
    reader.for_each_valid(
        [&](const isa_v2_Setpoint& s, const dds_sample_info_t&) { received.push_back(s); });
  }
  ASSERT_EQ(received.size(), static_cast<std::size_t>(kCount));  // loopback, in process
  for (int i = 0; i < kCount; ++i) {
    EXPECT_EQ(received[i].sequence_number, static_cast<std::uint64_t>(i + 1));
    EXPECT_EQ(received[i].client_id, client.client_id());
    EXPECT_EQ(received[i].actuator_id, 3u);
    EXPECT_DOUBLE_EQ(received[i].position_m, 0.05 + i * 1e-4);
    EXPECT_FALSE(received[i].use_generator);
  }
}

TEST_F(ClientStreams, TelemetrySelectsActuatorsAndTakesWithoutAllocating) {
  isa::idl::Participant service(domain_);
  isa::idl::Topic<isa_v2_Telemetry> topic(service);
  isa::idl::Writer<isa_v2_Telemetry> writer(service, topic);
  isa::client::Client client(domain_);
  isa::client::TelemetrySubscription only_two(client, {2});
  isa::client::TelemetrySubscription all(client);
  ASSERT_TRUE(only_two.wait_for_service(5s));
  ASSERT_TRUE(all.wait_for_service(5s));
  ASSERT_TRUE(writer.wait_for_readers(2, DDS_SECS(5)));

  constexpr std::uint64_t kPerActuator = 10;  // within keep-last 32
  for (std::uint64_t seq = 1; seq <= kPerActuator; ++seq) {
    for (std::uint32_t id : {1u, 2u, 3u}) {
      isa_v2_Telemetry t{};
      t.actuator_id = id;
      t.sequence_number = seq;
      ASSERT_GE(writer.write(t), 0);
    }
  }

  std::vector<isa_v2_Telemetry> two, every;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while ((two.size() < kPerActuator || every.size() < 3 * kPerActuator) &&
         std::chrono::steady_clock::now() < deadline) {
    only_two.wait(50ms);
    AllocationCounter allocations;
    const auto batch_two = only_two.take();
    const auto batch_all = all.take();
    EXPECT_EQ(allocations.allocations(), 0);
    two.insert(two.end(), batch_two.begin(), batch_two.end());
    every.insert(every.end(), batch_all.begin(), batch_all.end());
  }
  ASSERT_EQ(two.size(), kPerActuator);
  for (std::size_t i = 0; i < two.size(); ++i) {
    EXPECT_EQ(two[i].actuator_id, 2u);
    EXPECT_EQ(two[i].sequence_number, i + 1);
  }
  EXPECT_EQ(every.size(), 3 * kPerActuator);
}

TEST_F(ClientStreams, InterruptEndsAWaitFromAnotherThread) {
  isa::client::Client client(domain_);
  isa::client::TelemetrySubscription telemetry(client);
  EXPECT_FALSE(telemetry.wait(10ms));  // nothing published: times out
  std::thread other([&] { telemetry.interrupt(); });
  // A wait that missed the interrupt would outlast the test's 60 s TIMEOUT.
  EXPECT_FALSE(telemetry.wait(120s));
  other.join();
  EXPECT_TRUE(telemetry.interrupted());
  EXPECT_FALSE(telemetry.wait(120s));  // and stays interrupted
}

}  // namespace
