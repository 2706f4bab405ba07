// Runs one motion command at a time, exact in time on the loop's clock, and produces the
// demand while it does (and afterwards, holding where it ended, until someone else takes
// over).
//
//  MOVE_TO  the constrained trajectory generator (Table 6 limits from the live pressures, the
//           series filter) with the command's own limits as caps (0: configured); completed
//           once the filtered demand is at rest on the target.
//  STEP     the target at once, derivatives zero (no shaping); completed at once.
//  SINE     reaches the centre through the generator first if the demand is not at rest
//           there (the sine then starts when it is, else exactly at start_time_ns); the
//           amplitude is faded in (and, with a duration, out) over whole periods, at least
//           fade_min_s (sine_profile.hpp), so position, velocity, acceleration and jerk are
//           continuous; the derivatives are analytic. Duration 0: until stopped.
//  SWEEP    a stepped sine at frequency_count log-spaced frequencies: faded in at the first,
//           then at each frequency settle_cycles periods discarded and measure_cycles periods
//           fitted (isa/signal/frequency_response_fit.hpp) against the measured position
//           the caller passes (the DemandPipeline's caller passes the state estimate: 10 kHz,
//           where the encoder is held at 1 kHz); every frequency lasts whole periods, so
//           each change happens at a zero crossing of the sine and the position demand is
//           continuous (the velocity steps with the frequency); faded out at the last.
//           Phases are unwrapped along the sweep (each within pi of the previous one).
//  STOP     brakes from the current demand to rest (BrakeProfile, stopping.hpp: the
//           command's max_acceleration_m_s2 as deceleration, 0: configured; the generator's
//           jerk limit), without reversing; a brake that would run past a soft limit is made
//           just hard enough not to; completed at rest, then held by the generator.
// A motion waits (WAITING) until its start time (the first cycle at or after it: times are
// resolved to the loop period, except a sine's phase, which is computed at the exact time;
// a start time already past when the command arrives means now);
// then RUNNING, then COMPLETED or ABORTED. A new motion or abort() ends the current one
// (ABORTED, with a static reason text), and a moving demand is braked to rest (the
// configured stop deceleration) until the next one starts. Every phase change is queued as a
// MotionEvent for the caller to publish.
// Untagged drives for the demand pipeline: hold() and stop().
// RT-safety: everything but the constructor is RT-safe (fixed storage, no allocation, no
// locks, no exceptions, no logging).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "isa/control/demand.hpp"
#include "isa/control/nominal_model.hpp"
#include "isa/control/trajectory_generator.hpp"
#include "isa/motion/motion_spec.hpp"
#include "isa/motion/sine_profile.hpp"
#include "isa/motion/stopping.hpp"
#include "isa/plant/sensor_frame.hpp"
#include "isa/signal/frequency_response_fit.hpp"

namespace isa::motion {

enum class MotionPhase : std::uint8_t {
  kIdle = 0,     // no motion yet
  kWaiting = 1,  // accepted, before its start time
  kRunning = 2,
  kCompleted = 3,  // a SWEEP's points are in sweep_points()
  kAborted = 4,    // reason() says why
};

struct SweepPoint {
  double frequency_Hz = 0.0;
  double gain = 0.0;       // |Y / Y_d|
  double phase_rad = 0.0;  // arg(Y / Y_d), negative when lagging
};

// A phase change of the motion with `tag` (the caller's id, e.g. its request id).
struct MotionEvent {
  std::uint64_t tag = 0;
  MotionPhase phase = MotionPhase::kIdle;
  const char* reason = "";  // static text; "" unless aborted
};

class MotionRunner {
 public:
  struct Params {
    control::ConstrainedTrajectoryGenerator::Params trajectory;
    SoftLimits soft_limits;               // stop targets are kept inside
    double fade_min_s = 0.1;              // sine fade-in / fade-out, whole periods at least this
    double stop_deceleration_m_s2 = 2.0;  // abort, and STOP without its own
    // At rest (a move finished, a stop complete, a sine may start at the centre).
    double rest_position_m = 1e-6;
    double rest_velocity_m_s = 1e-5;
    double rest_acceleration_m_s2 = 1e-3;
  };

  // `model` must outlive the runner. Throws config::ConfigError on bad trajectory params.
  MotionRunner(const control::NominalModel& model, const Params& params);

  // A validated motion (validate()): WAITING until spec.start_time_ns (0: the next step).
  void start(const MotionSpec& spec, std::uint64_t tag);
  // Ends the waiting or running motion (ABORTED, `reason` must be a static string) and brakes.
  void abort(const char* reason);
  // Untagged: generator from `from` to `position_m` (configured limits).
  void hold(const control::Demand& from, double position_m);
  // Untagged: brake from `from` to rest at `deceleration_m_s2` (harder if that would run past
  // a soft limit, as much as needed up to the generator's acceleration cap).
  void stop(const control::Demand& from, double deceleration_m_s2);

  // Whether a waiting motion starts at `now_ns`.
  bool due(std::int64_t now_ns) const;
  // One cycle at `now_ns`. `from` is the demand the controller saw last (a motion due now
  // starts from it); `frame` gives the pressures; `measured_position_m` feeds a sweep.
  const control::Demand& step(std::int64_t now_ns, double dt_s, const control::Demand& from,
                              const plant::SensorFrame& frame, double measured_position_m);

  const control::Demand& output() const { return output_; }
  // The demand has come to rest on its hold target (a stop or hold settled).
  bool at_rest() const;
  MotionPhase phase() const { return phase_; }
  std::uint64_t tag() const { return tag_; }
  const char* reason() const { return reason_; }
  // A SINE or SWEEP is running: the demand oscillates by design.
  bool demand_oscillates() const {
    return phase_ == MotionPhase::kRunning && (drive_ == Drive::kSine || drive_ == Drive::kSweep);
  }
  // Waiting or running: the motion owns the demand (or will).
  bool busy() const { return phase_ == MotionPhase::kWaiting || phase_ == MotionPhase::kRunning; }
  // The last sweep's points (complete once it COMPLETED).
  std::span<const SweepPoint> sweep_points() const { return {points_.data(), point_count_}; }
  // The oldest queued phase change, if any.
  bool pop_event(MotionEvent& event);
  std::uint64_t dropped_events() const { return dropped_events_; }

 private:
  enum class Drive : std::uint8_t { kGenerator, kSine, kSweep, kBrake };

  void begin(std::int64_t now_ns, double dt_s, const control::Demand& from);
  void begin_oscillation(std::int64_t origin_ns);
  void set_phase(MotionPhase phase, const char* reason = "");
  void complete();
  void drive_generator(const control::Demand& from, double target_m,
                       const control::ConstrainedTrajectoryGenerator::LimitCaps& caps);
  bool resting(const control::Demand& d, double target_m) const;
  void step_sweep(std::int64_t now_ns, double measured_position_m);
  void step_brake(double dt_s);
  void enter_sweep_stage(int stage, std::int64_t start_ns);
  void finish_sweep_stage();

  Params params_;
  control::ConstrainedTrajectoryGenerator generator_;
  control::Demand output_;

  // The motion (tagged).
  MotionSpec spec_;
  std::uint64_t tag_ = 0;
  MotionPhase phase_ = MotionPhase::kIdle;
  const char* reason_ = "";

  // What produces the demand now.
  Drive drive_ = Drive::kGenerator;
  double target_m_ = 0.0;           // generator drive
  bool complete_at_rest_ = false;   // a MOVE_TO / STOP completes at rest (generator, brake)
  bool oscillate_at_rest_ = false;  // a SINE / SWEEP approaching its centre
  std::int64_t origin_ns_ = 0;      // the sine segment's t = 0
  std::int64_t length_ns_ = 0;      // the segment's length (0: endless)
  SineSegment segment_;
  BrakeProfile brake_;
  AccelerationRelease release_;  // before the generator takes over from a large acceleration
  double release_elapsed_s_ = 0.0;
  double brake_deceleration_m_s2_ = 0.0;
  double brake_elapsed_s_ = 0.0;

  // Sweep: stage -1 fades in, 0..count-1 are the frequencies, count fades out.
  int stage_ = 0;
  signal::FrequencyResponseFit fit_;
  std::array<SweepPoint, kMaxSweepPoints> points_{};
  std::size_t point_count_ = 0;

  static constexpr std::size_t kEventCapacity = 8;
  std::array<MotionEvent, kEventCapacity> events_{};
  std::size_t event_head_ = 0;
  std::size_t event_count_ = 0;
  std::uint64_t dropped_events_ = 0;
};

}  // namespace isa::motion
