#include "conflict_monitor.hpp"

#include <algorithm>
#include <utility>

namespace isa::daemon {

ConflictMonitor::ConflictMonitor(std::vector<std::uint32_t> hosted, std::int64_t silence_limit_ns)
    : hosted_(std::move(hosted)), silence_limit_ns_(silence_limit_ns) {}

void ConflictMonitor::seen(const Sighting& sighting) {
  if (std::find(hosted_.begin(), hosted_.end(), sighting.actuator_id) == hosted_.end()) return;
  const auto known = std::find_if(sources_.begin(), sources_.end(), [&](const Sighting& s) {
    return s.actuator_id == sighting.actuator_id && s.source == sighting.source;
  });
  if (known != sources_.end()) {
    *known = sighting;
  } else {
    sources_.push_back(sighting);
  }
}

void ConflictMonitor::gone(std::uint32_t actuator_id, std::uint64_t source, int version) {
  std::erase_if(sources_, [&](const Sighting& s) {
    return s.actuator_id == actuator_id &&
           (source != 0 ? s.source == source : s.version == version);
  });
}

void ConflictMonitor::expire(std::int64_t now_ns) {
  std::erase_if(sources_,
                [&](const Sighting& s) { return now_ns - s.seen_ns > silence_limit_ns_; });
}

std::optional<std::string> ConflictMonitor::conflict(std::uint32_t actuator_id) const {
  const Sighting* best = nullptr;
  for (const Sighting& s : sources_) {
    if (s.actuator_id == actuator_id && (best == nullptr || (s.named && !best->named))) best = &s;
  }
  if (best == nullptr) return std::nullopt;
  return best->who;
}

}  // namespace isa::daemon
