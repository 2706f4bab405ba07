#include "linear_loop.hpp"

#include <cmath>

#include "isa/control/state_estimator.hpp"
#include "isa/plant/simulated_plant.hpp"

namespace isa::control::testing {

ShapedLoopTrace run_shaped_loop(const ShapedLoopConfig& config) {
  plant::SimulatedPlant plant(config.plant, config.start_position_m);
  plant.set_external_force(config.external_force_N);
  const NominalModel model(config.nominal);
  StateEstimator estimator(model, StateEstimator::Params{});
  SlidingModeController smc(model, config.smc);
  LinearController linear(model, config.linear);
  DemandShaper shaper(model, config.shaper, config.source);
  shaper.reset(config.start_position_m);
  ControllerSelector selector(model, smc, linear, config.controller, config.selector);
  const double dt = plant.control_period_s();
  const auto periods = static_cast<long>(std::lround(config.duration_s / dt));
  ShapedLoopTrace trace;
  for (long i = 0; i < periods; ++i) {
    const double t = static_cast<double>(i) * dt;
    if (config.on_period) config.on_period(t, shaper, selector);
    const plant::SensorFrame& frame = plant.sensor_frame();
    const StateEstimate estimate = estimator.step(frame, dt);
    const double setpoint = config.setpoint ? config.setpoint(t) : config.start_position_m;
    const Demand demand = shaper.step(setpoint, frame, dt);
    const ControllerSelector::Output& out = selector.step(frame, estimate, demand, dt);
    plant.apply_valve_command(out.spool_demand_m);
    plant.advance();
    trace.loop.time_s.push_back(t + dt);
    trace.loop.position_m.push_back(plant.state()[plant::kPistonPosition]);
    trace.loop.demand_m.push_back(demand.position_m);
    trace.loop.spool_demand_m.push_back(out.spool_demand_m);
    trace.demand.push_back(demand);
    trace.transfer_offset_m.push_back(out.transfer_offset_m);
    trace.linear.push_back(selector.linear_output());
  }
  return trace;
}

}  // namespace isa::control::testing
