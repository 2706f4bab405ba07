// The checks of one sensor channel, every control cycle: a reading that is not finite, one
// outside what the sensor can report (implausible) for a time, and one stuck (bit-identical)
// for a time while the valve's activity says it should have changed. RT-safe.
//
// Why a stuck reading needs the valve's activity: a sensor without noise reads bit-identical
// values whenever its quantity is steady (the shipped plant/config/isa-plant.yaml has
// noise_enabled: false, and even with the Table 4 noise on the encoder has none: a well held
// piston reads the same count for ever). A reading is therefore judged stuck only if, over
// the time it has not changed, the spool command did what must change it, and the stuck time
// counts from the moment it had (a sensor needs time to respond: a reading steady for a
// while before a step of the command is not stuck when the step comes):
//  - StuckRule::kValveMoved (spool, chamber pressures): the command moved over a span of at
//    least the excitation. A spool follows its command within milliseconds; moving the spool
//    of a pressurised actuator changes the flows, hence the chamber pressures.
//  - The load cell has no stuck check (StuckRule::kNever): it reads the net force on the
//    load, m a, which stays constant whenever the load does not accelerate, whatever the valve
//    does (presliding friction holding the piston against a swinging spool, a move at constant
//    velocity); noise-free, its reading is then bit-identical for as long as that lasts
//    (seen: 56 ms over a 600 um spool swing at the start of a raw 2 mm step).
//  - StuckRule::kValveHeldOpen (position): the command stayed open by at least the excitation
//    on one side. An open valve moves a piston that is not against a stop (where the encoder
//    reads its range end and is flagged saturated); a loop holding still keeps its spool
//    inside the lands' overlap, far below the excitation.
// Neither counts while the supply pressure is down (then nothing moves). A saturated reading
// (at its range end, e.g. the supply at 200 bar full scale) is legitimately constant: it
// restarts the stuck time and is never implausible. With noise-free sensors and a still
// valve the check therefore waits, it does not trip; with the Table 4 noise the analogue
// channels change nearly every sample.
//
// Margin, measured on the shipped plant (tests/supervision SupervisedLoop: 60 s holding still
// at 50 mm, then six steps of 10..50 mm, SMC; stuck time 50 ms unless said): without noise the
// load cell trips falsely with an excitation of 3% of the spool range (18 um span, while the
// spool stays inside the lands' leakage region) and not with 4%; the default is 10%. With the
// Table 4 noise nothing trips even at 0.5% or with a 2 ms stuck time.
#pragma once

#include <cstdint>

#include "isa/supervision/persistence_timer.hpp"

namespace isa::supervision {

enum class ChannelProblem : int {
  kNone = 0,
  kNonFinite = 1,    // NaN or infinite: at once
  kImplausible = 2,  // outside the plausible range for the implausible time
  kStuck = 3,        // bit-identical for the stuck time while the valve said it must change
};

enum class StuckRule : int {
  kNever = 0,          // a constant quantity (supply, return pressure): not judged
  kValveMoved = 1,     // see above
  kValveHeldOpen = 2,  // see above
};

struct ChannelSettings {
  double plausible_min = 0.0;  // what the sensor can report, in the channel's unit
  double plausible_max = 0.0;
  double implausible_time_s = 0.0;  // 0: at once
  double stuck_time_s = 0.0;        // 0: no stuck check
  double stuck_excitation_m = 0.0;  // spool command span (or opening) that must change it
  StuckRule stuck_rule = StuckRule::kNever;
};

class ChannelCheck {
 public:
  explicit ChannelCheck(const ChannelSettings& settings) : settings_(settings) {}

  // One cycle: the reading, whether the sensor flags it saturated, this cycle's spool command
  // (non-finite: ignored) and whether the supply pressure is up.
  ChannelProblem step(double reading, bool saturated, double spool_command_m, bool supply_up,
                      double dt_s);
  void reset();

  // For the reason of a fault: the last reading, how long it has been implausible or
  // unchanged, and the command's span over the unchanged time.
  double reading() const { return reading_; }
  double implausible_s() const { return implausible_.held_s(); }
  double unchanged_s() const { return unchanged_.held_s(); }
  double command_span_m() const { return command_max_m_ - command_min_m_; }
  const ChannelSettings& settings() const { return settings_; }

 private:
  bool excited() const;
  void restart_unchanged(double spool_command_m);

  ChannelSettings settings_;
  PersistenceTimer implausible_;
  PersistenceTimer unchanged_;
  double reading_ = 0.0;
  std::uint64_t reading_bits_ = 0;
  bool have_reading_ = false;
  // Spool command range since the reading last changed (while the supply was up).
  double command_min_m_ = 0.0;
  double command_max_m_ = 0.0;
};

}  // namespace isa::supervision
