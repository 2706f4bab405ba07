// Another service publishing an actuator id this service hosts (issue 10 item 1): a wiring
// mistake in a multi-actuator deployment (two services configured with one id), which would
// otherwise let one client's claim and commands drive two machines and interleave two
// telemetry streams under one key.
//
// The service reads Status (isa/v2, and isa/v1 for older services) with ignore-local, so
// every sample comes from another participant; each writer of a Status for a hosted id is
// a source here, named for people by what its Status says (host and pid; a v1 Status has
// neither, and the service leaves the v1 Status of a service that also publishes v2 to the
// v2 one). A conflict for an id lasts while any source of it is live:
//  - it starts with the first such Status (a service publishes its Status at start-up, on
//    every change and at 2 Hz, transient-local: a service that joins later sees it at once);
//  - it ends when the source's Status instance is no longer alive (its writer is gone: the
//    other process exited, or its 1 s liveliness lease ran out), or when nothing came from
//    it for the Status topic's deadline (2 s, four of its publication periods).
// DDS-free: the Service feeds it what its readers take. Not RT (strings, a vector).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace isa::daemon {

class ConflictMonitor {
 public:
  // `hosted`: this service's actuator ids; `silence_limit_ns`: a source not heard from for
  // longer is gone.
  ConflictMonitor(std::vector<std::uint32_t> hosted, std::int64_t silence_limit_ns);

  // One Status from another participant. Ids not hosted here are ignored.
  struct Sighting {
    std::uint32_t actuator_id = 0;
    std::uint64_t source = 0;  // the writer's DDS publication handle
    int version = 2;           // the interface version of the reader
    std::string who;           // the other service, for people
    bool named = false;        // `who` has a host and a pid (a v1 Status has neither)
    std::int64_t seen_ns = 0;
  };
  void seen(const Sighting& sighting);
  // The Status instance of `actuator_id` is no longer alive for `source` (0: for every
  // writer of the reader `version` names).
  void gone(std::uint32_t actuator_id, std::uint64_t source, int version);
  // Forgets sources silent for longer than the limit.
  void expire(std::int64_t now_ns);

  // Who else publishes `actuator_id` (nullopt: nobody). A source with a host and pid is
  // preferred to one without (an older service's v1 Status has none).
  std::optional<std::string> conflict(std::uint32_t actuator_id) const;

 private:
  std::vector<std::uint32_t> hosted_;
  std::int64_t silence_limit_ns_;
  std::vector<Sighting> sources_;  // the latest of each source
};

}  // namespace isa::daemon
