#include "isa/motion/demand_pipeline.hpp"

namespace isa::motion {

DemandPipeline::DemandPipeline(const control::NominalModel& model, const Params& params)
    : soft_limits_(params.motion.soft_limits),
      shaper_(model, params.shaper, params.source),
      interpolator_(params.interpolator),
      runner_(model, params.motion) {
  reset_at(0.0);
}

void DemandPipeline::reset_at(double position_m) {
  const control::Demand rest{position_m, 0.0, 0.0, 0.0};
  shaper_.reset(rest);
  runner_.hold(rest, soft_limits_.clamp(position_m));
  following_setpoints_ = false;
  output_.demand = rest;
}

void DemandPipeline::enter(PipelineMode mode, double measured_position_m,
                           double stop_deceleration_m_s2) {
  const PipelineMode previous = mode_;
  mode_ = mode;
  following_setpoints_ = false;
  switch (mode) {
    case PipelineMode::kOpenLoop:
      runner_.abort("disabled");
      break;
    case PipelineMode::kHold:
      runner_.abort("hold");
      if (previous == PipelineMode::kOpenLoop) {
        reset_at(measured_position_m);
      } else {
        runner_.hold(output_.demand, soft_limits_.clamp(output_.demand.position_m));
      }
      break;
    case PipelineMode::kActive:
      // Holds on (the runner's generator) until a setpoint or a motion takes over.
      if (previous == PipelineMode::kOpenLoop) reset_at(measured_position_m);
      break;
    case PipelineMode::kStopping:
      runner_.abort("stopping");
      if (previous == PipelineMode::kOpenLoop) reset_at(measured_position_m);
      runner_.stop(output_.demand, stop_deceleration_m_s2);
      break;
  }
}

bool DemandPipeline::push_setpoint(const TimedSetpoint& setpoint, std::int64_t now_ns) {
  if (mode_ != PipelineMode::kActive || runner_.phase() == MotionPhase::kRunning) return false;
  if (!following_setpoints_) {
    // Take over from the demand as it is; the stream starts from there.
    interpolator_.restart(now_ns, output_.demand);
    via_shaper_ = setpoint.use_generator;
    if (via_shaper_) shaper_.reset(output_.demand);
    following_setpoints_ = true;
  }
  return interpolator_.push(setpoint, now_ns);
}

bool DemandPipeline::start_motion(const MotionSpec& spec, std::uint64_t tag) {
  if (mode_ != PipelineMode::kActive) return false;
  runner_.start(spec, tag);
  return true;
}

control::Demand DemandPipeline::follow_setpoints(std::int64_t now_ns, double dt_s,
                                                 const plant::SensorFrame& frame) {
  SetpointInterpolator::Sample sample = interpolator_.sample(now_ns);
  if (sample.use_generator != via_shaper_) {
    via_shaper_ = sample.use_generator;
    if (via_shaper_) {
      shaper_.reset(output_.demand);
    } else {
      interpolator_.anchor(now_ns, output_.demand);
      sample = interpolator_.sample(now_ns);
    }
  }
  output_.setpoint_stale = sample.stale;
  if (!via_shaper_) return sample.demand;
  return shaper_.step(sample.demand.position_m, frame, dt_s);
}

const DemandPipeline::Output& DemandPipeline::step(std::int64_t now_ns, double dt_s,
                                                   const plant::SensorFrame& frame,
                                                   double measured_position_m) {
  output_.setpoint_stale = false;
  output_.soft_limited = false;
  output_.at_rest = false;
  if (mode_ == PipelineMode::kOpenLoop) {
    // The valve is not controlled: the demand follows the piston, so HOLD starts there.
    reset_at(measured_position_m);
    output_.following_setpoints = false;
    return output_;
  }
  if (following_setpoints_ && runner_.due(now_ns)) following_setpoints_ = false;
  control::Demand demand =
      following_setpoints_ ? follow_setpoints(now_ns, dt_s, frame)
                           : runner_.step(now_ns, dt_s, output_.demand, frame, measured_position_m);
  const double clamped = soft_limits_.clamp(demand.position_m);
  if (clamped != demand.position_m) {
    demand = control::Demand{clamped, 0.0, 0.0, 0.0};
    output_.soft_limited = true;
  }
  output_.demand = demand;
  output_.at_rest = mode_ == PipelineMode::kStopping && runner_.at_rest();
  output_.following_setpoints = following_setpoints_;
  return output_;
}

}  // namespace isa::motion
