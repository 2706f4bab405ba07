#include "isa/supervision/fault_monitor.hpp"

#include <cmath>
#include <string>

#include "isa/config/field_visitor.hpp"

namespace isa::supervision {
namespace {

using service::bit;
using service::Fault;
using service::FaultSet;

// The SensorFrame saturation bit of each Channel.
constexpr std::array<std::uint32_t, kChannelCount> kSaturationBits{
    plant::kSaturatedPosition,        plant::kSaturatedSpool,
    plant::kSaturatedForce,           plant::kSaturatedSupplyPressure,
    plant::kSaturatedReturnPressure,  plant::kSaturatedChamberPressure1,
    plant::kSaturatedChamberPressure2};

// How far beyond its range an ideal (unclipped, simulated) sensor may read: a quarter of the
// span keeps the pressures up to the 220 bar relief and the spool's overshoot plausible.
constexpr double kIdealRangeWidening = 0.25;

// A channel's settings: the sensor's range [min, max] widened by `widening`, the limits'
// times and excitation, and its stuck rule.
ChannelSettings channel(double min, double max, double widening, StuckRule rule,
                        const SupervisionLimits& limits, double spool_range_m) {
  return {.plausible_min = min - widening,
          .plausible_max = max + widening,
          .implausible_time_s = limits.sensor_implausible_time_s,
          .stuck_time_s = limits.sensor_stuck_time_s,
          .stuck_excitation_m = limits.sensor_stuck_excitation_fraction * spool_range_m,
          .stuck_rule = rule};
}

// An analogue channel: its range widened by half a quantum (the reading is rounded to it) or,
// for an ideal sensor, by kIdealRangeWidening of the span.
ChannelSettings analogue(const plant::AnalogChannelParams& c, bool ideal, StuckRule rule,
                         const SupervisionLimits& limits, double spool_range_m) {
  const double span = c.max - c.min;
  const double widening =
      ideal ? kIdealRangeWidening * span : 0.5 * span / (std::ldexp(1.0, c.bits) - 1.0);
  return channel(c.min, c.max, widening, rule, limits, spool_range_m);
}

std::array<ChannelCheck, kChannelCount> make_checks(const SupervisionLimits& l,
                                                    const plant::PlantParams& plant) {
  const plant::SensorParams& s = plant.sensors;
  const double range_m = plant.valve.spool_range_m;
  const double stroke_m = plant.geometry.stroke_m;
  const double position_widening_m =
      s.ideal ? kIdealRangeWidening * stroke_m : 0.5 * s.position_resolution_m;
  return {ChannelCheck(
              channel(0.0, stroke_m, position_widening_m, StuckRule::kValveHeldOpen, l, range_m)),
          ChannelCheck(analogue(s.spool, s.ideal, StuckRule::kValveMoved, l, range_m)),
          ChannelCheck(analogue(s.force, s.ideal, StuckRule::kNever, l, range_m)),
          ChannelCheck(analogue(s.pressure, s.ideal, StuckRule::kNever, l, range_m)),
          ChannelCheck(analogue(s.pressure, s.ideal, StuckRule::kNever, l, range_m)),
          ChannelCheck(analogue(s.pressure, s.ideal, StuckRule::kValveMoved, l, range_m)),
          ChannelCheck(analogue(s.pressure, s.ideal, StuckRule::kValveMoved, l, range_m))};
}

const SupervisionLimits& validated(const SupervisionLimits& limits, double period_s,
                                   const plant::PlantParams& plant) {
  config::validate_fields(limits, "supervision");
  if (!(period_s > 0.0) || !std::isfinite(period_s)) {
    throw config::ConfigError(
        {"FaultMonitor: period_s = " + config::format_number(period_s) + " must be positive"});
  }
  if (!(plant.geometry.stroke_m > 0.0)) {
    throw config::ConfigError(
        {"FaultMonitor: geometry.stroke_m = " + config::format_number(plant.geometry.stroke_m) +
         " must be positive"});
  }
  return limits;
}

bool finite(const control::StateEstimate& e) {
  return std::isfinite(e.position_m) && std::isfinite(e.velocity_m_s) &&
         std::isfinite(e.acceleration_m_s2);
}

}  // namespace

std::string_view channel_name(Channel channel) {
  switch (channel) {
    case Channel::kPosition:
      return "position";
    case Channel::kSpool:
      return "spool";
    case Channel::kForce:
      return "force";
    case Channel::kSupplyPressure:
      return "supply_pressure";
    case Channel::kReturnPressure:
      return "return_pressure";
    case Channel::kChamberPressure1:
      return "chamber_pressure_1";
    case Channel::kChamberPressure2:
      return "chamber_pressure_2";
  }
  return "unknown";
}

Fault channel_fault(Channel channel) {
  switch (channel) {
    case Channel::kPosition:
      return Fault::kPositionSensor;
    case Channel::kSpool:
      return Fault::kSpoolSensor;
    case Channel::kForce:
      return Fault::kForceSensor;
    default:
      return Fault::kPressureSensor;
  }
}

FaultMonitor::FaultMonitor(const SupervisionLimits& limits, const plant::PlantParams& plant,
                           double period_s)
    : limits_(validated(limits, period_s, plant)),
      period_s_(period_s),
      stroke_m_(plant.geometry.stroke_m),
      checks_(make_checks(limits, plant)),
      oscillation_(plant.valve.spool_range_m) {}

FaultSet FaultMonitor::step(const plant::SensorFrame& frame, const control::StateEstimate& estimate,
                            const control::Demand& demand, double spool_command_m, bool loop_closed,
                            double dt_s, bool demand_oscillates) {
  const double dt = std::isfinite(dt_s) && dt_s > 0.0 ? dt_s : period_s_;
  FaultSet faults = 0;

  following_error_m_ = demand.position_m - estimate.position_m;
  const bool following =
      loop_closed && std::abs(following_error_m_) > limits_.following_error_limit_m;
  if (following_.update(following, dt, limits_.following_error_time_s)) {
    faults |= bit(Fault::kFollowingError);
  }

  supply_Pa_ = frame.supply_pressure_Pa;
  const bool supply_low = supply_Pa_ < limits_.min_supply_pressure_Pa;
  if (supply_low_.update(supply_low, dt, limits_.supply_pressure_loss_time_s)) {
    faults |= bit(Fault::kSupplyPressureLoss);
  }

  const bool supply_up = supply_Pa_ >= limits_.min_supply_pressure_Pa;
  const std::array<double, kChannelCount> readings{
      frame.piston_position_m,    frame.spool_position_m,   frame.force_N,
      frame.supply_pressure_Pa,   frame.return_pressure_Pa, frame.chamber_pressure_1_Pa,
      frame.chamber_pressure_2_Pa};
  for (int i = 0; i < kChannelCount; ++i) {
    const bool saturated = (frame.saturated & kSaturationBits[i]) != 0;
    problems_[i] = checks_[i].step(readings[i], saturated, spool_command_m, supply_up, dt);
    if (problems_[i] != ChannelProblem::kNone)
      faults |= bit(channel_fault(static_cast<Channel>(i)));
  }

  const bool same_sample = have_sample_count_ && frame.position_sample_count == last_sample_count_;
  last_sample_count_ = frame.position_sample_count;
  have_sample_count_ = true;
  if (limits_.position_stale_time_s > 0.0 &&
      stale_.update(same_sample, dt, limits_.position_stale_time_s)) {
    faults |= bit(Fault::kPositionSensor);
  }

  if (oscillation_.step(following_error_m_, spool_command_m, loop_closed && !demand_oscillates,
                        dt)) {
    faults |= bit(Fault::kSustainedOscillation);
  }

  if (!finite(estimate)) faults |= bit(Fault::kEstimatorDiverged);
  if (!std::isfinite(spool_command_m)) faults |= bit(Fault::kControllerOutput);
  const double margin = limits_.hard_stroke_margin_m;
  if (estimate.position_m < -margin || estimate.position_m > stroke_m_ + margin) {
    faults |= bit(Fault::kHardStrokeLimit);
  }

  present_ = faults;
  if (first_fault_ == 0 && faults != 0) record_first(faults, estimate, spool_command_m);
  return faults;
}

void FaultMonitor::reset() {
  for (ChannelCheck& c : checks_) c.reset();
  problems_.fill(ChannelProblem::kNone);
  following_.reset();
  supply_low_.reset();
  stale_.reset();
  oscillation_.reset();
  have_sample_count_ = false;
  present_ = 0;
  first_fault_ = 0;
  first_reason_.clear();
}

}  // namespace isa::supervision
