// The first fault's reason: formatted once, when it trips, into a fixed buffer.
#include <cmath>

#include "isa/supervision/fault_monitor.hpp"

namespace isa::supervision {
namespace {

using service::Fault;
using service::FaultSet;

// The SI unit of a channel's readings, for reasons.
std::string_view unit(Channel channel) {
  switch (channel) {
    case Channel::kPosition:
    case Channel::kSpool:
      return " m";
    case Channel::kForce:
      return " N";
    default:
      return " Pa";
  }
}

// The lowest bit of a non-empty set.
FaultSet lowest(FaultSet faults) {
  return faults & (~faults + 1u);
}

}  // namespace

void FaultMonitor::describe_channel(Channel channel) {
  const ChannelCheck& c = checks_[static_cast<int>(channel)];
  ReasonText& r = first_reason_;
  r << channel_name(channel) << " sensor ";
  switch (problems_[static_cast<int>(channel)]) {
    case ChannelProblem::kNonFinite:
      r << "reading not finite";
      break;
    case ChannelProblem::kImplausible:
      r << "reading " << c.reading() << unit(channel) << " outside [" << c.settings().plausible_min
        << ", " << c.settings().plausible_max << "]" << unit(channel) << " for "
        << c.implausible_s() * 1e3 << " ms";
      break;
    case ChannelProblem::kStuck:
      r << "stuck at " << c.reading() << unit(channel) << " for " << c.unchanged_s() * 1e3
        << " ms while the spool command spanned " << c.command_span_m() * 1e6 << " um";
      break;
    case ChannelProblem::kNone:
      r << "stale: no new encoder sample for " << stale_.held_s() * 1e3 << " ms";
      break;
  }
}

void FaultMonitor::record_first(FaultSet faults, const control::StateEstimate& estimate,
                                double spool_command_m) {
  first_fault_ = lowest(faults);
  ReasonText& r = first_reason_;
  r.clear();
  switch (static_cast<Fault>(first_fault_)) {
    case Fault::kFollowingError:
      r << "following error " << std::abs(following_error_m_) * 1e3 << " mm > "
        << limits_.following_error_limit_m * 1e3 << " mm for " << following_.held_s() * 1e3
        << " ms";
      break;
    case Fault::kSupplyPressureLoss:
      r << "supply pressure " << supply_Pa_ * 1e-5 << " bar < "
        << limits_.min_supply_pressure_Pa * 1e-5 << " bar for " << supply_low_.held_s() * 1e3
        << " ms";
      break;
    case Fault::kPositionSensor:
      describe_channel(Channel::kPosition);
      break;
    case Fault::kSpoolSensor:
      describe_channel(Channel::kSpool);
      break;
    case Fault::kForceSensor:
      describe_channel(Channel::kForce);
      break;
    case Fault::kPressureSensor:
      for (int i = static_cast<int>(Channel::kSupplyPressure); i < kChannelCount; ++i) {
        if (problems_[i] != ChannelProblem::kNone) {
          describe_channel(static_cast<Channel>(i));
          break;
        }
      }
      break;
    case Fault::kHardStrokeLimit:
      r << "estimated position " << estimate.position_m * 1e3 << " mm outside [0, "
        << stroke_m_ * 1e3 << "] mm by more than " << limits_.hard_stroke_margin_m * 1e3 << " mm";
      break;
    case Fault::kEstimatorDiverged:
      r << "state estimate not finite (position " << estimate.position_m << " m)";
      break;
    case Fault::kControllerOutput:
      r << "spool command not finite (" << spool_command_m << ")";
      break;
    case Fault::kSustainedOscillation:
      r << "sustained oscillation ~" << oscillation_.hit_rate_Hz() << " Hz, error "
        << oscillation_.error_peak_m() * 1e3 << " mm, spool at its ends "
        << oscillation_.saturated_fraction() * 100 << "% for " << oscillation_.held_s() * 1e3
        << " ms";
      break;
    default:
      r << "fault";
      break;
  }
}

}  // namespace isa::supervision
