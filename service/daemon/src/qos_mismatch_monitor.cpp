#include "qos_mismatch_monitor.hpp"

#include <array>
#include <cstdio>

#include "isa/idl/dds.hpp"

namespace isa::daemon {
namespace {

std::string duration_text(dds_duration_t d) {
  if (d == DDS_INFINITY) return "infinite";
  char text[32];
  std::snprintf(text, sizeof text, "%g s", static_cast<double>(d) * 1e-9);
  return text;
}

const char* liveliness_text(dds_liveliness_kind_t kind) {
  switch (kind) {
    case DDS_LIVELINESS_AUTOMATIC:
      return "AUTOMATIC";
    case DDS_LIVELINESS_MANUAL_BY_PARTICIPANT:
      return "MANUAL_BY_PARTICIPANT";
    default:
      return "MANUAL_BY_TOPIC";
  }
}

// A policy absent from a discovered QoS has its DDS default (DDS 1.4 section 2.2.3).
struct Policies {
  dds_reliability_kind_t reliability = DDS_RELIABILITY_RELIABLE;  // a writer's default
  dds_durability_kind_t durability = DDS_DURABILITY_VOLATILE;
  dds_duration_t deadline = DDS_INFINITY;
  dds_liveliness_kind_t liveliness = DDS_LIVELINESS_AUTOMATIC;
  dds_duration_t lease = DDS_INFINITY;
};

Policies policies_of(const dds_qos_t* qos) {
  Policies p;
  dds_duration_t blocking = 0;
  dds_qget_reliability(qos, &p.reliability, &blocking);
  dds_qget_durability(qos, &p.durability);
  dds_qget_deadline(qos, &p.deadline);
  dds_qget_liveliness(qos, &p.liveliness, &p.lease);
  return p;
}

}  // namespace

std::vector<std::string> qos_incompatibilities(const dds_qos_t* offered,
                                               const dds_qos_t* requested) {
  const Policies o = policies_of(offered);
  const Policies r = policies_of(requested);
  std::vector<std::string> out;
  // The request-offered rules (DDS 1.4 section 2.2.3): offered at least as strong.
  if (o.reliability < r.reliability)
    out.emplace_back("reliability BEST_EFFORT, required: RELIABLE");
  if (o.durability < r.durability) {
    out.emplace_back(
        std::string("durability ") +
        (o.durability == DDS_DURABILITY_VOLATILE ? "VOLATILE" : "TRANSIENT_LOCAL") +
        ", required: at least " +
        (r.durability == DDS_DURABILITY_TRANSIENT_LOCAL ? "TRANSIENT_LOCAL" : "VOLATILE"));
  }
  if (o.deadline > r.deadline) {
    out.push_back("deadline " + duration_text(o.deadline) +
                  ", required: <= " + duration_text(r.deadline));
  }
  if (o.liveliness < r.liveliness || o.lease > r.lease) {
    out.push_back(std::string("liveliness ") + liveliness_text(o.liveliness) + " lease " +
                  duration_text(o.lease) + ", required: " + liveliness_text(r.liveliness) +
                  " (or stronger) lease <= " + duration_text(r.lease));
  }
  return out;
}

std::string guid_text(const dds_guid_t& guid) {
  std::string text;
  char byte[3];
  for (std::size_t i = 0; i < sizeof guid.v; ++i) {
    std::snprintf(byte, sizeof byte, "%02x", guid.v[i]);
    text += byte;
    if (i == 11) text += ':';  // participant prefix : entity id
  }
  return text;
}

QosMismatchMonitor::QosMismatchMonitor(dds_entity_t participant,
                                       const std::vector<dds_entity_t>& readers, Report report,
                                       std::int64_t repeat_after_ns)
    : publications_(idl::check(
          dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
          "DCPSPublication reader")),
      report_(std::move(report)),
      repeat_after_ns_(repeat_after_ns) {
  for (dds_entity_t reader : readers) {
    char name[256];
    const dds_entity_t topic = dds_get_topic(reader);
    if (topic < 0 || dds_get_name(topic, name, sizeof name) < 0) continue;
    dds_qos_t* qos = dds_create_qos();
    dds_get_qos(reader, qos);
    watched_.push_back(Watched{reader, name, qos, std::nullopt});
  }
}

QosMismatchMonitor::~QosMismatchMonitor() {
  for (Watched& w : watched_) dds_delete_qos(w.requested);
  for (auto& [guid, writer] : writers_) dds_delete_qos(writer.offered);
  dds_delete(publications_);
}

void QosMismatchMonitor::poll(std::int64_t now_ns) {
  // How long a counted incompatibility waits for its writer's discovery data.
  constexpr std::int64_t kPendingFor_ns = 5'000'000'000;
  update_writers();
  std::erase_if(last_report_ns_,
                [&](const auto& entry) { return now_ns - entry.second >= repeat_after_ns_; });
  for (Watched& w : watched_) {
    dds_requested_incompatible_qos_status_t status{};
    if (dds_get_requested_incompatible_qos_status(w.reader, &status) < 0) continue;
    if (status.total_count_change > 0) w.pending_since_ns = now_ns;
    if (!w.pending_since_ns) continue;
    report_writers(w, now_ns);
    if (w.pending_since_ns && now_ns - *w.pending_since_ns > kPendingFor_ns) {
      w.pending_since_ns.reset();
    }
  }
}

void QosMismatchMonitor::update_writers() {
  constexpr std::size_t kBatch = 64;
  std::array<dds_sample_info_t, kBatch> infos{};
  for (;;) {
    std::array<void*, kBatch> samples{};  // null: Cyclone lends its own (returned below)
    const dds_return_t n = dds_take(publications_, samples.data(), infos.data(), kBatch, kBatch);
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; ++i) {
      const auto* writer = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      const std::string guid = guid_text(writer->key);  // valid in invalid samples too
      const auto known = writers_.find(guid);
      if (known != writers_.end()) {
        dds_delete_qos(known->second.offered);
        writers_.erase(known);
      }
      if (infos[i].valid_data && infos[i].instance_state == DDS_IST_ALIVE) {
        dds_qos_t* offered = dds_create_qos();
        dds_copy_qos(offered, writer->qos);
        writers_.emplace(guid, KnownWriter{writer->topic_name, writer->type_name,
                                           guid_text(writer->participant_key), offered});
      }
    }
    dds_return_loan(publications_, samples.data(), n);
  }
}

void QosMismatchMonitor::report_writers(Watched& watched, std::int64_t now_ns) {
  for (const auto& [guid, writer] : writers_) {
    if (writer.topic != watched.topic) continue;
    const std::vector<std::string> why = qos_incompatibilities(writer.offered, watched.requested);
    if (why.empty()) continue;
    watched.pending_since_ns.reset();
    const auto last = last_report_ns_.find(guid);
    if (last != last_report_ns_.end() && now_ns - last->second < repeat_after_ns_) continue;
    last_report_ns_[guid] = now_ns;
    std::string text = watched.topic + ": refused writer " + guid + " of participant " +
                       writer.participant + " (type " + writer.type +
                       "), its samples are not received: it offers ";
    for (std::size_t k = 0; k < why.size(); ++k) text += (k == 0 ? "" : "; ") + why[k];
    report_(text + " (idl/README.md: what a client must offer)");
  }
}

}  // namespace isa::daemon
