// Sustained oscillation (a limit cycle of the closed loop, e.g. SMC chattering with a lambda
// beyond what the valve and its delay allow): judged on the tracking error and the spool
// command together, every control cycle, while the loop is closed. RT-safe.
//
// A limit cycle drives the spool from one end of its range to the other, again and again,
// and shows in the position. A motion the loop can follow (a SINE, a SWEEP up to 80 Hz at the
// default tuning) moves the spool smoothly (the feed-forward of the demand plus a small
// correction); a large step saturates it, but on one side. So the check needs, over a window
// (exponential averages, time constant kWindow_s):
//  - the spool command at an end (|command| >= kSpoolEndFraction of the range) in at least
//    kMinSaturatedFraction of the cycles,
//  - the command hitting an end (entering it from inside the range) at least kMinHitRate_Hz
//    times a second (the chatter at lambda 2 pi 150 hits one end only, ~90 times a second),
//  - the tracking error's peak at least kMinErrorPeak_m (the oscillation reaches the piston;
//    with lambda 2 pi 150 the error swings about an offset, so its sign is no signal),
// all held for kHoldTime_s. Measured on the shipped plant (tests/supervision SupervisedLoop):
// lambda 2 pi 150 rad/s holding still chatters with the spool at its ends 35-40% of the time,
// hitting them ~80-115 times a second, error peak ~0.7 mm: tripped after 136 ms. A 60 s hold,
// steps of 10-50 mm, a 0.5 mm 5-80 Hz sweep and a 2 mm 5 Hz sine at the default tuning: at
// most 32 hits a second while saturated >= 20% (in a step), so kMinHitRate_Hz = 60 leaves a
// factor ~1.9 either way of the tuning.
#pragma once

#include "isa/supervision/persistence_timer.hpp"

namespace isa::supervision {

class OscillationCheck {
 public:
  static constexpr double kWindow_s = 0.05;
  static constexpr double kSpoolEndFraction = 0.95;
  static constexpr double kMinSaturatedFraction = 0.2;
  static constexpr double kMinHitRate_Hz = 60.0;
  static constexpr double kMinErrorPeak_m = 50e-6;
  static constexpr double kHoldTime_s = 0.1;

  explicit OscillationCheck(double spool_range_m) : spool_range_m_(spool_range_m) {}

  // One cycle: the tracking error (demand - estimate), the spool command, whether the loop is
  // closed (open: everything restarts). True while a sustained oscillation is present.
  bool step(double tracking_error_m, double spool_command_m, bool loop_closed, double dt_s);
  void reset();

  // For the reason: the window's saturated fraction, end hit rate and error peak.
  double saturated_fraction() const { return saturated_fraction_; }
  double hit_rate_Hz() const { return hit_rate_Hz_; }
  double error_peak_m() const { return error_peak_m_; }
  double held_s() const { return held_.held_s(); }

 private:
  double spool_range_m_;
  double saturated_fraction_ = 0.0;
  double hit_rate_Hz_ = 0.0;
  double error_peak_m_ = 0.0;
  bool was_at_end_ = false;
  PersistenceTimer held_;
};

}  // namespace isa::supervision
