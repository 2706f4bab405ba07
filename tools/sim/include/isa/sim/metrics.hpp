// The study's metrics: the signal library's (isa::signal: step metrics, the instability
// criterion, the frequency-response crossings), named here in isa::sim where the study uses
// them throughout, and the physical ceiling of a sine. Pure functions; not real-time.
#pragma once

#include "isa/signal/frequency_response.hpp"
#include "isa/signal/step_metrics.hpp"

namespace isa::sim {

using signal::bandwidth_hz;
using signal::count_reversals;
using signal::FrequencyPoint;
using signal::is_unstable;
using signal::kDecayRatio;
using signal::kMinReversals;
using signal::kReversalHysteresis_m;
using signal::kStabilityRunDuration_s;
using signal::kStabilityWindow_s;
using signal::kSustainedOscillation_m;
using signal::phase_at_hz;
using signal::phase_crossing_hz;
using signal::step_metrics;
using signal::StepMetrics;
using signal::unwrap_phase;

// Physical ceiling: the frequency at which a sine of `amplitude_m` on `mass_kg` needs
// `max_force_N`: m (2 pi f)^2 A = F_max.
double force_limited_frequency_hz(double max_force_N, double mass_kg, double amplitude_m);

}  // namespace isa::sim
