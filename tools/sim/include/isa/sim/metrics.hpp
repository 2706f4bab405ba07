// Metrics of sampled responses: step (rise, settling, overshoot), sine (gain and phase by a
// least-squares fit over whole cycles), and frequency-response crossings (-3 dB bandwidth,
// the -90 deg frequency). Pure functions; not real-time.
#pragma once

#include <optional>
#include <vector>

namespace isa::sim {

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

// Complex amplitude of x(t) at frequency f: x ~ c0 + c1 t + a cos(wt) + b sin(wt) fitted by
// least squares over [t_begin, t_end) (choose whole cycles); returns (amplitude, phase) with
// x ~ amplitude sin(wt + phase).
struct Sinusoid {
  double amplitude = 0.0;
  double phase_rad = 0.0;
};
Sinusoid fit_sinusoid(const std::vector<double>& t, const std::vector<double>& x,
                      double frequency_hz, double t_begin, double t_end);

struct FrequencyPoint {
  double frequency_hz = 0.0;
  double gain = 0.0;       // |Y/R|
  double phase_rad = 0.0;  // arg(Y/R), unwrapped along the sweep (starts in (-pi, pi])
  double gain_dB() const;
};

// Unwraps the phases of a sweep in place (ascending frequency).
void unwrap_phase(std::vector<FrequencyPoint>& points);

// First frequency at which the gain falls through -3 dB (interpolated linearly in dB over
// log frequency between the bracketing points); nullopt if it stays above in range.
std::optional<double> bandwidth_hz(const std::vector<FrequencyPoint>& points,
                                   double level_dB = -3.0);
// First frequency at which the unwrapped phase falls through `phase_rad` (linear in phase over
// log frequency); nullopt if it never does in range.
std::optional<double> phase_crossing_hz(const std::vector<FrequencyPoint>& points,
                                        double phase_rad);
// Phase at `frequency_hz`, interpolated over log frequency; nullopt outside the sweep.
std::optional<double> phase_at_hz(const std::vector<FrequencyPoint>& points, double frequency_hz);

// Physical ceiling: the frequency at which a sine of `amplitude_m` on `mass_kg` needs
// `max_force_N`: m (2 pi f)^2 A = F_max.
double force_limited_frequency_hz(double max_force_N, double mass_kg, double amplitude_m);

}  // namespace isa::sim
