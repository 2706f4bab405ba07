// Test harness: the full control path of one actuator in closed loop on the simulated plant
// (Table 4 sensors): estimator -> demand shaper -> controller selector (linear or SMC) ->
// valve. The controllers see only the sensor frame and their nominal model.
#pragma once

#include <functional>
#include <vector>

#include "closed_loop.hpp"
#include "isa/control/controller_selector.hpp"
#include "isa/control/demand_shaper.hpp"
#include "isa/control/linear_controller.hpp"
#include "isa/control/sliding_mode_controller.hpp"
#include "isa/plant/parameters.hpp"

namespace isa::control::testing {

struct ShapedLoopConfig {
  plant::PlantParams plant = plant::default_plant_params();
  plant::PlantParams nominal = plant::default_plant_params();
  LinearTuning linear;
  SmcTuning smc;
  DemandShaper::Params shaper;
  ControllerSelector::Params selector;
  DemandSource source = DemandSource::kRaw;
  ControllerKind controller = ControllerKind::kLinear;
  double start_position_m = 0.048;
  double duration_s = 0.3;
  double external_force_N = 0.0;  // on the load, positive opposes extension
  // The raw setpoint at time t (defaults to holding the start position).
  std::function<double(double)> setpoint;
  // Called before each period with its start time (e.g. to switch source or controller).
  std::function<void(double, DemandShaper&, ControllerSelector&)> on_period;
};

struct ShapedLoopTrace {
  LoopTrace loop;  // time, true position, demand position, spool demand (for step_metrics)
  std::vector<Demand> demand;
  std::vector<double> transfer_offset_m;
  std::vector<LinearOutput> linear;  // stale while the SMC is active
};

ShapedLoopTrace run_shaped_loop(const ShapedLoopConfig& config);

}  // namespace isa::control::testing
