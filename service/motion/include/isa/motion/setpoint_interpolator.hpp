// Setpoint stream -> demand at the loop's time.
//
// The stream is a polyline of timestamped points (time, position, optional feed-forward);
// the demand at the loop's time is read off it by linear interpolation between the two
// points around that time:
//  - a setpoint stamped with its time (time_ns != 0) applies exactly then: a client that
//    stamps its stream ahead gets no lag at all;
//  - one stamped 0 ("now") applies one setpoint interval after it arrives, so the demand
//    always has the next point to move towards: such a stream is followed with a lag of one
//    interval (1 ms for a 1 kHz stream). The interval is the arrivals' spacing, smoothed.
//  - Past the newest point the demand holds it (velocity and acceleration zero): a late
//    stream is never extrapolated. `stale` is raised when the newest setpoint arrived more
//    than stale_intervals intervals ago.
// Velocity: the feed-forward, interpolated, for a segment whose end carries one; else the
// segment's slope (the exact derivative of the interpolated position). Acceleration and
// jerk: the feed-forward, interpolated, or zero. (The wire's Setpoint has no jerk: the
// service passes 0; a stream computed in-process, such as isa-sim's stimuli, carries it.)
// At a point's own time the demand is that point exactly, feed-forward included, provided a
// later point is already there: a stream stamped at least one interval ahead is followed
// without interpolation error.
// Capacity: 16 points. A point that finds them all ahead of now is refused (push() returns
// false, the caller counts it); the points already accepted are never replaced.
// Continuity: restart() and anchor() start the polyline at a given demand now (a hand-over;
// a switch between raw and shaped following); a new point
// never changes the demand already in progress (points after it are replaced, and a point
// in the past applies at once, the only case where the position jumps).
// Everything here is RT-safe (fixed storage, no allocation, no exceptions).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "isa/control/demand.hpp"

namespace isa::motion {

struct TimedSetpoint {
  std::int64_t time_ns = 0;  // when the position applies, loop clock; 0: now (see above)
  double position_m = 0.0;
  bool has_feed_forward = false;
  double velocity_m_s = 0.0;  // feed-forward, used when has_feed_forward
  double acceleration_m_s2 = 0.0;
  bool use_generator = false;  // through the configured demand shaper (else raw)
  double jerk_m_s3 = 0.0;      // feed-forward, used when has_feed_forward
};

// A planned demand (position and its derivatives, e.g. computed ahead by the caller) as the
// setpoint that applies at `time_ns`, the derivatives as feed-forward. Sent at least one
// interval ahead, the interpolator hands it over exactly at its time.
TimedSetpoint planned_setpoint(std::int64_t time_ns, const control::Demand& demand);

class SetpointInterpolator {
 public:
  struct Params {
    std::int64_t initial_interval_ns = 1'000'000;  // assumed until two setpoints arrived
    std::int64_t min_interval_ns = 100'000;        // the loop period
    std::int64_t max_interval_ns = 100'000'000;
    double stale_intervals = 2.0;  // stale: the newest arrived this many intervals ago
  };

  struct Sample {
    control::Demand demand;
    bool has_setpoint = false;  // a setpoint arrived since the last restart()
    bool stale = false;
    bool use_generator = false;  // of the newest setpoint
  };

  explicit SetpointInterpolator(const Params& params);

  // Forget the stream; the demand holds `state` until a setpoint arrives.
  void restart(std::int64_t now_ns, const control::Demand& state);
  // Continue from `state` now towards the points still ahead.
  void anchor(std::int64_t now_ns, const control::Demand& state);
  // A new setpoint arrived at `now_ns` (non-finite values must be rejected before). False:
  // refused, the 16 points are all still ahead.
  bool push(const TimedSetpoint& setpoint, std::int64_t now_ns);
  // The demand at `now_ns` (non-decreasing over calls).
  Sample sample(std::int64_t now_ns);

  std::int64_t interval_ns() const { return interval_ns_; }

 private:
  struct Point {
    std::int64_t time_ns;
    double position_m;
    bool has_feed_forward;
    double velocity_m_s;
    double acceleration_m_s2;
    double jerk_m_s3;
  };
  static constexpr std::size_t kCapacity = 16;

  control::Demand evaluate(std::int64_t now_ns) const;
  void drop_passed(std::int64_t now_ns);

  Params params_;
  std::array<Point, kCapacity> points_{};  // times strictly increasing
  std::size_t count_ = 0;
  std::int64_t interval_ns_;
  std::int64_t last_arrival_ns_ = 0;
  int arrivals_ = 0;  // since the restart, saturating at 2
  bool use_generator_ = false;
};

}  // namespace isa::motion
