#include "isa/loop/closed_loop.hpp"

#include <algorithm>
#include <cmath>

#include "isa/supervision/safe_action.hpp"

namespace isa::loop {
namespace {

control::StateEstimator::Params estimator_params(const ClosedLoopParams& params) {
  control::StateEstimator::Params estimator = params.estimator;
  estimator.period_s = params.period_s;
  return estimator;
}

// The shaper starts with the tuning's demand source (one place says which).
motion::DemandPipeline::Params pipeline_params(const ClosedLoopParams& params) {
  motion::DemandPipeline::Params pipeline = params.pipeline;
  pipeline.source = params.tuning.demand_source;
  return pipeline;
}

motion::PipelineMode pipeline_mode(service::State state) {
  switch (state) {
    case service::State::kHold:
      return motion::PipelineMode::kHold;
    case service::State::kActive:
      return motion::PipelineMode::kActive;
    case service::State::kStopping:
      return motion::PipelineMode::kStopping;
    default:
      return motion::PipelineMode::kOpenLoop;
  }
}

}  // namespace

ClosedLoop::ClosedLoop(plant::ActuatorBackend& backend, const ClosedLoopParams& params)
    : backend_(backend),
      params_(params),
      model_(params.nominal),
      estimator_(model_, estimator_params(params)),
      smc_(model_, params.tuning.smc),
      linear_(model_, params.tuning.linear),
      selector_(model_, smc_, linear_, params.tuning.controller, params.selector),
      pipeline_(model_, pipeline_params(params)),
      monitor_(params.supervision, params.device, params.period_s),
      link_(params.link, backend.control_period_s(), params.period_s),
      retract_spool_m_(
          supervision::retract_spool_command_m(params.supervision, params.device.valve)) {}

bool ClosedLoop::at_rest() const {
  return !fault_latched_ && pipeline_.output().at_rest;
}

void ClosedLoop::add_event(const motion::MotionEvent& event) {
  if (event_count_ == kEventCapacity) {
    ++dropped_events_;
    return;
  }
  events_[event_count_++] = event;
}

void ClosedLoop::apply(const ModeCommand& mode) {
  const control::StateEstimate& estimate = sample_.estimate;
  if (mode_.state == service::State::kFault && mode.state == service::State::kDisabled) {
    // RESET succeeded (the non-RT side checked no cause is present): start afresh.
    fault_latched_ = false;
    latched_faults_ = 0;
    fault_reason_[0] = '\0';
    monitor_.reset();
  }
  mode_ = mode;
  if (fault_latched_) return;  // the safe state owns the demand until the reset
  const bool was_open = pipeline_.mode() == motion::PipelineMode::kOpenLoop;
  pipeline_.enter(pipeline_mode(mode.state), estimate.position_m, mode.stop_deceleration_m_s2);
  if (was_open && pipeline_.mode() == motion::PipelineMode::kHold) {
    // The loop closes afresh: the controllers start from rest at the latched position.
    smc_.reset(control::Demand{estimate.position_m, 0.0, 0.0, 0.0});
    linear_.reset();
    selector_.reset();
  }
}

void ClosedLoop::apply(const SetpointCommand& setpoint) {
  // The non-RT side refuses setpoints outside ACTIVE and while a motion runs; what is refused
  // here (a fault latched, the state changed in between) is counted, never dropped silently.
  if (fault_latched_ || !pipeline_.push_setpoint(setpoint.setpoint, setpoint.arrival_ns))
    ++refused_setpoints_;
}

void ClosedLoop::apply(const MotionCommand& motion) {
  if (fault_latched_ || !pipeline_.start_motion(motion.spec, motion.tag)) {
    add_event(motion::MotionEvent{motion.tag, motion::MotionPhase::kAborted,
                                  "the actuator left ACTIVE before the motion started"});
  }
}

void ClosedLoop::apply(const TuningCommand& command) {
  const ActiveTuning& tuning = command.tuning;
  selector_.select(tuning.controller);
  pipeline_.select(tuning.demand_source);
  smc_.stage_validated_tuning(tuning.smc);
  linear_.stage_design(tuning.linear, tuning.linear_design);
}

void ClosedLoop::take_commands() {
  // Bounded: at most what was queued when the cycle began (the producer may go on pushing).
  LoopCommand command;
  for (std::size_t n = inbox_.size(); n > 0 && inbox_.try_pop(command); --n)
    std::visit([this](const auto& c) { apply(c); }, command);
}

double ClosedLoop::close_loop(std::int64_t now_ns, double dt, service::LimitFlags& limit_flags) {
  const motion::DemandPipeline::Output& out =
      pipeline_.step(now_ns, dt, frame_.sensors, sample_.estimate.position_m);
  if (out.soft_limited) limit_flags |= service::bit(service::LimitFlag::kSoftStroke);
  if (out.setpoint_stale) limit_flags |= service::bit(service::LimitFlag::kSetpointStale);
  const double spool_m =
      selector_.step(frame_.sensors, sample_.estimate, out.demand, dt).spool_demand_m;
  const bool saturated = selector_.kind() == control::ControllerKind::kSlidingMode
                             ? selector_.smc_output().spool_saturated
                             : selector_.linear_output().spool_saturated;
  if (saturated) limit_flags |= service::bit(service::LimitFlag::kSpoolSaturated);
  return spool_m;
}

void ClosedLoop::latch_fault(service::FaultSet faults, service::FaultSet link_faults) {
  const bool was_closed = pipeline_.mode() != motion::PipelineMode::kOpenLoop;
  latched_faults_ |= faults;
  if (fault_latched_) return;
  fault_latched_ = true;
  const std::string_view reason = monitor_.first_fault() != 0 ? monitor_.first_fault_reason()
                                  : link_faults != 0          ? link_.reason()
                                                              : loop_fault_reason_.view();
  const std::size_t n = std::min(reason.size(), fault_reason_.size() - 1);
  std::copy_n(reason.begin(), n, fault_reason_.begin());
  fault_reason_[n] = '\0';
  pipeline_.abort_motion("fault");
  // "hold" closes the loop on where the piston is (not on the demand: a following error
  // would carry on), and only if the loop was closed when the fault came.
  const double position_m = sample_.estimate.position_m;
  hold_in_fault_ = was_closed;
  pipeline_.enter(motion::PipelineMode::kOpenLoop, position_m, 0.0);
  if (hold_in_fault_) {
    pipeline_.enter(motion::PipelineMode::kHold, position_m, 0.0);
    smc_.reset(control::Demand{position_m, 0.0, 0.0, 0.0});
  }
}

double ClosedLoop::safe_command(std::int64_t now_ns, double dt, service::LimitFlags& limit_flags) {
  switch (supervision::safe_action(params_.safe_state, latched_faults_)) {
    case supervision::SafeAction::kHoldPosition:
      if (hold_in_fault_) return close_loop(now_ns, dt, limit_flags);
      break;
    case supervision::SafeAction::kRetract:
      return retract_spool_m_;
    case supervision::SafeAction::kNullSpool:
      break;
  }
  // A later fault can end a hold in the safe state: the demand then follows the piston.
  const double position_m = sample_.estimate.position_m;
  if (pipeline_.mode() != motion::PipelineMode::kOpenLoop)
    pipeline_.enter(motion::PipelineMode::kOpenLoop, position_m, 0.0);
  pipeline_.step(now_ns, dt, frame_.sensors, position_m);
  return 0.0;
}

service::FaultSet ClosedLoop::stall_faults(const rt::CycleInfo& info) {
  if (params_.max_stall_ns <= 0 || info.latency_ns <= params_.max_stall_ns) return 0;
  loop_fault_reason_.clear();
  loop_fault_reason_ << "loop stalled " << static_cast<double>(info.latency_ns) * 1e-6
                     << " ms > rt.max_stall_s " << static_cast<double>(params_.max_stall_ns) * 1e-6
                     << " ms (a device does not wait)";
  return service::bit(service::Fault::kRtOverrun);
}

double ClosedLoop::frame_dt(const plant::SensorFrame& frame) {
  const double dt = frame.time_s - last_frame_time_s_;
  const bool valid = last_frame_time_s_ >= 0.0 && std::isfinite(dt) && dt > 0.0;
  last_frame_time_s_ = frame.time_s;
  return valid ? dt : params_.period_s;
}

const LoopSample& ClosedLoop::step(const rt::CycleInfo& info, service::FaultSet loop_faults) {
  const std::int64_t now_ns = info.scheduled_ns;
  const double dt = static_cast<double>(info.periods) * params_.period_s;
  event_count_ = 0;
  sample_.time_ns = now_ns;
  sample_.read_status = backend_.read(now_ns, frame_);
  const service::FaultSet link_faults = link_.step(sample_.read_status, frame_, now_ns);
  const double sensor_dt = frame_dt(frame_.sensors);
  sample_.estimate = estimator_.step(frame_.sensors, sensor_dt);
  if (loop_faults != 0 && monitor_.first_fault() == 0) {
    loop_fault_reason_.clear();
    loop_fault_reason_ << "late wake-ups in a row (rt.max_consecutive_late_cycles)";
  }
  loop_faults |= stall_faults(info);
  take_commands();
  // The link's and the loop's own faults are known before the controller runs: the safe
  // state takes this cycle's command already.
  const service::FaultSet early_faults = link_faults | loop_faults;
  if (early_faults != 0 && params_.act_on_faults) latch_fault(early_faults, link_faults);

  service::LimitFlags limit_flags = 0;
  double spool_m = 0.0;
  if (fault_latched_) {
    // The safe state at once, without waiting for the non-RT side to confirm FAULT.
    spool_m = safe_command(now_ns, dt, limit_flags);
  } else if (service::loop_closed(mode_.state)) {
    spool_m = close_loop(now_ns, dt, limit_flags);
  } else {
    // INIT, DISABLED: valve at null; the demand follows the piston so that HOLD starts where
    // it stands.
    pipeline_.step(now_ns, dt, frame_.sensors, sample_.estimate.position_m);
  }
  const bool judged_closed = service::loop_closed(mode_.state) && !fault_latched_;
  const service::FaultSet faults =
      monitor_.step(frame_.sensors, sample_.estimate, pipeline_.output().demand, spool_m,
                    judged_closed, sensor_dt, pipeline_.motion().demand_oscillates()) |
      early_faults;
  if (faults != 0 && params_.act_on_faults) {
    latch_fault(faults, link_faults);
    if (!std::isfinite(spool_m)) spool_m = 0.0;
  }
  motion::MotionEvent event;
  while (pipeline_.pop_motion_event(event)) add_event(event);
  backend_.write(spool_m, now_ns);

  sample_.frame = frame_.sensors;
  sample_.mass_ratio = estimator_.output().mass_ratio;
  sample_.demand = pipeline_.output().demand;
  sample_.smc = selector_.smc_output();
  sample_.linear = selector_.linear_output();
  sample_.controller = selector_.kind();
  sample_.transfer_offset_m = selector_.output().transfer_offset_m;
  sample_.spool_command_m = spool_m;
  sample_.state = mode_.state;
  sample_.limit_flags = limit_flags;
  sample_.active_faults = faults;
  return sample_;
}

}  // namespace isa::loop
