// Step metrics of a sampled response (rise, settling, overshoot, the final oscillation) and
// the study's one instability criterion. Pure functions; not real-time.
#pragma once

#include <vector>

namespace isa::signal {

struct StepMetrics {
  double rise_time_s = 0.0;           // 10% -> 90% of the step, crossings interpolated
  double settling_time_s = 0.0;       // after the step time: last exit from the +/-2% band
  double overshoot_pct = 0.0;         // peak beyond the target, % of the step (>= 0)
  double final_peak_to_peak_m = 0.0;  // over the last `tail_s` of the record
  int final_reversals = 0;            // direction reversals (1 um hysteresis) over the same window
  // Detrended peak-to-peak (a least-squares line removed) over the last window and the one
  // before it: their ratio tells a sustained or growing oscillation from a decaying one.
  double final_detrended_peak_to_peak_m = 0.0;
  double previous_detrended_peak_to_peak_m = 0.0;
  bool settled = false;  // inside the band at the end of the record
};

// y sampled at t (ascending), a step of `amplitude_m` (either sign) from `start_m` at
// `step_time_s`. Rise: first crossings of 10% and 90%; settling: the last time |y - target|
// leaves 2% of |amplitude| (linear interpolation between samples), minus step_time_s (0 if
// y never leaves the band after the step). Unreached crossings give NaN.
StepMetrics step_metrics(const std::vector<double>& t, const std::vector<double>& y,
                         double step_time_s, double start_m, double amplitude_m,
                         double tail_s = 0.1);

// The study's one instability criterion: a growing or sustained oscillation, not merely a
// slow decay. After a 4 mm step (four poles at 100 Hz), in a 300 ms run, all three of:
//  1. over the last 100 ms the true piston position moves more than 5 um peak-to-peak (the
//     project's criterion, tests/control/sliding_mode_closed_loop_test.cpp);
//  2. it reverses direction at least twice there (each reversal a retreat of more than 1 um
//     from the running extreme): an oscillation, not a monotonic creep towards the target
//     (e.g. a raw step with a tiny eta); an oscillation must be faster than ~10 Hz to show,
//     which every limit cycle of this loop is (20-200 Hz);
//  3. its detrended peak-to-peak over the last 100 ms is more than half that of the 100 ms
//     before: not decaying (an oscillation that halves in 100 ms or faster, time constant
//     < 144 ms, is a decay).
// is_unstable() applies it to a StepMetrics.
inline constexpr double kSustainedOscillation_m = 5e-6;
inline constexpr double kReversalHysteresis_m = 1e-6;
inline constexpr int kMinReversals = 2;
inline constexpr double kStabilityRunDuration_s = 0.3;
inline constexpr double kStabilityWindow_s = 0.1;
inline constexpr double kDecayRatio = 0.5;
bool is_unstable(const StepMetrics& m);

// Direction reversals of x with hysteresis `hysteresis` (a reversal: x retreats by more
// than it from the extreme reached since the last one).
int count_reversals(const std::vector<double>& x, double hysteresis);

}  // namespace isa::signal
