#include "actuator.hpp"

#include <algorithm>
#include <cmath>

#include "isa/plant/parameters.hpp"

namespace isa::daemon {

namespace {

control::StateEstimator::Params estimator_params(double period_s) {
  control::StateEstimator::Params params;
  params.period_s = period_s;
  return params;
}

// STOPPING counts as at rest once the demand has settled on its target.
constexpr double kRestVelocity_m_s = 1e-4;
constexpr double kRestAcceleration_m_s2 = 1e-2;
constexpr double kRestPosition_m = 1e-5;

}  // namespace

Actuator::Actuator(const service::ActuatorConfig& config, const service::RtOptions& rt)
    : config_(config),
      period_s_(rt.period_s),
      plant_(config.plant),
      model_(plant::default_plant_params()),
      estimator_(model_, estimator_params(rt.period_s)),
      smc_(model_, config.tuning.smc),
      linear_(model_, config.tuning.linear),
      selector_(model_, smc_, linear_, config.tuning.controller,
                control::ControllerSelector::Params{}),
      shaper_(model_, control::DemandShaper::Params{}, config.tuning.demand_source),
      monitor_(config.supervision, config.plant, rt.period_s),
      retract_spool_m_(
          supervision::retract_spool_command_m(config.supervision, config.plant.valve)) {
  shaper_.reset(plant_.sensor_frame().piston_position_m);
}

double Actuator::clamp_to_soft_limits(double position_m) const {
  return std::clamp(position_m, config_.soft_limits.min_position_m,
                    config_.soft_limits.max_position_m);
}

void Actuator::apply(const ActiveTuning& tuning) {
  selector_.select(tuning.controller);
  shaper_.select(tuning.demand_source);
  smc_.stage_validated_tuning(tuning.smc);
  linear_.stage_design(tuning.linear, tuning.linear_design);
}

void Actuator::enter(const ModeCommand& mode, const control::StateEstimate& estimate) {
  const bool was_closed = service::loop_closed(mode_.state) && !fault_latched_;
  if (mode_.state == service::State::kFault && mode.state == service::State::kDisabled) {
    // RESET succeeded (the DDS side checked no cause is present): start afresh.
    fault_latched_ = false;
    latched_faults_ = 0;
    monitor_.reset();
  }
  switch (mode.state) {
    case service::State::kHold:
      if (was_closed) {
        // From STOPPING (or ACTIVE): hold where the demand is, without a bump.
        hold_position_m_ = clamp_to_soft_limits(shaper_.output().position_m);
      } else {
        hold_position_m_ = clamp_to_soft_limits(estimate.position_m);
        shaper_.reset(estimate.position_m);
        smc_.reset(shaper_.output());
        linear_.reset();
        selector_.reset();
      }
      break;
    case service::State::kStopping: {
      const control::Demand& d = shaper_.output();
      const double decel = std::max(mode.stop_deceleration_m_s2, 1e-3);
      stop_target_m_ = clamp_to_soft_limits(
          d.position_m + d.velocity_m_s * std::abs(d.velocity_m_s) / (2 * decel));
      break;
    }
    default:
      break;
  }
  mode_ = mode;
}

double Actuator::close_loop(double target_m, const plant::SensorFrame& frame,
                            const control::StateEstimate& estimate, double dt,
                            std::uint32_t& limit_flags) {
  const double clamped = clamp_to_soft_limits(target_m);
  if (clamped != target_m) limit_flags |= service::bit(service::LimitFlag::kSoftStroke);
  const control::Demand& demand = shaper_.step(clamped, frame, dt);
  const double spool_m = selector_.step(frame, estimate, demand, dt).spool_demand_m;
  const bool saturated = selector_.kind() == control::ControllerKind::kSlidingMode
                             ? selector_.smc_output().spool_saturated
                             : selector_.linear_output().spool_saturated;
  if (saturated) limit_flags |= service::bit(service::LimitFlag::kSpoolSaturated);
  at_rest_ = std::abs(demand.velocity_m_s) < kRestVelocity_m_s &&
             std::abs(demand.acceleration_m_s2) < kRestAcceleration_m_s2 &&
             std::abs(demand.position_m - clamped) < kRestPosition_m;
  return spool_m;
}

void Actuator::latch_fault(service::FaultSet faults, const control::StateEstimate& estimate) {
  const bool was_closed = service::loop_closed(mode_.state);
  latched_faults_ |= faults;
  if (fault_latched_) return;
  fault_latched_ = true;
  // "hold" closes the loop on where the piston is (not on the demand: a following error
  // would carry on), and only if the loop was closed when the fault came.
  hold_in_fault_ = was_closed;
  hold_position_m_ = clamp_to_soft_limits(estimate.position_m);
  shaper_.reset(hold_position_m_);
}

double Actuator::safe_command(const plant::SensorFrame& frame,
                              const control::StateEstimate& estimate, double dt,
                              std::uint32_t& limit_flags) {
  switch (supervision::safe_action(config_.safe_state, latched_faults_)) {
    case supervision::SafeAction::kHoldPosition:
      if (hold_in_fault_) return close_loop(hold_position_m_, frame, estimate, dt, limit_flags);
      return 0.0;
    case supervision::SafeAction::kRetract:
      return retract_spool_m_;
    case supervision::SafeAction::kNullSpool:
      break;
  }
  return 0.0;
}

void Actuator::step(const rt::CycleInfo& info, service::FaultSet loop_faults,
                    TelemetrySample* telemetry) {
  const plant::SensorFrame frame = plant_.sensor_frame();  // a copy: advance() overwrites it
  const double dt = static_cast<double>(info.periods) * period_s_;
  const control::StateEstimate estimate = estimator_.step(frame, dt);

  ModeCommand mode;
  if (mode_in.read_new(mode) && mode.epoch != mode_.epoch) enter(mode, estimate);
  SetpointCommand setpoint;
  if (setpoint_in.read_new(setpoint)) setpoint_ = setpoint;
  TuningCommand tuning;
  if (tuning_in.read_new(tuning)) apply(tuning.tuning);

  at_rest_ = false;
  std::uint32_t limit_flags = 0;
  if (fault_latched_) {
    // The safe state at once, without waiting for the DDS side to confirm FAULT.
    spool_command_m_ = safe_command(frame, estimate, dt, limit_flags);
  } else if (service::loop_closed(mode_.state)) {
    double target = hold_position_m_;
    if (mode_.state == service::State::kActive && setpoint_.valid &&
        setpoint_.epoch == mode_.epoch) {
      target = setpoint_.position_m;
    } else if (mode_.state == service::State::kStopping) {
      target = stop_target_m_;
    }
    spool_command_m_ = close_loop(target, frame, estimate, dt, limit_flags);
  } else {
    // INIT, DISABLED: valve at null; the demand follows the piston so that HOLD starts where
    // it stands.
    shaper_.reset(estimate.position_m);
    spool_command_m_ = 0.0;
  }
  const service::FaultSet faults =
      monitor_.step(frame, estimate, shaper_.output(), spool_command_m_,
                    service::loop_closed(mode_.state) && !fault_latched_, dt) |
      loop_faults;
  if (faults != 0) {
    latch_fault(faults, estimate);
    if (!std::isfinite(spool_command_m_)) spool_command_m_ = 0.0;
  }

  plant_.apply_valve_command(spool_command_m_);
  for (std::uint32_t i = 0; i < info.periods; ++i) plant_.advance();

  if (telemetry != nullptr) {
    telemetry->sequence_number = ++telemetry_sequence_;
    telemetry->sample_time_ns = info.scheduled_ns;
    telemetry->frame = frame;
    telemetry->estimate = estimate;
    telemetry->mass_ratio = estimator_.output().mass_ratio;
    telemetry->demand = shaper_.output();
    telemetry->smc = selector_.smc_output();
    telemetry->controller = selector_.kind();
    telemetry->transfer_offset_m = selector_.output().transfer_offset_m;
    telemetry->spool_command_m = spool_command_m_;
    telemetry->state = mode_.state;
    telemetry->limit_flags = limit_flags;
    telemetry->active_faults = faults;
    feedback_out.write(RtFeedback{mode_.epoch, at_rest_, estimate.position_m, faults});
  }
}

}  // namespace isa::daemon
