#include "isa/supervision/channel_check.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace isa::supervision {

bool ChannelCheck::excited() const {
  const double e = settings_.stuck_excitation_m;
  switch (settings_.stuck_rule) {
    case StuckRule::kValveMoved:
      return command_max_m_ - command_min_m_ >= e;
    case StuckRule::kValveHeldOpen:
      return command_min_m_ >= e || command_max_m_ <= -e;
    case StuckRule::kNever:
      break;
  }
  return false;
}

void ChannelCheck::restart_unchanged(double spool_command_m) {
  unchanged_.reset();
  command_min_m_ = command_max_m_ = std::isfinite(spool_command_m) ? spool_command_m : 0.0;
}

ChannelProblem ChannelCheck::step(double reading, bool saturated, double spool_command_m,
                                  bool supply_up, double dt_s) {
  reading_ = reading;
  if (!std::isfinite(reading)) {
    implausible_.reset();
    have_reading_ = false;
    return ChannelProblem::kNonFinite;
  }

  const bool outside =
      !saturated && (reading < settings_.plausible_min || reading > settings_.plausible_max);
  const bool implausible = implausible_.update(outside, dt_s, settings_.implausible_time_s);

  const std::uint64_t bits = std::bit_cast<std::uint64_t>(reading);
  const bool same = have_reading_ && bits == reading_bits_;
  reading_bits_ = bits;
  have_reading_ = true;
  if (!same || saturated || !supply_up) {
    restart_unchanged(spool_command_m);
    return implausible ? ChannelProblem::kImplausible : ChannelProblem::kNone;
  }
  if (std::isfinite(spool_command_m)) {
    command_min_m_ = std::min(command_min_m_, spool_command_m);
    command_max_m_ = std::max(command_max_m_, spool_command_m);
  }
  // The stuck time runs from the moment the valve did what must change the reading.
  const bool stuck = settings_.stuck_time_s > 0.0 && settings_.stuck_rule != StuckRule::kNever &&
                     unchanged_.update(excited(), dt_s, settings_.stuck_time_s);
  if (implausible) return ChannelProblem::kImplausible;
  return stuck ? ChannelProblem::kStuck : ChannelProblem::kNone;
}

void ChannelCheck::reset() {
  implausible_.reset();
  restart_unchanged(0.0);
  have_reading_ = false;
}

}  // namespace isa::supervision
