// Test harness: the SMC with the state estimator in closed loop on the simulated plant, the
// controller seeing only the sensor frame (and its nominal model).
#pragma once

#include <functional>
#include <vector>

#include "isa/control/demand.hpp"
#include "isa/control/linear_demand_filter.hpp"
#include "isa/control/sliding_mode_controller.hpp"
#include "isa/control/state_estimator.hpp"
#include "isa/plant/parameters.hpp"
#include "isa/sim/metrics.hpp"

namespace isa::control::testing {

// y_d through four poles at `pole_hz`, with analytic derivatives.
inline Demand four_pole_step(double t, double start_m, double amplitude_m, double pole_hz) {
  return four_pole_step_response(t, start_m, amplitude_m, pole_hz);
}

struct LoopTrace {
  std::vector<double> time_s;
  std::vector<double> position_m;  // true piston position
  std::vector<double> demand_m;
  std::vector<double> spool_demand_m;
  std::vector<SmcOutput> smc;
};

struct LoopConfig {
  plant::PlantParams plant = plant::default_plant_params();
  plant::PlantParams nominal = plant::default_plant_params();
  SmcTuning tuning;
  double start_position_m = 0.048;
  double duration_s = 0.3;
  std::function<Demand(double)> demand;
  // Called after each period with the time (e.g. to retune mid-run).
  std::function<void(double, SlidingModeController&)> on_period;
};

LoopTrace run_smc_loop(const LoopConfig& config);

// The study's step metrics and instability criterion (tools/sim), on a loop trace whose
// step starts at t = 0.
using sim::StepMetrics;
StepMetrics step_metrics(const LoopTrace& trace, double start_m, double amplitude_m);

}  // namespace isa::control::testing
