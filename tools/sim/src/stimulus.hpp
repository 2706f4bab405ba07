// The study's demand plan (DemandSpec) as the setpoint stream a client would send the
// service: one setpoint per loop period, each stamped with its own time and sent one period
// ahead, so the loop's setpoint interpolator hands the controller exactly the planned value
// at each period (setpoint_interpolator.hpp).
//  - step, ramp, raw: the raw value with its feed-forward (a ramp's velocity, else zero);
//  - step, ramp, shaped: the raw value through the loop's demand shaper (use_generator; the
//    scenario's four-pole filter or constrained trajectory);
//  - sine, stepped sine: analytic, with velocity, acceleration and jerk as feed-forward.
// Not real-time.
#pragma once

#include <cstdint>
#include <vector>

#include "isa/control/demand_shaper.hpp"
#include "isa/motion/setpoint_interpolator.hpp"
#include "isa/sim/scenario.hpp"

namespace isa::sim {

class Stimulus {
 public:
  explicit Stimulus(const Scenario& scenario);

  // The setpoint for loop time `time_ns`, stamped with it.
  motion::TimedSetpoint setpoint(std::int64_t time_ns) const;
  // The raw demand at `t_s` (before shaping), for the trace.
  double raw_m(double t_s) const;
  // The loop's demand source for shaped steps and ramps (raw otherwise).
  control::DemandSource source() const;

  // One stepped-sine segment: frequency, start, and the measurement window.
  struct Segment {
    double frequency_hz, start_s, measure_from_s, end_s;
  };
  const std::vector<Segment>& segments() const { return segments_; }

 private:
  const Segment& segment_at(double t_s) const;

  DemandSpec demand_;
  double start_m_;
  std::vector<Segment> segments_;
};

}  // namespace isa::sim
