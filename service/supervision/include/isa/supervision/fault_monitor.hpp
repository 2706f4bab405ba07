// The fault monitors of one actuator, run every control cycle after the controller: which
// fault causes are present now. The state machine latches them (fault.hpp); a RESET succeeds
// only once step() returns no cause. RT-safe except the constructor.
//
// Checks, each with its SupervisionLimits key (0 disables where said):
//  - following error: |demand - estimate| > following_error_limit_m for following_error_time_s,
//    only while the loop is closed (the timer restarts while it is open);
//  - supply pressure loss: the supply reading below min_supply_pressure_Pa for
//    supply_pressure_loss_time_s. A reading at its full-scale end (200 bar) is saturated, which
//    is normal, not a fault; a non-finite one is a pressure sensor fault, not a supply loss;
//  - sensors (ChannelCheck, channel_check.hpp, says how the stuck check behaves with and
//    without noise): position (encoder), spool, force and the four pressures (supply, return,
//    chamber 1 and 2; all kPressureSensor). Each: a non-finite reading at once; a reading
//    outside the sensor's range for sensor_implausible_time_s (the sensor clips at its range,
//    so beyond it means a broken sensor, wire or link; ideal simulated sensors do not clip and
//    get a quarter of the span more); a reading bit-identical for sensor_stuck_time_s while the
//    valve is driven (sensor_stuck_excitation_fraction of the spool range; 0 s: off; the
//    supply and return pressures, constant by nature, are not judged stuck). Position also:
//    position_sample_count not advancing for position_stale_time_s (0: off);
//  - estimator diverged: a non-finite position, velocity or acceleration estimate, at once;
//  - controller output: a non-finite spool command, at once;
//  - sustained oscillation (OscillationCheck, oscillation_check.hpp): the spool end to end
//    while the tracking error reverses, held, only while the loop is closed;
//  - hard stroke limit: the estimated position outside [0, stroke] by more than
//    hard_stroke_margin_m, at once (the estimate is already filtered, and the project's
//    estimator projects onto the stroke, so this guards a link's encoder or another estimator).
// Each check clears as soon as its cause goes. Backend link and RT overrun are the loop's
// own to detect (it knows its frames and wake-ups: LinkCheck, link_check.hpp, for the
// frames); this monitor never sets them.
//
// A non-finite or non-positive dt_s counts as the nominal period.
#pragma once

#include <array>
#include <string_view>

#include "isa/control/demand.hpp"
#include "isa/control/state_estimator.hpp"
#include "isa/plant/parameters.hpp"
#include "isa/plant/sensor_frame.hpp"
#include "isa/service/fault.hpp"
#include "isa/supervision/channel_check.hpp"
#include "isa/supervision/oscillation_check.hpp"
#include "isa/supervision/persistence_timer.hpp"
#include "isa/supervision/reason_text.hpp"
#include "isa/supervision/supervision_limits.hpp"

namespace isa::supervision {

// The sensor channels checked: the frame's own list.
using Channel = plant::SensorChannel;
inline constexpr int kChannelCount = plant::kSensorChannelCount;

// The channel's name in reasons ("chamber_pressure_1").
std::string_view channel_name(Channel channel);
// The fault bit a problem of the channel sets.
service::Fault channel_fault(Channel channel);

class FaultMonitor {
 public:
  // Not RT-safe: throws config::ConfigError if `limits` is out of its ranges or the period
  // is not positive. `plant` gives the stroke, the spool range and the sensor ranges.
  FaultMonitor(const SupervisionLimits& limits, const plant::PlantParams& plant, double period_s);

  // RT-safe. One control cycle of dt_s: the frame read, the estimate and demand of this
  // cycle, the spool command the controller produced (0 when the loop is open), whether the
  // loop is closed, and whether the demand itself oscillates (a SINE or SWEEP motion runs).
  // Returns the fault causes present now.
  //
  // While the demand oscillates, the sustained-oscillation check is not judged: a sweep into
  // the force limit drives the spool end to end at its own frequency and lets the mean drift
  // (the quick start's 0.5 mm sweep at 34 mm tripped it at 80 Hz: 26% of the cycles at the
  // ends, error 1.2 mm), which is the demand's doing, not a limit cycle. The following-error
  // check still guards such a motion.
  service::FaultSet step(const plant::SensorFrame& frame, const control::StateEstimate& estimate,
                         const control::Demand& demand, double spool_command_m, bool loop_closed,
                         double dt_s, bool demand_oscillates = false);

  // RT-safe: every timer back to zero and the first fault forgotten; call it when the state
  // machine leaves FAULT (a RESET, which needed step() to return no cause).
  void reset();

  // The causes of the last step().
  service::FaultSet present() const { return present_; }
  // The first fault since construction or reset() (the lowest bit if several came in one
  // cycle), 0 if none, and why, e.g. "following error 5.3 mm > 5 mm for 50 ms".
  service::FaultSet first_fault() const { return first_fault_; }
  std::string_view first_fault_reason() const { return first_reason_.view(); }

  // The sustained-oscillation check, for its margins.
  const OscillationCheck& oscillation() const { return oscillation_; }

  // The problem each sensor channel had in the last step().
  ChannelProblem channel_problem(Channel channel) const {
    return problems_[static_cast<int>(channel)];
  }

 private:
  void record_first(service::FaultSet faults, const control::StateEstimate& estimate,
                    double spool_command_m);
  void describe_channel(Channel channel);

  SupervisionLimits limits_;
  double period_s_;
  double stroke_m_;
  std::array<ChannelCheck, kChannelCount> checks_;
  std::array<ChannelProblem, kChannelCount> problems_{};
  PersistenceTimer following_;
  PersistenceTimer supply_low_;
  PersistenceTimer stale_;
  OscillationCheck oscillation_;
  double following_error_m_ = 0.0;
  double supply_Pa_ = 0.0;
  std::uint32_t last_sample_count_ = 0;
  bool have_sample_count_ = false;
  service::FaultSet present_ = 0;
  service::FaultSet first_fault_ = 0;
  ReasonText first_reason_;
};

}  // namespace isa::supervision
