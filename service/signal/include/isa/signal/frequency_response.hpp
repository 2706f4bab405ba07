// A measured frequency response (one point per frequency of a stepped sine) and its
// crossings: the -3 dB bandwidth, the frequency of a given phase, the phase at a frequency.
// Pure functions; not real-time.
#pragma once

#include <optional>
#include <vector>

namespace isa::signal {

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

}  // namespace isa::signal
