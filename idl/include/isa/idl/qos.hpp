// The one QoS table of the ISA DDS interface: one profile per topic, used by the service and
// every client alike (writer and reader of a topic use the same profile, so they always
// match). idl/README.md shows the same table; a test checks that the two agree.
// Not real-time: entities are created at start-up.
#pragma once

#include <dds/dds.h>

#include <array>
#include <cstdint>
#include <string_view>

namespace isa::idl {

// Topic names carry the interface version: module isa::v1 (isa.idl, frozen) and isa::v2
// (isa_v2.idl, the development version). A v2 topic has the QoS of the v1 topic it succeeds.
namespace topic_names {
inline constexpr const char kTelemetry[] = "isa/v1/telemetry";
inline constexpr const char kSetpoint[] = "isa/v1/setpoint";
inline constexpr const char kMotionCommand[] = "isa/v1/motion_command";
inline constexpr const char kMotionResult[] = "isa/v1/motion_result";
inline constexpr const char kTuningRequest[] = "isa/v1/tuning_request";
inline constexpr const char kTuningResult[] = "isa/v1/tuning_result";
inline constexpr const char kStateCommand[] = "isa/v1/state_command";
inline constexpr const char kStateCommandResult[] = "isa/v1/state_command_result";
inline constexpr const char kOwnershipRequest[] = "isa/v1/ownership_request";
inline constexpr const char kOwnershipStatus[] = "isa/v1/ownership_status";
inline constexpr const char kStatus[] = "isa/v1/status";
}  // namespace topic_names

namespace topic_names_v2 {
inline constexpr const char kTelemetry[] = "isa/v2/telemetry";
inline constexpr const char kSetpoint[] = "isa/v2/setpoint";
inline constexpr const char kMotionCommand[] = "isa/v2/motion_command";
inline constexpr const char kMotionResult[] = "isa/v2/motion_result";
inline constexpr const char kTuningRequest[] = "isa/v2/tuning_request";
inline constexpr const char kTuningResult[] = "isa/v2/tuning_result";
inline constexpr const char kStateCommand[] = "isa/v2/state_command";
inline constexpr const char kStateCommandResult[] = "isa/v2/state_command_result";
inline constexpr const char kOwnershipRequest[] = "isa/v2/ownership_request";
inline constexpr const char kOwnershipStatus[] = "isa/v2/ownership_status";
inline constexpr const char kStatus[] = "isa/v2/status";
inline constexpr const char kAllStop[] = "isa/v2/all_stop";
inline constexpr const char kAllStopResult[] = "isa/v2/all_stop_result";
}  // namespace topic_names_v2

// Index into the QoS table.
enum class TopicKind : int {
  kTelemetry,
  kSetpoint,
  kMotionCommand,
  kMotionResult,
  kTuningRequest,
  kTuningResult,
  kStateCommand,
  kStateCommandResult,
  kOwnershipRequest,
  kOwnershipStatus,
  kStatus,
  kAllStop,        // v2 only
  kAllStopResult,  // v2 only
};
inline constexpr std::size_t kTopicCount = 11;    // v1
inline constexpr std::size_t kTopicCountV2 = 13;  // v2

enum class InterfaceVersion { kV1 = 1, kV2 = 2 };

enum class Reliability { kBestEffort, kReliable };
enum class Durability { kVolatile, kTransientLocal };

// AUTOMATIC liveliness lease of every writer: a killed peer is noticed in about a second.
inline constexpr std::int64_t kLivelinessLease_ns = 1'000'000'000;
// How long a reliable writer may block when the reader's resources are full.
inline constexpr std::int64_t kMaxBlockingTime_ns = 100'000'000;

struct QosProfile {
  TopicKind topic;
  const char* name;            // topic name
  std::string_view type_name;  // IDL type, as announced on the wire
  Reliability reliability;
  Durability durability;
  std::int32_t history_depth;  // KEEP_LAST depth per instance
  std::int64_t deadline_ns;    // 0: none
  std::int32_t max_instances;  // resource limits: samples per instance = history_depth
};

inline constexpr std::int64_t kNoDeadline = 0;

// clang-format off
inline constexpr std::array<QosProfile, kTopicCount> kQosTable{{
  {TopicKind::kTelemetry, topic_names::kTelemetry, "isa::v1::Telemetry",
   Reliability::kBestEffort, Durability::kVolatile, 32, 100'000'000, 64},
  {TopicKind::kSetpoint, topic_names::kSetpoint, "isa::v1::Setpoint",
   Reliability::kBestEffort, Durability::kVolatile, 32, kNoDeadline, 64},
  {TopicKind::kMotionCommand, topic_names::kMotionCommand, "isa::v1::MotionCommand",
   Reliability::kReliable, Durability::kVolatile, 16, kNoDeadline, 64},
  {TopicKind::kMotionResult, topic_names::kMotionResult, "isa::v1::MotionResult",
   Reliability::kReliable, Durability::kVolatile, 16, kNoDeadline, 64},
  {TopicKind::kTuningRequest, topic_names::kTuningRequest, "isa::v1::TuningRequest",
   Reliability::kReliable, Durability::kVolatile, 16, kNoDeadline, 64},
  {TopicKind::kTuningResult, topic_names::kTuningResult, "isa::v1::TuningResult",
   Reliability::kReliable, Durability::kVolatile, 16, kNoDeadline, 64},
  {TopicKind::kStateCommand, topic_names::kStateCommand, "isa::v1::StateCommand",
   Reliability::kReliable, Durability::kVolatile, 16, kNoDeadline, 64},
  {TopicKind::kStateCommandResult, topic_names::kStateCommandResult,
   "isa::v1::StateCommandResult",
   Reliability::kReliable, Durability::kVolatile, 16, kNoDeadline, 64},
  {TopicKind::kOwnershipRequest, topic_names::kOwnershipRequest, "isa::v1::OwnershipRequest",
   Reliability::kReliable, Durability::kTransientLocal, 1, kNoDeadline, 1024},
  {TopicKind::kOwnershipStatus, topic_names::kOwnershipStatus, "isa::v1::OwnershipStatus",
   Reliability::kReliable, Durability::kTransientLocal, 1, kNoDeadline, 64},
  {TopicKind::kStatus, topic_names::kStatus, "isa::v1::Status",
   Reliability::kReliable, Durability::kTransientLocal, 1, 2'000'000'000, 64},
}};

// The v2 topic succeeding a v1 one: its QoS, with the v2 names.
constexpr QosProfile successor(TopicKind topic, const char* name, std::string_view type_name) {
  QosProfile profile = kQosTable[static_cast<std::size_t>(topic)];
  profile.name = name;
  profile.type_name = type_name;
  return profile;
}

namespace v2n = topic_names_v2;
inline constexpr std::array<QosProfile, kTopicCountV2> kQosTableV2{{
  successor(TopicKind::kTelemetry, v2n::kTelemetry, "isa::v2::Telemetry"),
  successor(TopicKind::kSetpoint, v2n::kSetpoint, "isa::v2::Setpoint"),
  successor(TopicKind::kMotionCommand, v2n::kMotionCommand, "isa::v2::MotionCommand"),
  successor(TopicKind::kMotionResult, v2n::kMotionResult, "isa::v2::MotionResult"),
  successor(TopicKind::kTuningRequest, v2n::kTuningRequest, "isa::v2::TuningRequest"),
  successor(TopicKind::kTuningResult, v2n::kTuningResult, "isa::v2::TuningResult"),
  successor(TopicKind::kStateCommand, v2n::kStateCommand, "isa::v2::StateCommand"),
  successor(TopicKind::kStateCommandResult, v2n::kStateCommandResult,
            "isa::v2::StateCommandResult"),
  successor(TopicKind::kOwnershipRequest, v2n::kOwnershipRequest, "isa::v2::OwnershipRequest"),
  successor(TopicKind::kOwnershipStatus, v2n::kOwnershipStatus, "isa::v2::OwnershipStatus"),
  successor(TopicKind::kStatus, v2n::kStatus, "isa::v2::Status"),
  // An all-stop must arrive (reliable) but never be replayed to a service that starts later
  // (volatile); 16 deep per actuator like the other commands.
  {TopicKind::kAllStop, v2n::kAllStop, "isa::v2::AllStop",
   Reliability::kReliable, Durability::kVolatile, 16, kNoDeadline, 64},
  {TopicKind::kAllStopResult, v2n::kAllStopResult, "isa::v2::AllStopResult",
   Reliability::kReliable, Durability::kVolatile, 16, kNoDeadline, 64},
}};
// clang-format on

constexpr const QosProfile& qos_profile(TopicKind topic, InterfaceVersion version) {
  return version == InterfaceVersion::kV1 ? kQosTable[static_cast<std::size_t>(topic)]
                                          : kQosTableV2[static_cast<std::size_t>(topic)];
}

// Owns a dds_qos_t (deleted with dds_delete_qos). Move-only.
class Qos {
 public:
  explicit Qos(dds_qos_t* qos) : qos_(qos) {}
  ~Qos();
  Qos(Qos&& other) noexcept : qos_(other.qos_) { other.qos_ = nullptr; }
  Qos& operator=(Qos&& other) noexcept;
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;

  dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

// The QoS of a profile, for its topic, writers and readers alike. Throws DdsError if Cyclone
// cannot allocate it.
Qos make_qos(const QosProfile& profile);
inline Qos make_qos(TopicKind topic, InterfaceVersion version) {
  return make_qos(qos_profile(topic, version));
}

}  // namespace isa::idl
