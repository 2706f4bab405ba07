// Test harness: the service's closed loop (isa/loop/closed_loop.hpp) on the simulated plant,
// in simulated time, driven as isa-sim drives it (isa/sim/streamed_loop.hpp): the controllers
// see only the sensor frame and their nominal model. The demand is either planned (a
// function with its derivatives, sent as feed-forward setpoints: exact at every period) or
// a raw setpoint through the tuning's demand source.
#pragma once

#include <functional>
#include <vector>

#include "isa/control/demand.hpp"
#include "isa/control/linear_demand_filter.hpp"
#include "isa/loop/closed_loop.hpp"
#include "isa/plant/parameters.hpp"
#include "isa/sim/metrics.hpp"

namespace isa::control::testing {

// y_d through four poles at `pole_hz`, with analytic derivatives.
inline Demand four_pole_step(double t, double start_m, double amplitude_m, double pole_hz) {
  return four_pole_step_response(t, start_m, amplitude_m, pole_hz);
}

struct LoopTrace {
  std::vector<double> time_s;      // the end of each period
  std::vector<double> position_m;  // true piston position then
  std::vector<double> demand_m;
  std::vector<double> spool_demand_m;
  std::vector<double> transfer_offset_m;
};

struct LoopConfig {
  plant::PlantParams plant = plant::default_plant_params();
  plant::PlantParams nominal = plant::default_plant_params();
  // Controller, demand source, SMC and linear tuning (the linear design is made from it).
  loop::ActiveTuning tuning = raw_smc();
  ControllerSelector::Params selector;
  DemandShaper::Params shaper;
  double start_position_m = 0.048;
  double duration_s = 0.3;
  double external_force_N = 0.0;  // on the load, positive opposes extension
  // The planned demand at time t, or (when not set) the raw setpoint at t (defaults to
  // holding the start position).
  std::function<Demand(double)> demand;
  std::function<double(double)> setpoint;
  // Called before each period with its start time (e.g. to send a TuningCommand).
  std::function<void(double, loop::ClosedLoop&)> on_period;

  static loop::ActiveTuning raw_smc() {
    loop::ActiveTuning tuning;
    tuning.demand_source = DemandSource::kRaw;
    return tuning;
  }
};

LoopTrace run_loop(const LoopConfig& config);

// `tuning` as the command the non-RT side would send (the linear design made for it).
loop::TuningCommand tuning_command(const LoopConfig& config, const loop::ActiveTuning& tuning);

// The largest period-to-period change of the spool demand for times in [from_s, to_s].
double largest_spool_step(const LoopTrace& trace, double from_s, double to_s);

// The study's step metrics and instability criterion (tools/sim), on a loop trace whose
// step starts at t = 0.
using sim::StepMetrics;
StepMetrics step_metrics(const LoopTrace& trace, double start_m, double amplitude_m);

}  // namespace isa::control::testing
