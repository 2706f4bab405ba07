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

motion::DemandPipeline::Params pipeline_params(const service::ActuatorConfig& config) {
  motion::DemandPipeline::Params params;
  params.source = config.tuning.demand_source;
  params.motion.soft_limits = {config.soft_limits.min_position_m,
                               config.soft_limits.max_position_m};
  params.motion.stop_deceleration_m_s2 = config.supervision.stop_deceleration_m_s2;
  return params;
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
      pipeline_(model_, pipeline_params(config)),
      monitor_(config.supervision, config.plant, rt.period_s),
      retract_spool_m_(
          supervision::retract_spool_command_m(config.supervision, config.plant.valve)),
      max_stall_ns_(std::llround(rt.max_stall_s * 1e9)) {}

void Actuator::apply(const ActiveTuning& tuning) {
  selector_.select(tuning.controller);
  pipeline_.select(tuning.demand_source);
  smc_.stage_validated_tuning(tuning.smc);
  linear_.stage_design(tuning.linear, tuning.linear_design);
}

void Actuator::enter(const ModeCommand& mode, const control::StateEstimate& estimate) {
  if (mode_.state == service::State::kFault && mode.state == service::State::kDisabled) {
    // RESET succeeded (the DDS side checked no cause is present): start afresh.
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

void Actuator::catch_up_mode(std::uint64_t epoch, const control::StateEstimate& estimate) {
  ModeCommand mode;
  if (epoch > mode_.epoch && mode_in.read_new(mode) && mode.epoch != mode_.epoch)
    enter(mode, estimate);
}

void Actuator::take_setpoints(const control::StateEstimate& estimate) {
  SetpointCommand setpoint;
  while (setpoint_in.try_pop(setpoint)) {
    catch_up_mode(setpoint.epoch, estimate);
    // The DDS side refuses setpoints while a motion runs (issue 10 item 3); what still gets
    // here and is refused (the state changed in between) is counted, never dropped silently.
    const bool current = setpoint.epoch == mode_.epoch && !fault_latched_;
    if (!current || !pipeline_.push_setpoint(setpoint.setpoint, setpoint.arrival_ns))
      ++rt_refused_setpoints_;
  }
}

void Actuator::take_motion_requests(const control::StateEstimate& estimate) {
  MotionRequest request;
  while (motion_in.try_pop(request)) {
    catch_up_mode(request.epoch, estimate);
    const bool current = request.epoch == mode_.epoch && !fault_latched_;
    if (!current || !pipeline_.start_motion(request.spec, request.tag)) {
      // The state changed between the DDS side's check and now.
      motion_out.try_push(MotionUpdate{request.tag, motion::MotionPhase::kAborted,
                                       "the actuator left ACTIVE before the motion started"});
    }
  }
}

void Actuator::publish_motion_events() {
  MotionUpdate event;
  while (pipeline_.pop_motion_event(event)) {
    const auto points = pipeline_.motion().sweep_points();
    if (event.phase == motion::MotionPhase::kCompleted && !points.empty()) {  // a sweep's
      SweepResult result;
      result.tag = event.tag;
      result.count = static_cast<std::uint32_t>(points.size());
      std::copy(points.begin(), points.end(), result.points.begin());
      sweep_out.write(result);
    }
    // A full queue loses the update (the DDS side drains it every few ms; 64 deep).
    motion_out.try_push(event);
  }
}

double Actuator::close_loop(std::int64_t now_ns, const plant::SensorFrame& frame,
                            const control::StateEstimate& estimate, double dt,
                            std::uint32_t& limit_flags) {
  const motion::DemandPipeline::Output& out =
      pipeline_.step(now_ns, dt, frame, estimate.position_m);
  if (out.soft_limited) limit_flags |= service::bit(service::LimitFlag::kSoftStroke);
  if (out.setpoint_stale) limit_flags |= service::bit(service::LimitFlag::kSetpointStale);
  const double spool_m = selector_.step(frame, estimate, out.demand, dt).spool_demand_m;
  const bool saturated = selector_.kind() == control::ControllerKind::kSlidingMode
                             ? selector_.smc_output().spool_saturated
                             : selector_.linear_output().spool_saturated;
  if (saturated) limit_flags |= service::bit(service::LimitFlag::kSpoolSaturated);
  return spool_m;
}

void Actuator::latch_fault(service::FaultSet faults, const control::StateEstimate& estimate) {
  const bool was_closed = pipeline_.mode() != motion::PipelineMode::kOpenLoop;
  latched_faults_ |= faults;
  if (fault_latched_) return;
  fault_latched_ = true;
  const std::string_view reason =
      monitor_.first_fault() != 0 ? monitor_.first_fault_reason() : loop_fault_reason_.view();
  const std::size_t n = std::min(reason.size(), fault_reason_.size() - 1);
  std::copy_n(reason.begin(), n, fault_reason_.begin());
  fault_reason_[n] = '\0';
  pipeline_.abort_motion("fault");
  // "hold" closes the loop on where the piston is (not on the demand: a following error
  // would carry on), and only if the loop was closed when the fault came.
  hold_in_fault_ = was_closed;
  pipeline_.enter(motion::PipelineMode::kOpenLoop, estimate.position_m, 0.0);
  if (hold_in_fault_) {
    pipeline_.enter(motion::PipelineMode::kHold, estimate.position_m, 0.0);
    smc_.reset(control::Demand{estimate.position_m, 0.0, 0.0, 0.0});
  }
}

double Actuator::safe_command(std::int64_t now_ns, const plant::SensorFrame& frame,
                              const control::StateEstimate& estimate, double dt,
                              std::uint32_t& limit_flags) {
  switch (supervision::safe_action(config_.safe_state, latched_faults_)) {
    case supervision::SafeAction::kHoldPosition:
      if (hold_in_fault_) return close_loop(now_ns, frame, estimate, dt, limit_flags);
      break;
    case supervision::SafeAction::kRetract:
      return retract_spool_m_;
    case supervision::SafeAction::kNullSpool:
      break;
  }
  // A later fault can end a hold in the safe state: the demand then follows the piston.
  if (pipeline_.mode() != motion::PipelineMode::kOpenLoop)
    pipeline_.enter(motion::PipelineMode::kOpenLoop, estimate.position_m, 0.0);
  pipeline_.step(now_ns, dt, frame, estimate.position_m);
  return 0.0;
}

service::FaultSet Actuator::stall_faults(const rt::CycleInfo& info) {
  if (config_.backend == service::BackendKind::kSimulated || info.latency_ns <= max_stall_ns_)
    return 0;
  loop_fault_reason_.clear();
  loop_fault_reason_ << "loop stalled " << static_cast<double>(info.latency_ns) * 1e-6
                     << " ms > rt.max_stall_s " << static_cast<double>(max_stall_ns_) * 1e-6
                     << " ms (hardware backend)";
  return service::bit(service::Fault::kRtOverrun);
}

double Actuator::frame_dt(const plant::SensorFrame& frame) {
  const double dt = frame.time_s - last_frame_time_s_;
  const bool valid = last_frame_time_s_ >= 0.0 && std::isfinite(dt) && dt > 0.0;
  last_frame_time_s_ = frame.time_s;
  return valid ? dt : period_s_;
}

void Actuator::step(const rt::CycleInfo& info, service::FaultSet loop_faults,
                    TelemetrySample* telemetry) {
  const plant::SensorFrame frame = plant_.sensor_frame();  // a copy: advance() overwrites it
  // Two clocks (issue 10 item 2): the loop's (the periods this call stands for: the demand
  // and the controllers run that long) and the backend's (the time between the frames: what
  // the estimator and the sensor checks judge). After a stall the frame in hand is the one
  // from before it; judging it with the stalled wall time made a sensor look stale.
  const double dt = static_cast<double>(info.periods) * period_s_;
  const double sensor_dt = frame_dt(frame);
  const std::int64_t now_ns = info.scheduled_ns;
  const control::StateEstimate estimate = estimator_.step(frame, sensor_dt);
  if (loop_faults != 0 && monitor_.first_fault() == 0) {
    loop_fault_reason_.clear();
    loop_fault_reason_ << "late wake-ups in a row (rt.max_consecutive_late_cycles)";
  }
  loop_faults |= stall_faults(info);

  ModeCommand mode;
  if (mode_in.read_new(mode) && mode.epoch != mode_.epoch) enter(mode, estimate);
  ActiveTuning tuning;
  if (tuning_in.read_new(tuning)) apply(tuning);
  take_setpoints(estimate);
  take_motion_requests(estimate);

  std::uint32_t limit_flags = 0;
  if (fault_latched_) {
    // The safe state at once, without waiting for the DDS side to confirm FAULT.
    spool_command_m_ = safe_command(now_ns, frame, estimate, dt, limit_flags);
  } else if (service::loop_closed(mode_.state)) {
    spool_command_m_ = close_loop(now_ns, frame, estimate, dt, limit_flags);
  } else {
    // INIT, DISABLED: valve at null; the demand follows the piston so that HOLD starts where
    // it stands.
    pipeline_.step(now_ns, dt, frame, estimate.position_m);
    spool_command_m_ = 0.0;
  }
  const service::FaultSet faults =
      monitor_.step(frame, estimate, pipeline_.output().demand, spool_command_m_,
                    service::loop_closed(mode_.state) && !fault_latched_, sensor_dt,
                    pipeline_.motion().demand_oscillates()) |
      loop_faults;
  if (faults != 0) {
    latch_fault(faults, estimate);
    if (!std::isfinite(spool_command_m_)) spool_command_m_ = 0.0;
  }
  publish_motion_events();

  plant_.apply_valve_command(spool_command_m_);
  for (std::uint32_t i = 0; i < info.periods; ++i) plant_.advance();

  if (telemetry != nullptr) {
    telemetry->sequence_number = ++telemetry_sequence_;
    telemetry->sample_time_ns = info.scheduled_ns;
    telemetry->frame = frame;
    telemetry->estimate = estimate;
    telemetry->mass_ratio = estimator_.output().mass_ratio;
    telemetry->demand = pipeline_.output().demand;
    telemetry->smc = selector_.smc_output();
    telemetry->controller = selector_.kind();
    telemetry->transfer_offset_m = selector_.output().transfer_offset_m;
    telemetry->spool_command_m = spool_command_m_;
    telemetry->state = mode_.state;
    telemetry->limit_flags = limit_flags;
    telemetry->active_faults = faults;
    const bool at_rest = !fault_latched_ && pipeline_.output().at_rest;
    feedback_out.write(RtFeedback{mode_.epoch, at_rest, faults, latched_faults_, fault_reason_,
                                  rt_refused_setpoints_});
  }
}

}  // namespace isa::daemon
