// The step metrics of a move or step, from the telemetry isactl watched while it ran
// (isa::sim::step_metrics: 10-90 % rise, 2 % settling, overshoot).
//
// Where the step starts: at the last sample before the demand leaves its starting value by
// more than 1 um (the service starts a motion at a time of its own; the demand shows when).
// The step runs from the piston position there to the target.
#pragma once

#include <optional>
#include <vector>

#include "isa/sim/metrics.hpp"

namespace isactl {

struct TracePoint {
  double time_s = 0.0;      // service time base
  double position_m = 0.0;  // measured piston position
  double demand_m = 0.0;    // demand after shaping
};

struct StepResponse {
  double start_m = 0.0;
  double target_m = 0.0;
  double step_time_s = 0.0;    // on the trace's time base
  double final_error_m = 0.0;  // last position - target
  isa::sim::StepMetrics metrics;
};

inline constexpr double kDemandDeparture_m = 1e-6;

// nullopt when the trace is empty or the demand never moved (already at the target).
std::optional<StepResponse> analyse_step(const std::vector<TracePoint>& trace, double target_m);

}  // namespace isactl
