#include "closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "isa/plant/simulated_plant.hpp"

namespace isa::control::testing {

Demand four_pole_step(double t, double start_m, double amplitude_m, double pole_hz) {
  if (t <= 0.0) return {start_m, 0.0, 0.0, 0.0};
  const double w = 2.0 * std::numbers::pi * pole_hz;
  const double x = w * t;
  const double decay = std::exp(-x);
  return {start_m + amplitude_m * (1.0 - decay * (1.0 + x + x * x / 2.0 + x * x * x / 6.0)),
          amplitude_m * w * decay * x * x * x / 6.0,
          amplitude_m * w * w * decay * (x * x / 2.0 - x * x * x / 6.0),
          amplitude_m * w * w * w * decay * (x - x * x + x * x * x / 6.0)};
}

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
  const auto& t = trace.time_s;
  const auto& y = trace.position_m;
  const auto fraction = [&](std::size_t i) { return (y[i] - start_m) / amplitude_m; };
  double t10 = NAN, t90 = NAN, settle = 0.0, peak = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double f = fraction(i);
    if (std::isnan(t10) && f >= 0.1) t10 = t[i];
    if (std::isnan(t90) && f >= 0.9) t90 = t[i];
    if (std::abs(f - 1.0) > 0.02) settle = t[i];
    peak = std::max(peak, f);
  }
  const double window_start = t.back() - 0.1;
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (t[i] < window_start) continue;
    lo = std::min(lo, y[i]);
    hi = std::max(hi, y[i]);
  }
  return {t90 - t10, settle, std::max(0.0, (peak - 1.0) * 100.0), hi - lo};
}

}  // namespace isa::control::testing
