#include "isa/motion/setpoint_interpolator.hpp"

#include <algorithm>

namespace isa::motion {
namespace {

double lerp(double a, double b, double f) {
  return a + (b - a) * f;
}

}  // namespace

TimedSetpoint planned_setpoint(std::int64_t time_ns, const control::Demand& demand) {
  TimedSetpoint setpoint;
  setpoint.time_ns = time_ns;
  setpoint.position_m = demand.position_m;
  setpoint.has_feed_forward = true;
  setpoint.velocity_m_s = demand.velocity_m_s;
  setpoint.acceleration_m_s2 = demand.acceleration_m_s2;
  setpoint.jerk_m_s3 = demand.jerk_m_s3;
  return setpoint;
}

SetpointInterpolator::SetpointInterpolator(const Params& params)
    : params_(params), interval_ns_(params.initial_interval_ns) {
  restart(0, control::Demand{});
}

void SetpointInterpolator::restart(std::int64_t now_ns, const control::Demand& state) {
  count_ = 1;
  anchor(now_ns, state);
  arrivals_ = 0;
  interval_ns_ = params_.initial_interval_ns;
  use_generator_ = false;
}

void SetpointInterpolator::anchor(std::int64_t now_ns, const control::Demand& state) {
  drop_passed(now_ns);
  points_[0] = Point{
      now_ns, state.position_m, true, state.velocity_m_s, state.acceleration_m_s2, state.jerk_m_s3};
}

control::Demand SetpointInterpolator::evaluate(std::int64_t now_ns) const {
  std::size_t i = 0;
  while (i + 1 < count_ && points_[i + 1].time_ns <= now_ns) ++i;
  const Point& a = points_[i];
  if (i + 1 == count_ || now_ns < a.time_ns) return control::Demand{a.position_m, 0.0, 0.0, 0.0};
  const Point& b = points_[i + 1];
  const double span_s = static_cast<double>(b.time_ns - a.time_ns) * 1e-9;
  const double f = static_cast<double>(now_ns - a.time_ns) * 1e-9 / span_s;
  control::Demand d{lerp(a.position_m, b.position_m, f), (b.position_m - a.position_m) / span_s,
                    0.0, 0.0};
  if (b.has_feed_forward) {
    const Point& from = a.has_feed_forward ? a : b;
    d.velocity_m_s = lerp(from.velocity_m_s, b.velocity_m_s, f);
    d.acceleration_m_s2 = lerp(from.acceleration_m_s2, b.acceleration_m_s2, f);
    d.jerk_m_s3 = lerp(from.jerk_m_s3, b.jerk_m_s3, f);
  }
  return d;
}

// Keeps the point at or before `now_ns` that the current segment starts from.
void SetpointInterpolator::drop_passed(std::int64_t now_ns) {
  std::size_t first = 0;
  while (first + 1 < count_ && points_[first + 1].time_ns <= now_ns) ++first;
  if (first == 0) return;
  std::copy(points_.begin() + first, points_.begin() + count_, points_.begin());
  count_ -= first;
}

bool SetpointInterpolator::push(const TimedSetpoint& setpoint, std::int64_t now_ns) {
  if (arrivals_ > 0) {
    const std::int64_t spacing =
        std::clamp(now_ns - last_arrival_ns_, params_.min_interval_ns, params_.max_interval_ns);
    // The first spacing is taken as it is; later ones are smoothed against jitter.
    interval_ns_ = arrivals_ == 1 ? spacing : interval_ns_ + (spacing - interval_ns_) / 4;
  }
  arrivals_ = std::min(arrivals_ + 1, 2);
  last_arrival_ns_ = now_ns;
  use_generator_ = setpoint.use_generator;

  const Point point{setpoint.time_ns != 0 ? setpoint.time_ns : now_ns + interval_ns_,
                    setpoint.position_m,
                    setpoint.has_feed_forward,
                    setpoint.velocity_m_s,
                    setpoint.acceleration_m_s2,
                    setpoint.jerk_m_s3};
  if (point.time_ns <= now_ns) {  // its time has passed: it applies at once
    points_[0] = point;
    points_[0].time_ns = now_ns;
    count_ = 1;
    return true;
  }
  const control::Demand current = evaluate(now_ns);
  drop_passed(now_ns);
  // Points at or after the new one's time are superseded by it.
  while (count_ > 0 && points_[count_ - 1].time_ns >= point.time_ns) --count_;
  // If the segment in progress changed, or the demand is holding past the last point,
  // restart it from the demand now, so the demand does not jump.
  if (count_ == 1 && points_[0].time_ns < now_ns) {
    points_[0] = Point{now_ns,
                       current.position_m,
                       point.has_feed_forward,
                       current.velocity_m_s,
                       current.acceleration_m_s2,
                       current.jerk_m_s3};
    count_ = 1;
  }
  if (count_ == kCapacity) return false;
  points_[count_++] = point;
  return true;
}

SetpointInterpolator::Sample SetpointInterpolator::sample(std::int64_t now_ns) {
  drop_passed(now_ns);
  Sample s;
  s.demand = evaluate(now_ns);
  s.has_setpoint = arrivals_ > 0;
  s.use_generator = use_generator_;
  s.stale = arrivals_ > 0 && static_cast<double>(now_ns - last_arrival_ns_) >
                                 params_.stale_intervals * static_cast<double>(interval_ns_);
  return s;
}

}  // namespace isa::motion
