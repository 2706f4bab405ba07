// The QoS mismatch monitor (issue 10 item 7): a writer the service's reader refuses for its
// QoS is named (GUID, participant, what it offers and what is required), a matching writer
// is not, and one writer is reported once per repeat interval.
#include "qos_mismatch_monitor.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "isa/idl/dds.hpp"
#include "loopback.hpp"

namespace isa::daemon {
namespace {

using namespace std::chrono_literals;

// A writer of the state command topic on `participant` with the interface's QoS, its
// liveliness replaced by `kind`/`lease`.
dds_entity_t state_command_writer(const idl::Participant& participant,
                                  const idl::Topic<isa_v2_StateCommand>& topic,
                                  dds_liveliness_kind_t kind, dds_duration_t lease) {
  const idl::Qos qos = idl::make_qos(idl::profile_of<isa_v2_StateCommand>());
  dds_qset_liveliness(qos.get(), kind, lease);
  return idl::check(dds_create_writer(participant.handle(), topic.handle(), qos.get(), nullptr),
                    "writer");
}

// Polls `monitor` until it reported something or `timeout` passed; the reports.
std::vector<std::string> poll_for_reports(QosMismatchMonitor& monitor,
                                          std::vector<std::string>& reports,
                                          std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::int64_t now_ns = 0;
  while (reports.empty() && std::chrono::steady_clock::now() < deadline) {
    monitor.poll(now_ns += 10'000'000);
    std::this_thread::sleep_for(10ms);
  }
  return reports;
}

class QosMismatchMonitorTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { domain_ = idl::test::use_private_loopback_domain(); }
  static dds_domainid_t domain_;

  idl::Participant service_{domain_};
  idl::Topic<isa_v2_StateCommand> service_topic_{service_};
  idl::Reader<isa_v2_StateCommand> reader_{service_, service_topic_, 4};
  std::vector<std::string> reports_;
  QosMismatchMonitor monitor_{service_.handle(),
                              {reader_.handle()},
                              [this](const std::string& line) { reports_.push_back(line); },
                              1'000'000'000};
  idl::Participant client_{domain_};
  idl::Topic<isa_v2_StateCommand> client_topic_{client_};
};
dds_domainid_t QosMismatchMonitorTest::domain_ = 0;

TEST_F(QosMismatchMonitorTest, NamesAWriterWithInfiniteLiveliness) {
  const dds_entity_t writer =
      state_command_writer(client_, client_topic_, DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
  const std::vector<std::string> reports = poll_for_reports(monitor_, reports_, 5s);
  ASSERT_EQ(reports.size(), 1u);
  dds_guid_t writer_guid{}, participant_guid{};
  ASSERT_EQ(dds_get_guid(writer, &writer_guid), DDS_RETCODE_OK);
  ASSERT_EQ(dds_get_guid(client_.handle(), &participant_guid), DDS_RETCODE_OK);
  const std::string& line = reports[0];
  EXPECT_NE(line.find("isa/v2/state_command: refused writer " + guid_text(writer_guid) +
                      " of participant " + guid_text(participant_guid)),
            std::string::npos)
      << line;
  EXPECT_NE(line.find("liveliness AUTOMATIC lease infinite, required: AUTOMATIC (or stronger) "
                      "lease <= 1 s"),
            std::string::npos)
      << line;
  // Reported once per repeat interval, however often it is polled within it.
  reports_.clear();
  for (int i = 0; i < 5; ++i) monitor_.poll(100'000'000);
  EXPECT_TRUE(reports_.empty());
}

TEST_F(QosMismatchMonitorTest, AMatchingWriterIsNotReported) {
  const dds_entity_t writer =
      state_command_writer(client_, client_topic_, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(1));
  ASSERT_TRUE(reader_.wait_for_writers(1, DDS_SECS(5)));
  EXPECT_TRUE(poll_for_reports(monitor_, reports_, 300ms).empty());
  dds_delete(writer);
}

// More writers than one batch of the built-in reader: each refused one is still found.
TEST_F(QosMismatchMonitorTest, NamesEveryRefusedWriterAmongMany) {
  std::vector<dds_entity_t> writers;
  for (int i = 0; i < 100; ++i) {
    writers.push_back(
        state_command_writer(client_, client_topic_, DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(500)));
  }
  ASSERT_TRUE(reader_.wait_for_writers(100, DDS_SECS(5)));
  const dds_entity_t two_s =
      state_command_writer(client_, client_topic_, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(2));
  const dds_entity_t infinite =
      state_command_writer(client_, client_topic_, DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  for (std::int64_t now_ns = 0; reports_.size() < 2 && std::chrono::steady_clock::now() < deadline;
       now_ns += 10'000'000) {
    monitor_.poll(now_ns);
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_EQ(reports_.size(), 2u);
  for (const dds_entity_t writer : {two_s, infinite}) {
    dds_guid_t guid{};
    ASSERT_EQ(dds_get_guid(writer, &guid), DDS_RETCODE_OK);
    const std::string name = "refused writer " + guid_text(guid);
    EXPECT_TRUE(reports_[0].find(name) != std::string::npos ||
                reports_[1].find(name) != std::string::npos)
        << name << " not in:\n"
        << reports_[0] << "\n"
        << reports_[1];
  }
  for (const dds_entity_t w : writers) dds_delete(w);
}

TEST(QosIncompatibilities, EachPolicyTheInterfaceSets) {
  const idl::Qos requested = idl::make_qos(idl::profile_of<isa_v2_OwnershipRequest>());
  const idl::Qos offered = idl::make_qos(idl::profile_of<isa_v2_OwnershipRequest>());
  EXPECT_TRUE(qos_incompatibilities(offered.get(), requested.get()).empty());
  dds_qset_reliability(offered.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(offered.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_liveliness(offered.get(), DDS_LIVELINESS_AUTOMATIC, DDS_SECS(2));
  const std::vector<std::string> why = qos_incompatibilities(offered.get(), requested.get());
  ASSERT_EQ(why.size(), 3u);
  EXPECT_EQ(why[0], "reliability BEST_EFFORT, required: RELIABLE");
  EXPECT_EQ(why[1], "durability VOLATILE, required: at least TRANSIENT_LOCAL");
  EXPECT_EQ(why[2],
            "liveliness AUTOMATIC lease 2 s, required: AUTOMATIC (or stronger) lease <= 1 s");
  // Stronger than required matches: a shorter lease, a manual liveliness, a tighter deadline.
  const idl::Qos status_requested = idl::make_qos(idl::profile_of<isa_v2_Status>());
  const idl::Qos stronger = idl::make_qos(idl::profile_of<isa_v2_Status>());
  dds_qset_liveliness(stronger.get(), DDS_LIVELINESS_MANUAL_BY_TOPIC, DDS_MSECS(500));
  dds_qset_deadline(stronger.get(), DDS_MSECS(100));
  EXPECT_TRUE(qos_incompatibilities(stronger.get(), status_requested.get()).empty());
  dds_qset_deadline(stronger.get(), DDS_SECS(3));  // Status requires <= 2 s
  const std::vector<std::string> late =
      qos_incompatibilities(stronger.get(), status_requested.get());
  ASSERT_EQ(late.size(), 1u);
  EXPECT_EQ(late[0], "deadline 3 s, required: <= 2 s");
}

}  // namespace
}  // namespace isa::daemon
