// A motion command in SI units (the IDL's MotionCommand without the addressing fields), the
// bounds it is checked against, and the check.
//
// validate() is not RT-safe (it formats text); it runs on the non-RT side before a command is
// handed to the RT thread, so the MotionRunner only ever sees valid specs.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace isa::motion {

// Stable numbers: the IDL's MotionKind.
enum class MotionKind : int {
  kMoveTo = 0,  // to target_position_m through the constrained trajectory generator
  kStep = 1,    // raw step to target_position_m, the demand shaper bypassed
  kSine = 2,    // centre + amplitude sin(2 pi f t), faded in (and out), duration_s long
  kSweep = 3,   // stepped sine over log-spaced frequencies, measured gain and phase
  kStop = 4,    // end the running motion, decelerate to rest
};
inline constexpr int kMotionKindCount = 5;
inline constexpr std::uint32_t kMaxSweepPoints = 256;  // the IDL's MAX_SWEEP_POINTS

struct MotionSpec {
  MotionKind kind = MotionKind::kStop;
  std::int64_t start_time_ns = 0;  // on the loop's clock; 0: now
  double target_position_m = 0.0;  // MOVE_TO, STEP
  // MOVE_TO: the generator's limits; STOP: max_acceleration_m_s2 is the deceleration.
  // 0: the configured one.
  double max_velocity_m_s = 0.0;
  double max_acceleration_m_s2 = 0.0;
  double max_jerk_m_s3 = 0.0;
  double centre_position_m = 0.0;     // SINE, SWEEP
  double amplitude_m = 0.0;           // SINE, SWEEP
  double frequency_Hz = 0.0;          // SINE
  double duration_s = 0.0;            // SINE, fades included; 0: until stopped
  double start_frequency_Hz = 0.0;    // SWEEP
  double stop_frequency_Hz = 0.0;     // SWEEP
  std::uint32_t frequency_count = 0;  // SWEEP: 2..kMaxSweepPoints
  std::uint32_t settle_cycles = 0;    // SWEEP: periods discarded at each frequency
  std::uint32_t measure_cycles = 0;   // SWEEP: periods measured at each frequency
};

// What a spec must stay within. Defaults: the sample configuration's soft limits and the
// trajectory generator's default caps.
struct MotionBounds {
  double min_position_m = 0.005;  // soft stroke limits
  double max_position_m = 0.095;
  double max_velocity_m_s = 0.45;  // generator caps: MOVE_TO limits, a sine's peak velocity
  double max_acceleration_m_s2 = 200.0;
  double max_jerk_m_s3 = 2000.0;
  double max_frequency_Hz = 200.0;  // frequencies in (0, max]: >= 50 loop cycles per period
  double max_duration_s = 3600.0;   // a SINE's duration, a SWEEP's total length
  std::uint32_t max_cycles = 1000;  // settle and measure cycles per frequency
};

// The longest reason validate() returns, so it fits the IDL's string<128>.
inline constexpr std::size_t kMaxReasonLength = 127;

// Nothing if `spec` is valid; else why not, naming the field, its value and the allowed
// range, e.g. "amplitude_m = 0.06 is outside (0, 0.045]". NaN and Inf fail every range. A
// sine or sweep must keep centre +/- amplitude inside the soft limits and its peak velocity
// 2 pi f amplitude within the velocity cap (its peak acceleration is not limited: a sweep is
// meant to find where the actuator runs out of force). Not RT-safe.
std::optional<std::string> validate(const MotionSpec& spec, const MotionBounds& bounds);

// The sweep's frequency k of `count`, log-spaced from start to stop (both included).
double sweep_frequency_Hz(const MotionSpec& spec, std::uint32_t k);

}  // namespace isa::motion
