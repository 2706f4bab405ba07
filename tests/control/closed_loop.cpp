#include "closed_loop.hpp"

#include <algorithm>
#include <cmath>

#include "isa/plant/simulated_plant.hpp"
#include "isa/sim/streamed_loop.hpp"

namespace isa::control::testing {
namespace {

loop::ClosedLoopParams loop_params(const LoopConfig& config) {
  loop::ClosedLoopParams params;
  params.period_s = config.plant.integration.control_period_s;
  params.nominal = config.nominal;
  params.device = config.plant;
  params.selector = config.selector;
  params.pipeline.shaper = config.shaper;
  params.pipeline.motion.soft_limits = {0.0, config.plant.geometry.stroke_m};
  params.tuning = config.tuning;
  params.act_on_faults = false;  // the controllers' behaviour, not the service's protection
  return params;
}

motion::TimedSetpoint setpoint_at(const LoopConfig& config, std::int64_t time_ns) {
  const double t = static_cast<double>(time_ns) * 1e-9;
  if (config.demand) return motion::planned_setpoint(time_ns, config.demand(t));
  motion::TimedSetpoint setpoint;
  setpoint.time_ns = time_ns;
  setpoint.position_m = config.setpoint ? config.setpoint(t) : config.start_position_m;
  setpoint.use_generator = true;  // through the tuning's demand source
  return setpoint;
}

}  // namespace

loop::TuningCommand tuning_command(const LoopConfig& config, const loop::ActiveTuning& tuning) {
  loop::TuningCommand command{tuning};
  command.tuning.linear_design =
      design_linear_controller(NominalModel(config.nominal), tuning.linear);
  return command;
}

LoopTrace run_loop(const LoopConfig& config) {
  plant::SimulatedPlant plant(config.plant, config.start_position_m);
  plant.set_external_force(config.external_force_N);
  loop::ClosedLoop loop(plant, loop_params(config));
  sim::StreamedLoop streamed(plant, loop,
                             [&](std::int64_t t_ns) { return setpoint_at(config, t_ns); });
  const double dt = plant.control_period_s();
  const auto periods = static_cast<long>(std::lround(config.duration_s / dt));
  LoopTrace trace;
  for (long i = 0; i < periods; ++i) {
    const double t = static_cast<double>(i) * dt;
    if (config.on_period) config.on_period(t, loop);
    const loop::LoopSample& out = streamed.step(i);
    trace.time_s.push_back(t + dt);
    trace.position_m.push_back(plant.state()[plant::kPistonPosition]);
    trace.demand_m.push_back(out.demand.position_m);
    trace.spool_demand_m.push_back(out.spool_command_m);
    trace.transfer_offset_m.push_back(out.transfer_offset_m);
  }
  return trace;
}

double largest_spool_step(const LoopTrace& trace, double from_s, double to_s) {
  double worst = 0.0;
  for (std::size_t i = 1; i < trace.time_s.size(); ++i) {
    if (trace.time_s[i] < from_s || trace.time_s[i] > to_s) continue;
    worst = std::max(worst, std::abs(trace.spool_demand_m[i] - trace.spool_demand_m[i - 1]));
  }
  return worst;
}

StepMetrics step_metrics(const LoopTrace& trace, double start_m, double amplitude_m) {
  return sim::step_metrics(trace.time_s, trace.position_m, 0.0, start_m, amplitude_m);
}

}  // namespace isa::control::testing
