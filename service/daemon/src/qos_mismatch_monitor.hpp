// Names the writers that the service's readers refuse for an incompatible QoS (issue 10
// item 7). Cyclone's REQUESTED_INCOMPATIBLE_QOS status gives only a count and the last
// policy id, so a foreign client whose writer offers, say, the default infinite liveliness
// lease is refused in silence and its claim times out. The monitor keeps every writer the
// DCPSPublication built-in topic announces; on a new incompatibility it compares the offered
// QoS of the writers on the reader's topic with the reader's requested QoS (reliability,
// durability, deadline, liveliness: the policies the interface sets) and reports each
// offender: its GUID, its participant's GUID, what it offers and what the service requires.
//
// Not real-time: polled by the command loop. Rate-limited: one report per writer per
// `repeat_after_ns` (a writer that keeps coming back is not reported on every return).
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace isa::daemon {

class QosMismatchMonitor {
 public:
  using Report = std::function<void(const std::string&)>;

  // `readers` belong to `participant`; `report` gets one line per refused writer.
  QosMismatchMonitor(dds_entity_t participant, const std::vector<dds_entity_t>& readers,
                     Report report, std::int64_t repeat_after_ns = 60'000'000'000);
  ~QosMismatchMonitor();
  QosMismatchMonitor(const QosMismatchMonitor&) = delete;
  QosMismatchMonitor& operator=(const QosMismatchMonitor&) = delete;

  // Reads each reader's status; reports the writers behind new incompatibilities.
  void poll(std::int64_t now_ns);

 private:
  struct Watched {
    dds_entity_t reader;
    std::string topic;
    dds_qos_t* requested;  // the reader's QoS
    // When an incompatibility was counted whose writer is not known yet (discovery data and
    // the status may arrive in either order): looked for on later polls, for a while.
    std::optional<std::int64_t> pending_since_ns;
  };
  struct KnownWriter {
    std::string topic, type, participant;
    dds_qos_t* offered;
  };
  void update_writers();
  void report_writers(Watched& watched, std::int64_t now_ns);

  dds_entity_t publications_;                   // DCPSPublication reader
  std::map<std::string, KnownWriter> writers_;  // every writer discovered, by GUID
  std::vector<Watched> watched_;
  Report report_;
  std::int64_t repeat_after_ns_;
  std::map<std::string, std::int64_t> last_report_ns_;  // by writer GUID
};

// Why a writer offering `offered` does not match a reader requesting `requested`, one
// phrase per incompatible policy ("liveliness AUTOMATIC lease infinite, required: AUTOMATIC
// lease <= 1 s"); empty if they match on the policies the interface sets.
std::vector<std::string> qos_incompatibilities(const dds_qos_t* offered,
                                               const dds_qos_t* requested);

// "0110...:..." the 16 bytes of a GUID in hex, prefix:entity as DDS tools print them.
std::string guid_text(const dds_guid_t& guid);

}  // namespace isa::daemon
