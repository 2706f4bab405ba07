#include "isa/idl/qos.hpp"

#include "isa/idl/dds.hpp"

namespace isa::idl {
namespace {

template <std::size_t N>
constexpr bool table_is_indexed_by_topic(const std::array<QosProfile, N>& table) {
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (static_cast<std::size_t>(table[i].topic) != i) return false;
  }
  return true;
}
static_assert(table_is_indexed_by_topic(kQosTable), "kQosTable rows must be in TopicKind order");
static_assert(table_is_indexed_by_topic(kQosTableV2),
              "kQosTableV2 rows must be in TopicKind order");

}  // namespace

Qos::~Qos() {
  if (qos_ != nullptr) dds_delete_qos(qos_);
}

Qos& Qos::operator=(Qos&& other) noexcept {
  if (this != &other) {
    if (qos_ != nullptr) dds_delete_qos(qos_);
    qos_ = other.qos_;
    other.qos_ = nullptr;
  }
  return *this;
}

Qos make_qos(const QosProfile& profile) {
  Qos qos(dds_create_qos());
  if (qos.get() == nullptr) throw DdsError(DDS_RETCODE_OUT_OF_RESOURCES, "dds_create_qos");
  dds_qset_reliability(qos.get(),
                       profile.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                                     : DDS_RELIABILITY_BEST_EFFORT,
                       kMaxBlockingTime_ns);
  dds_qset_durability(qos.get(), profile.durability == Durability::kTransientLocal
                                     ? DDS_DURABILITY_TRANSIENT_LOCAL
                                     : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, profile.history_depth);
  // A transient-local writer keeps its history (keep-last depth) for late joiners.
  dds_qset_deadline(qos.get(),
                    profile.deadline_ns == kNoDeadline ? DDS_INFINITY : profile.deadline_ns);
  dds_qset_liveliness(qos.get(), DDS_LIVELINESS_AUTOMATIC, kLivelinessLease_ns);
  dds_qset_ownership(qos.get(), DDS_OWNERSHIP_SHARED);
  dds_qset_resource_limits(qos.get(), profile.max_instances * profile.history_depth,
                           profile.max_instances, profile.history_depth);
  return qos;
}

}  // namespace isa::idl
