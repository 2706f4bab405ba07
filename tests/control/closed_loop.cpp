#include "closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "isa/plant/simulated_plant.hpp"

namespace isa::control::testing {

LoopTrace run_smc_loop(const LoopConfig& config) {
  plant::SimulatedPlant plant(config.plant, config.start_position_m);
  const NominalModel model(config.nominal);
  StateEstimator estimator(model, StateEstimator::Params{});
  SlidingModeController smc(model, config.tuning);
  const double dt = plant.control_period_s();
  const auto periods = static_cast<long>(std::lround(config.duration_s / dt));
  LoopTrace trace;
  for (long i = 0; i < periods; ++i) {
    const double t = i * dt;
    const Demand demand = config.demand(t);
    const StateEstimate estimate = estimator.step(plant.sensor_frame(), dt);
    const SmcOutput out = smc.step(plant.sensor_frame(), estimate, demand, dt);
    plant.apply_valve_command(out.spool_demand_m);
    plant.advance();
    trace.time_s.push_back(t + dt);
    trace.position_m.push_back(plant.state()[plant::kPistonPosition]);
    trace.demand_m.push_back(demand.position_m);
    trace.spool_demand_m.push_back(out.spool_demand_m);
    trace.smc.push_back(out);
    if (config.on_period) config.on_period(t + dt, smc);
  }
  return trace;
}

StepMetrics step_metrics(const LoopTrace& trace, double start_m, double amplitude_m) {
  return sim::step_metrics(trace.time_s, trace.position_m, 0.0, start_m, amplitude_m);
}

}  // namespace isa::control::testing
