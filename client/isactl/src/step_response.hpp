// The step metrics of a move or step, from the telemetry isactl watched while it ran
// (isa::signal::step_metrics: 10-90 % rise, 2 % settling, overshoot).
//
// Where the step starts: at the last sample before the demand leaves its starting value by
// more than 1 um (the service starts a motion at a time of its own; the demand shows when).
// The step runs from the piston position there to the target.
//
// When the metrics cannot be computed, the analysis says why (no telemetry, the step's start
// not seen, too much of the step missing: telemetry is best-effort and a loaded host drops
// samples, counted from the gaps in the sequence numbers).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "isa/signal/step_metrics.hpp"

namespace isactl {

struct TracePoint {
  double time_s = 0.0;      // service time base
  double position_m = 0.0;  // measured piston position
  double demand_m = 0.0;    // demand after shaping
  std::uint64_t sequence_number = 0;
};

struct StepResponse {
  double start_m = 0.0;
  double target_m = 0.0;
  double step_time_s = 0.0;       // on the trace's time base
  double final_error_m = 0.0;     // last position - target
  double missing_fraction = 0.0;  // samples lost from the step's start to the end [0, 1]
  isa::signal::StepMetrics metrics;
};

struct StepAnalysis {
  std::optional<StepResponse> response;
  std::string why_not;  // when there is no response: why, for people
};

inline constexpr double kDemandDeparture_m = 1e-6;
// Beyond this share of the step's samples lost, the metrics would describe the gaps.
inline constexpr double kMaxMissingFraction = 0.2;

StepAnalysis analyse_step(const std::vector<TracePoint>& trace, double target_m);

}  // namespace isactl
