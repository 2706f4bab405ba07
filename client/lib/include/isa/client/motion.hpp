// Motion commands (isa.idl MotionCommand), built from what each kind needs, in SI units. The
// client fills actuator_id, client_id and request_id when it sends one.
//
// A motion runs inside the service: it answers ACCEPTED when it takes the command, then
// exactly one of COMPLETED / ABORTED when the motion ends (or a single REJECTED_*).
// Client::start_motion() returns a PendingMotion after the first answer; wait_motion() or
// poll_motion() give the end.
#pragma once

#include <cstdint>
#include <optional>

#include "isa/client/results.hpp"
#include "isa/idl/types.hpp"

namespace isa::client {

// Through the trajectory generator; a limit of 0 means the service's configured one.
isa_v2_MotionCommand move_to(double target_position_m, double max_velocity_m_s = 0.0,
                             double max_acceleration_m_s2 = 0.0, double max_jerk_m_s3 = 0.0);
// A raw step of the demand (the demand source is bypassed).
isa_v2_MotionCommand step_to(double target_position_m);
// centre + amplitude sin(2 pi f t) for duration_s (0: until stop()).
isa_v2_MotionCommand sine(double centre_position_m, double amplitude_m, double frequency_Hz,
                          double duration_s);
// Stepped sine over frequency_count log-spaced frequencies: at each, settle_cycles periods
// discarded, then measure_cycles periods measured (the service takes 0..1000 and 1..1000).
inline constexpr std::uint32_t kDefaultSettleCycles = 3;
inline constexpr std::uint32_t kDefaultMeasureCycles = 5;
isa_v2_MotionCommand sweep(double centre_position_m, double amplitude_m, double start_frequency_Hz,
                           double stop_frequency_Hz, std::uint32_t frequency_count,
                           std::uint32_t settle_cycles = kDefaultSettleCycles,
                           std::uint32_t measure_cycles = kDefaultMeasureCycles);
// Ends the running motion and brings the piston to rest (stays ACTIVE).
isa_v2_MotionCommand stop();

// A motion command after the service's first answer.
struct PendingMotion {
  std::uint32_t actuator_id = 0;
  std::uint64_t request_id = 0;
  isa_v2_MotionKind kind = isa_v2_MOTION_MOVE_TO;
  MotionResult first;               // ACCEPTED, or the REJECTED_* that ends it at once
  std::optional<MotionResult> end;  // COMPLETED / ABORTED once it arrived (or the rejection)
  bool accepted() const { return first.code == isa_v2_RESULT_ACCEPTED; }
  bool finished() const { return end.has_value(); }
};

// How long a motion is expected to run, from its own fields [s]: a sine's duration, a sweep's
// settle + measure periods summed over its log-spaced frequencies; a move from
// `start_position_m` (when known) the time-optimal rest-to-rest time under the limits it gives
// (a limit of 0, the service's configured one, is not known here and taken as not binding, so
// a move with configured limits counts as 0 s); 0 for the rest.
double expected_duration_s(const isa_v2_MotionCommand& command,
                           std::optional<double> start_position_m = std::nullopt);
// The time-optimal rest-to-rest time [s] over `distance_m` with symmetric velocity,
// acceleration and jerk limits (0: unlimited).
double rest_to_rest_time_s(double distance_m, double max_velocity_m_s, double max_acceleration_m_s2,
                           double max_jerk_m_s3);

}  // namespace isa::client
