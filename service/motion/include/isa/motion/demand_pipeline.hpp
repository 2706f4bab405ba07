// What the controller follows, in every state: one demand per loop cycle from the setpoint
// stream, a motion command, a hold or a stop, with continuous hand-overs between them.
//
//   OPEN_LOOP (INIT, DISABLED, FAULT with the valve off): the demand is the measured
//             position, everything reset there every cycle.
//   HOLD      latches a position on entry: from the open loop the measured position (all
//             reset there); from a closed loop the current demand, continued through the
//             generator from its full state (bumpless even if it was still moving). A waiting
//             or running motion is aborted ("hold").
//   ACTIVE    holds on where it was until a setpoint arrives or a motion starts. Setpoints
//             (SetpointInterpolator) are followed through the DemandShaper (configured
//             source: raw / linear filter / constrained trajectory) when use_generator, else
//             raw with their feed-forward; while a motion runs they are ignored (push
//             returns false), after it ends the next one takes over from where it left the
//             demand. A motion (MotionRunner) takes over at its start time from the demand.
//   STOPPING  brakes from the current demand to rest (the deceleration given on entry, the
//             generator's jerk limit, without reversing, harder if a soft limit is near:
//             BrakeProfile); at_rest once there. A motion is aborted ("stopping").
// Continuity: every hand-over starts the new source from the last demand: the shaper, the
// generator, the brake and the interpolator from its position (and, where they can, its
// derivatives):
// no jump in position, nor in velocity and acceleration except into a raw source (raw
// setpoints, STEP), which has no derivatives to match. Switching the shaper's source is
// bumpless (DemandShaper). The soft stroke limits clamp every demand (derivatives then zero)
// and raise soft_limited.
// RT-safety: everything but the constructor is RT-safe (no allocation, locks, logging or
// exceptions).
#pragma once

#include <cstdint>

#include "isa/control/demand.hpp"
#include "isa/control/demand_shaper.hpp"
#include "isa/control/nominal_model.hpp"
#include "isa/motion/motion_runner.hpp"
#include "isa/motion/motion_spec.hpp"
#include "isa/motion/setpoint_interpolator.hpp"
#include "isa/motion/stopping.hpp"
#include "isa/plant/sensor_frame.hpp"

namespace isa::motion {

// The service's states as the demand sees them (INIT, DISABLED and FAULT with the valve not
// controlled are OPEN_LOOP).
enum class PipelineMode : std::uint8_t { kOpenLoop, kHold, kActive, kStopping };

class DemandPipeline {
 public:
  struct Params {
    control::DemandShaper::Params shaper;
    control::DemandSource source = control::DemandSource::kConstrainedTrajectory;
    SetpointInterpolator::Params interpolator;
    MotionRunner::Params motion;  // its soft_limits clamp every demand
  };

  struct Output {
    control::Demand demand;
    bool soft_limited = false;         // LIMIT_SOFT_STROKE: the demand was clamped
    bool setpoint_stale = false;       // LIMIT_SETPOINT_STALE: following a late stream
    bool at_rest = false;              // STOPPING: come to rest, HOLD may follow
    bool following_setpoints = false;  // else a motion, hold or stop drives the demand
  };

  // `model` must outlive the pipeline. Throws config::ConfigError on bad params. Starts in
  // OPEN_LOOP at 0.
  DemandPipeline(const control::NominalModel& model, const Params& params);

  // A state change, before the cycle's step(). `measured_position_m`: latched entering HOLD
  // from the open loop; `stop_deceleration_m_s2`: STOPPING's braking.
  void enter(PipelineMode mode, double measured_position_m, double stop_deceleration_m_s2);
  // The shaper's source for setpoints with use_generator (bumpless).
  void select(control::DemandSource source) { shaper_.select(source); }
  // A validated setpoint, arrived at `now_ns`. False (ignored) outside ACTIVE, while a
  // motion runs, or when the interpolator's 16 points are all still ahead.
  bool push_setpoint(const TimedSetpoint& setpoint, std::int64_t now_ns);
  // A validated motion, tagged for its events. False (not taken) outside ACTIVE.
  bool start_motion(const MotionSpec& spec, std::uint64_t tag);
  // Ends the waiting or running motion (`reason`: a static string).
  void abort_motion(const char* reason) { runner_.abort(reason); }

  // One cycle at `now_ns` (the loop's clock): the demand to follow now. `frame` supplies the
  // pressures, `measured_position_m` the position (the state estimate) for the open loop and
  // sweeps.
  const Output& step(std::int64_t now_ns, double dt_s, const plant::SensorFrame& frame,
                     double measured_position_m);

  const Output& output() const { return output_; }
  PipelineMode mode() const { return mode_; }
  const MotionRunner& motion() const { return runner_; }
  // The oldest motion phase change not yet taken (to publish MotionResults).
  bool pop_motion_event(MotionEvent& event) { return runner_.pop_event(event); }
  const control::DemandShaper& shaper() const { return shaper_; }

 private:
  void reset_at(double position_m);
  control::Demand follow_setpoints(std::int64_t now_ns, double dt_s,
                                   const plant::SensorFrame& frame);

  SoftLimits soft_limits_;
  control::DemandShaper shaper_;
  SetpointInterpolator interpolator_;
  MotionRunner runner_;
  PipelineMode mode_ = PipelineMode::kOpenLoop;
  bool following_setpoints_ = false;
  bool via_shaper_ = false;  // the setpoints in use go through the shaper
  Output output_;
};

}  // namespace isa::motion
