#include "isa/client/motion.hpp"

#include <algorithm>
#include <cmath>

#include "client_impl.hpp"
#include "isa/client/text.hpp"

namespace isa::client {

namespace {

isa_v2_MotionCommand motion(isa_v2_MotionKind kind) {
  isa_v2_MotionCommand command{};
  command.kind = kind;
  return command;
}

// The end of a motion: the first answer that is not ACCEPTED (COMPLETED, ABORTED, REJECTED_*).
std::optional<MotionResult> end_of(const std::vector<MotionResult>& results) {
  const auto it = std::find_if(results.begin(), results.end(), [](const MotionResult& r) {
    return r.code != isa_v2_RESULT_ACCEPTED;
  });
  if (it == results.end()) return std::nullopt;
  return *it;
}

}  // namespace

isa_v2_MotionCommand move_to(double target_position_m, double max_velocity_m_s,
                             double max_acceleration_m_s2, double max_jerk_m_s3) {
  isa_v2_MotionCommand command = motion(isa_v2_MOTION_MOVE_TO);
  command.target_position_m = target_position_m;
  command.max_velocity_m_s = max_velocity_m_s;
  command.max_acceleration_m_s2 = max_acceleration_m_s2;
  command.max_jerk_m_s3 = max_jerk_m_s3;
  return command;
}

isa_v2_MotionCommand step_to(double target_position_m) {
  isa_v2_MotionCommand command = motion(isa_v2_MOTION_STEP);
  command.target_position_m = target_position_m;
  return command;
}

isa_v2_MotionCommand sine(double centre_position_m, double amplitude_m, double frequency_Hz,
                          double duration_s) {
  isa_v2_MotionCommand command = motion(isa_v2_MOTION_SINE);
  command.centre_position_m = centre_position_m;
  command.amplitude_m = amplitude_m;
  command.frequency_Hz = frequency_Hz;
  command.duration_s = duration_s;
  return command;
}

isa_v2_MotionCommand sweep(double centre_position_m, double amplitude_m, double start_frequency_Hz,
                           double stop_frequency_Hz, std::uint32_t frequency_count,
                           std::uint32_t settle_cycles, std::uint32_t measure_cycles) {
  isa_v2_MotionCommand command = motion(isa_v2_MOTION_SWEEP);
  command.centre_position_m = centre_position_m;
  command.amplitude_m = amplitude_m;
  command.start_frequency_Hz = start_frequency_Hz;
  command.stop_frequency_Hz = stop_frequency_Hz;
  command.frequency_count = frequency_count;
  command.settle_cycles = settle_cycles;
  command.measure_cycles = measure_cycles;
  return command;
}

isa_v2_MotionCommand stop() {
  return motion(isa_v2_MOTION_STOP);
}

namespace {

// The time to reach `v` from rest (a profile symmetric in acceleration and deceleration): with
// jerk j and acceleration a limits, a/j ramps and v/a in all when a is reached, else two ramps
// of sqrt(v/j); 0 where neither limit is given.
double ramp_time_s(double v, double a, double j) {
  if (a > 0.0 && j > 0.0) return v >= a * a / j ? v / a + a / j : 2.0 * std::sqrt(v / j);
  if (a > 0.0) return v / a;
  if (j > 0.0) return 2.0 * std::sqrt(v / j);
  return 0.0;
}

}  // namespace

double rest_to_rest_time_s(double distance_m, double v_max, double a_max, double j_max) {
  const double d = std::abs(distance_m);
  if (!(d > 0.0)) return 0.0;
  // Accelerating to v and back covers v * ramp(v) (the ramps are symmetric about v/2).
  const auto covered = [&](double v) { return v * ramp_time_s(v, a_max, j_max); };
  if (v_max > 0.0 && covered(v_max) <= d) return ramp_time_s(v_max, a_max, j_max) + d / v_max;
  if (!(a_max > 0.0) && !(j_max > 0.0)) return v_max > 0.0 ? d / v_max : 0.0;
  // The limit velocity is not reached: the peak v with covered(v) = d (increasing in v).
  double low = 0.0, high = v_max > 0.0 ? v_max : 1.0;
  while (covered(high) < d) high *= 2.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (low + high);
    (covered(mid) < d ? low : high) = mid;
  }
  return 2.0 * ramp_time_s(high, a_max, j_max);
}

double expected_duration_s(const isa_v2_MotionCommand& command,
                           std::optional<double> start_position_m) {
  if (command.kind == isa_v2_MOTION_MOVE_TO)
    return start_position_m
               ? rest_to_rest_time_s(command.target_position_m - *start_position_m,
                                     command.max_velocity_m_s, command.max_acceleration_m_s2,
                                     command.max_jerk_m_s3)
               : 0.0;
  if (command.kind == isa_v2_MOTION_SINE) return std::max(0.0, command.duration_s);
  if (command.kind != isa_v2_MOTION_SWEEP || command.frequency_count < 2 ||
      !(command.start_frequency_Hz > 0.0) || !(command.stop_frequency_Hz > 0.0))
    return 0.0;
  const double cycles = static_cast<double>(command.settle_cycles + command.measure_cycles);
  const double ratio = command.stop_frequency_Hz / command.start_frequency_Hz;
  double total_s = 0.0;
  for (std::uint32_t i = 0; i < command.frequency_count; ++i) {
    const double fraction = static_cast<double>(i) / (command.frequency_count - 1);
    total_s += cycles / (command.start_frequency_Hz * std::pow(ratio, fraction));
  }
  return total_s;
}

MotionResult to_result(const isa_v2_MotionResult& sample) {
  MotionResult result;
  result.code = sample.code;
  result.reason = text_of(sample.reason);
  for (std::uint32_t i = 0; i < sample.sweep._length; ++i) {
    const isa_v2_SweepPoint& p = sample.sweep._buffer[i];
    result.sweep.push_back({p.frequency_Hz, p.gain, p.phase_rad});
  }
  return result;
}

PendingMotion Client::start_motion(std::uint32_t actuator_id, const isa_v2_MotionCommand& command,
                                   std::chrono::nanoseconds timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  impl_->require_actuator(actuator_id, deadline);
  MotionChannel& channel = impl_->motion_channel;
  channel.connect(deadline);
  isa_v2_MotionCommand request = command;
  request.actuator_id = actuator_id;
  request.client_id = impl_->client_id;
  request.request_id = next_request_id();
  channel.send(request);
  const std::optional<MotionResult> first = channel.first_answer(request.request_id, deadline);
  if (!first) {
    channel.forget(request.request_id);
    throw no_answer("motion command", request.request_id, timeout);
  }

  PendingMotion pending;
  pending.actuator_id = actuator_id;
  pending.request_id = request.request_id;
  pending.kind = request.kind;
  pending.first = *first;
  if (!pending.accepted()) {  // a rejection is also the end
    pending.end = *first;
    channel.forget(request.request_id);
    return pending;
  }
  poll_motion(pending);
  return pending;
}

bool Client::poll_motion(PendingMotion& pending, std::chrono::nanoseconds wait) {
  if (pending.end) return true;
  MotionChannel& channel = impl_->motion_channel;
  channel.wait_until(pending.request_id, Clock::now() + wait,
                     [](const auto& results) { return end_of(results).has_value(); });
  pending.end = end_of(channel.results(pending.request_id));
  if (pending.end) channel.forget(pending.request_id);
  return pending.end.has_value();
}

MotionResult Client::wait_motion(PendingMotion& pending, std::chrono::nanoseconds timeout) {
  if (!poll_motion(pending, timeout)) throw no_answer("motion end", pending.request_id, timeout);
  return *pending.end;
}

MotionResult Client::run_motion(std::uint32_t actuator_id, const isa_v2_MotionCommand& command,
                                std::chrono::nanoseconds accept_timeout,
                                std::chrono::nanoseconds end_timeout) {
  PendingMotion pending = start_motion(actuator_id, command, accept_timeout);
  return wait_motion(pending, end_timeout);
}

}  // namespace isa::client
