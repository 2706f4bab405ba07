// The QoS table: what make_qos() builds from it, and that idl/README.md shows the same table.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "isa/idl/dds.hpp"

namespace isa::idl {
namespace {

// Every profile of both interface versions.
std::vector<QosProfile> all_profiles() {
  std::vector<QosProfile> all(kQosTable.begin(), kQosTable.end());
  all.insert(all.end(), kQosTableV2.begin(), kQosTableV2.end());
  return all;
}

TEST(IdlQos, ProfilesBecomeCycloneQos) {
  for (const QosProfile& profile : all_profiles()) {
    SCOPED_TRACE(profile.name);
    const Qos qos = make_qos(profile);
    dds_reliability_kind_t reliability{};
    dds_duration_t blocking = 0;
    ASSERT_TRUE(dds_qget_reliability(qos.get(), &reliability, &blocking));
    EXPECT_EQ(reliability, profile.reliability == Reliability::kReliable
                               ? DDS_RELIABILITY_RELIABLE
                               : DDS_RELIABILITY_BEST_EFFORT);
    dds_durability_kind_t durability{};
    ASSERT_TRUE(dds_qget_durability(qos.get(), &durability));
    EXPECT_EQ(durability, profile.durability == Durability::kTransientLocal
                              ? DDS_DURABILITY_TRANSIENT_LOCAL
                              : DDS_DURABILITY_VOLATILE);
    dds_history_kind_t history{};
    int32_t depth = 0;
    ASSERT_TRUE(dds_qget_history(qos.get(), &history, &depth));
    EXPECT_EQ(history, DDS_HISTORY_KEEP_LAST);
    EXPECT_EQ(depth, profile.history_depth);
    dds_liveliness_kind_t liveliness{};
    dds_duration_t lease = 0;
    ASSERT_TRUE(dds_qget_liveliness(qos.get(), &liveliness, &lease));
    EXPECT_EQ(liveliness, DDS_LIVELINESS_AUTOMATIC);
    EXPECT_EQ(lease, DDS_SECS(1));
    dds_duration_t deadline = 0;
    ASSERT_TRUE(dds_qget_deadline(qos.get(), &deadline));
    EXPECT_EQ(deadline, profile.deadline_ns == kNoDeadline ? DDS_INFINITY : profile.deadline_ns);
    int32_t max_samples = 0, max_instances = 0, max_per_instance = 0;
    ASSERT_TRUE(
        dds_qget_resource_limits(qos.get(), &max_samples, &max_instances, &max_per_instance));
    EXPECT_EQ(max_instances, profile.max_instances);
    EXPECT_EQ(max_per_instance, profile.history_depth);
    EXPECT_EQ(max_samples, profile.max_instances * profile.history_depth);
  }
}

TEST(IdlQos, TopicNamesCarryTheVersion) {
  for (const QosProfile& profile : kQosTable) {
    EXPECT_EQ(std::string(profile.name).rfind("isa/v1/", 0), 0u) << profile.name;
    EXPECT_EQ(std::string(profile.type_name).rfind("isa::v1::", 0), 0u) << profile.name;
  }
  for (const QosProfile& profile : kQosTableV2) {
    EXPECT_EQ(std::string(profile.name).rfind("isa/v2/", 0), 0u) << profile.name;
    EXPECT_EQ(std::string(profile.type_name).rfind("isa::v2::", 0), 0u) << profile.name;
  }
}

// A v2 topic that succeeds a v1 one keeps its QoS (so a client moving to v2 sees no change).
TEST(IdlQos, V2TopicsKeepTheirV1Qos) {
  for (const QosProfile& v1 : kQosTable) {
    const QosProfile& v2 = qos_profile(v1.topic, InterfaceVersion::kV2);
    SCOPED_TRACE(v2.name);
    EXPECT_EQ(std::string(v1.name).substr(7), std::string(v2.name).substr(7));
    EXPECT_EQ(v1.reliability, v2.reliability);
    EXPECT_EQ(v1.durability, v2.durability);
    EXPECT_EQ(v1.history_depth, v2.history_depth);
    EXPECT_EQ(v1.deadline_ns, v2.deadline_ns);
    EXPECT_EQ(v1.max_instances, v2.max_instances);
  }
}

template <class T>
void expect_type_name_matches() {
  EXPECT_EQ(std::string(TopicTraits<T>::descriptor()->m_typename), profile_of<T>().type_name);
}

template <class... T>
void expect_type_names_match() {
  (expect_type_name_matches<T>(), ...);
}

TEST(IdlQos, TableTypeNamesAreTheGeneratedOnes) {
  expect_type_names_match<isa_v1_Telemetry, isa_v1_Setpoint, isa_v1_MotionCommand,
                          isa_v1_MotionResult, isa_v1_TuningRequest, isa_v1_TuningResult,
                          isa_v1_StateCommand, isa_v1_StateCommandResult, isa_v1_OwnershipRequest,
                          isa_v1_OwnershipStatus, isa_v1_Status>();
  expect_type_names_match<isa_v2_Telemetry, isa_v2_Setpoint, isa_v2_MotionCommand,
                          isa_v2_MotionResult, isa_v2_TuningRequest, isa_v2_TuningResult,
                          isa_v2_StateCommand, isa_v2_StateCommandResult, isa_v2_OwnershipRequest,
                          isa_v2_OwnershipStatus, isa_v2_Status, isa_v2_AllStop,
                          isa_v2_AllStopResult>();
}

std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::stringstream stream(row);
  std::string cell;
  std::getline(stream, cell, '|');  // before the first '|'
  while (std::getline(stream, cell, '|')) {
    const auto first = cell.find_first_not_of(" `");
    const auto last = cell.find_last_not_of(" `");
    out.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
  }
  return out;
}

std::string deadline_text(std::int64_t deadline_ns) {
  if (deadline_ns == kNoDeadline) return "-";
  if (deadline_ns % 1'000'000'000 == 0) return std::to_string(deadline_ns / 1'000'000'000) + " s";
  return std::to_string(deadline_ns / 1'000'000) + " ms";
}

// Both READMEs show the v2 table (the project's and idl/'s; the v1 topics of the same names
// have the same QoS, checked above); both must say what the code does.
class ReadmeQosTable : public ::testing::TestWithParam<const char*> {};

TEST_P(ReadmeQosTable, MatchesCode) {
  const std::string path = std::string(ISA_SOURCE_DIR) + "/" + GetParam();
  std::ifstream readme(path);
  ASSERT_TRUE(readme) << "cannot open " << path;
  std::map<std::string, std::vector<std::string>> rows;
  std::string line;
  while (std::getline(readme, line)) {
    if (line.rfind("| `isa/", 0) == 0) {
      const auto c = cells(line);
      rows[c.at(0)] = c;
    }
  }
  ASSERT_EQ(rows.size(), kQosTableV2.size());
  for (const QosProfile& profile : kQosTableV2) {
    SCOPED_TRACE(profile.name);
    ASSERT_EQ(rows.count(profile.name), 1u);
    const auto& c = rows[profile.name];
    ASSERT_EQ(c.size(), 8u);
    EXPECT_EQ("isa::v2::" + c[1], profile.type_name);
    EXPECT_EQ(c[3], profile.reliability == Reliability::kReliable ? "reliable" : "best-effort");
    EXPECT_EQ(c[4],
              profile.durability == Durability::kTransientLocal ? "transient-local" : "volatile");
    EXPECT_EQ(c[5], "keep-last " + std::to_string(profile.history_depth));
    EXPECT_EQ(c[6], deadline_text(profile.deadline_ns));
    EXPECT_EQ(c[7], std::to_string(profile.max_instances));
  }
}

INSTANTIATE_TEST_SUITE_P(IdlQos, ReadmeQosTable, ::testing::Values("README.md", "idl/README.md"));

}  // namespace
}  // namespace isa::idl
