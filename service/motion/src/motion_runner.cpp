#include "isa/motion/motion_runner.hpp"

#include <cmath>
#include <numbers>

namespace isa::motion {
namespace {

using Caps = control::ConstrainedTrajectoryGenerator::LimitCaps;

std::int64_t to_ns(double s) {
  return static_cast<std::int64_t>(std::llround(s * 1e9));
}
double to_s(std::int64_t ns) {
  return static_cast<double>(ns) * 1e-9;
}

}  // namespace

MotionRunner::MotionRunner(const control::NominalModel& model, const Params& params)
    : params_(params), generator_(model, params.trajectory) {}

void MotionRunner::set_phase(MotionPhase phase, const char* reason) {
  phase_ = phase;
  reason_ = reason;
  if (event_count_ == kEventCapacity) {  // the oldest is lost; counted for the caller
    event_head_ = (event_head_ + 1) % kEventCapacity;
    --event_count_;
    ++dropped_events_;
  }
  events_[(event_head_ + event_count_) % kEventCapacity] = MotionEvent{tag_, phase, reason};
  ++event_count_;
}

bool MotionRunner::pop_event(MotionEvent& event) {
  if (event_count_ == 0) return false;
  event = events_[event_head_];
  event_head_ = (event_head_ + 1) % kEventCapacity;
  --event_count_;
  return true;
}

void MotionRunner::start(const MotionSpec& spec, std::uint64_t tag) {
  abort(spec.kind == MotionKind::kStop ? "stopped" : "replaced by a new motion");
  spec_ = spec;
  tag_ = tag;
  point_count_ = 0;
  set_phase(MotionPhase::kWaiting);
}

void MotionRunner::abort(const char* reason) {
  if (!busy()) return;
  const bool moving = phase_ == MotionPhase::kRunning;
  set_phase(MotionPhase::kAborted, reason);
  if (moving) stop(output_, params_.stop_deceleration_m_s2);
}

void MotionRunner::drive_generator(const control::Demand& from, double target_m, const Caps& caps) {
  drive_ = Drive::kGenerator;
  generator_.set_limit_caps(caps);
  // A large acceleration (a fast sine's) is released first with a raised jerk (stopping.hpp);
  // the generator takes over from there.
  release_.plan(from, params_.trajectory.jerk_limit_m_s3);
  release_elapsed_s_ = 0.0;
  if (release_.duration_s() == 0.0) generator_.reset(from);
  output_ = from;
  target_m_ = target_m;
  complete_at_rest_ = false;
  oscillate_at_rest_ = false;
}

void MotionRunner::hold(const control::Demand& from, double position_m) {
  drive_generator(from, position_m, Caps{});
}

void MotionRunner::stop(const control::Demand& from, double deceleration_m_s2) {
  // A brake that would run past a soft limit brakes harder, just enough (bisection), up to
  // the generator's acceleration cap.
  const double jerk = params_.trajectory.jerk_limit_m_s3;
  const auto inside = [&](double deceleration) {
    brake_.plan(from, deceleration, jerk);
    const double x = brake_.end().position_m;
    return params_.soft_limits.clamp(x) == x;
  };
  double deceleration = deceleration_m_s2;
  double hardest = params_.trajectory.acceleration_cap_m_s2;
  if (!inside(deceleration) && deceleration < hardest) {
    double soft = deceleration;
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (soft + hardest);
      (inside(mid) ? hardest : soft) = mid;
    }
    deceleration = hardest;
  }
  brake_.plan(from, deceleration, jerk);
  brake_deceleration_m_s2_ = deceleration;
  brake_elapsed_s_ = 0.0;
  drive_ = Drive::kBrake;
  output_ = from;
  complete_at_rest_ = false;
  oscillate_at_rest_ = false;
}

void MotionRunner::step_brake(double dt_s) {
  brake_elapsed_s_ += dt_s;
  output_ = brake_.at(brake_elapsed_s_);
  if (brake_elapsed_s_ < brake_.duration_s()) return;
  const control::Demand end = brake_.end();
  if (std::abs(end.velocity_m_s) > 0.0) {  // it could only take the acceleration off
    brake_.plan(end, brake_deceleration_m_s2_, params_.trajectory.jerk_limit_m_s3);
    brake_elapsed_s_ = 0.0;
    return;
  }
  const bool completes = complete_at_rest_;
  hold(end, end.position_m);
  if (completes && phase_ == MotionPhase::kRunning) complete();
}

bool MotionRunner::due(std::int64_t now_ns) const {
  return phase_ == MotionPhase::kWaiting && now_ns >= spec_.start_time_ns;
}

bool MotionRunner::resting(const control::Demand& d, double target_m) const {
  return std::abs(d.position_m - target_m) <= params_.rest_position_m &&
         std::abs(d.velocity_m_s) <= params_.rest_velocity_m_s &&
         std::abs(d.acceleration_m_s2) <= params_.rest_acceleration_m_s2;
}

bool MotionRunner::at_rest() const {
  return drive_ == Drive::kGenerator && resting(output_, target_m_);
}

void MotionRunner::complete() {
  set_phase(MotionPhase::kCompleted);
}

void MotionRunner::begin(std::int64_t now_ns, double dt_s, const control::Demand& from) {
  set_phase(MotionPhase::kRunning);
  switch (spec_.kind) {
    case MotionKind::kMoveTo:
      drive_generator(
          from, spec_.target_position_m,
          Caps{spec_.max_velocity_m_s, spec_.max_acceleration_m_s2, spec_.max_jerk_m_s3});
      complete_at_rest_ = true;
      break;
    case MotionKind::kStep:
      hold(control::Demand{spec_.target_position_m, 0.0, 0.0, 0.0}, spec_.target_position_m);
      complete();
      break;
    case MotionKind::kSine:
    case MotionKind::kSweep:
      if (resting(from, spec_.centre_position_m)) {
        // Phase zero exactly at the start time if it fell within the last period; one long
        // past (a late command) would skip the fade-in, so the sine starts now instead.
        const bool on_time = spec_.start_time_ns != 0 && now_ns - spec_.start_time_ns < to_ns(dt_s);
        output_ = from;
        begin_oscillation(on_time ? spec_.start_time_ns : now_ns);
      } else {
        hold(from, spec_.centre_position_m);
        oscillate_at_rest_ = true;
      }
      break;
    case MotionKind::kStop:
      stop(from, spec_.max_acceleration_m_s2 > 0.0 ? spec_.max_acceleration_m_s2
                                                   : params_.stop_deceleration_m_s2);
      complete_at_rest_ = true;
      break;
  }
}

void MotionRunner::begin_oscillation(std::int64_t origin_ns) {
  oscillate_at_rest_ = false;
  complete_at_rest_ = false;
  if (spec_.kind == MotionKind::kSweep) {
    drive_ = Drive::kSweep;
    point_count_ = 0;
    enter_sweep_stage(-1, origin_ns);
    return;
  }
  drive_ = Drive::kSine;
  const double f = spec_.frequency_Hz;
  double fade_s = whole_periods_s(f, params_.fade_min_s);
  if (spec_.duration_s > 0.0) fade_s = std::min(fade_s, spec_.duration_s / 2.0);
  segment_ = SineSegment{
      spec_.centre_position_m, spec_.amplitude_m, f, fade_s, spec_.duration_s > 0.0 ? fade_s : 0.0,
      spec_.duration_s};
  origin_ns_ = origin_ns;
  length_ns_ = to_ns(spec_.duration_s);
}

void MotionRunner::enter_sweep_stage(int stage, std::int64_t start_ns) {
  stage_ = stage;
  origin_ns_ = start_ns;
  const auto count = static_cast<int>(spec_.frequency_count);
  const double f =
      sweep_frequency_Hz(spec_, static_cast<std::uint32_t>(std::clamp(stage, 0, count - 1)));
  segment_ = SineSegment{spec_.centre_position_m, spec_.amplitude_m, f, 0.0, 0.0, 0.0};
  if (stage < 0 || stage >= count) {
    const double fade_s = whole_periods_s(f, params_.fade_min_s);
    (stage < 0 ? segment_.fade_in_s : segment_.fade_out_s) = fade_s;
    segment_.length_s = fade_s;
  } else {
    segment_.length_s = (spec_.settle_cycles + spec_.measure_cycles) / f;
    fit_.reset(2.0 * std::numbers::pi * f, spec_.centre_position_m);
  }
  length_ns_ = to_ns(segment_.length_s);
}

void MotionRunner::finish_sweep_stage() {
  const signal::FrequencyResponseFit::Result r = fit_.result();
  double phase = r.phase_rad;
  if (point_count_ > 0) {
    const double previous = points_[point_count_ - 1].phase_rad;
    phase -= 2.0 * std::numbers::pi * std::round((phase - previous) / (2.0 * std::numbers::pi));
  }
  points_[point_count_++] = SweepPoint{segment_.frequency_Hz, r.gain, phase};
}

void MotionRunner::step_sweep(std::int64_t now_ns, double measured_position_m) {
  const auto count = static_cast<int>(spec_.frequency_count);
  // Stages end after whole periods, at a zero crossing; the next starts exactly there.
  while (now_ns - origin_ns_ >= length_ns_) {
    if (stage_ >= 0 && stage_ < count) finish_sweep_stage();
    if (stage_ == count) {
      hold(control::Demand{spec_.centre_position_m, 0.0, 0.0, 0.0}, spec_.centre_position_m);
      complete();
      return;
    }
    enter_sweep_stage(stage_ + 1, origin_ns_ + length_ns_);
  }
  const double t = to_s(now_ns - origin_ns_);
  output_ = sine_demand(segment_, t);
  if (stage_ >= 0 && stage_ < count && t >= spec_.settle_cycles / segment_.frequency_Hz) {
    fit_.add(t, output_.position_m, measured_position_m);
  }
}

const control::Demand& MotionRunner::step(std::int64_t now_ns, double dt_s,
                                          const control::Demand& from,
                                          const plant::SensorFrame& frame,
                                          double measured_position_m) {
  if (due(now_ns)) begin(now_ns, dt_s, from);
  switch (drive_) {
    case Drive::kGenerator:
      if (release_elapsed_s_ < release_.duration_s()) {
        release_elapsed_s_ += dt_s;
        output_ = release_.at(release_elapsed_s_);
        if (release_elapsed_s_ >= release_.duration_s()) generator_.reset(output_);
        break;
      }
      // Exactly at rest on the target (most of HOLD), the generator would stay there.
      if (output_.position_m != target_m_ || output_.velocity_m_s != 0.0 ||
          output_.acceleration_m_s2 != 0.0 || output_.jerk_m_s3 != 0.0) {
        output_ =
            generator_.step(target_m_, frame.supply_pressure_Pa, frame.return_pressure_Pa, dt_s)
                .demand;
      }
      if (resting(output_, target_m_)) {
        if (oscillate_at_rest_) begin_oscillation(now_ns);
        if (complete_at_rest_ && phase_ == MotionPhase::kRunning) complete();
        complete_at_rest_ = false;
      }
      break;
    case Drive::kSine:
      if (length_ns_ > 0 && now_ns - origin_ns_ >= length_ns_) {
        hold(control::Demand{spec_.centre_position_m, 0.0, 0.0, 0.0}, spec_.centre_position_m);
        complete();
      } else {
        output_ = sine_demand(segment_, to_s(now_ns - origin_ns_));
      }
      break;
    case Drive::kSweep:
      step_sweep(now_ns, measured_position_m);
      break;
    case Drive::kBrake:
      step_brake(dt_s);
      break;
  }
  return output_;
}

}  // namespace isa::motion
