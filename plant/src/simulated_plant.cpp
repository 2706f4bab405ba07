#include "isa/plant/simulated_plant.hpp"

#include <algorithm>
#include <cmath>

#include "isa/plant/rk4.hpp"

namespace isa::plant {

SimulatedPlant::SimulatedPlant(const PlantParams& params, double initial_position_m)
    : model_(params),
      spool_(params.valve, 0.5 * params.integration.control_period_s / params.integration.substeps),
      delay_(params.valve.delay_s, params.integration.control_period_s,
             params.integration.substeps),
      sensors_(params.sensors, params.geometry.stroke_m, params.integration.control_period_s),
      period_s_(params.integration.control_period_s),
      period_ns_(std::max<std::int64_t>(1, std::llround(period_s_ * 1e9))),
      substeps_(params.integration.substeps) {
  const double start =
      initial_position_m >= 0.0 ? initial_position_m : 0.5 * params.geometry.stroke_m;
  state_ = model_.rest_state(start);
  inputs_.supply_pressure_Pa = params.fluid.supply_pressure_Pa;
  delay_.fill(0.0);
  sample_sensors();
}

void SimulatedPlant::apply_valve_command(double spool_demand_m) {
  const double range = model_.params().valve.spool_range_m;
  command_m_ = std::isfinite(spool_demand_m) ? std::clamp(spool_demand_m, -range, range) : 0.0;
}

void SimulatedPlant::advance() {
  delay_.push(command_m_);
  const double h = period_s_ / substeps_;
  for (int i = 0; i < substeps_; ++i) {
    inputs_.spool_demand_m = delay_.delayed(i);
    rk4_step(model_, spool_, state_, inputs_, h);
  }
  ++period_;
  sample_sensors();
}

BackendResult SimulatedPlant::activate() {
  origin_set_ = false;
  active_ = true;
  return BackendResult::kOk;
}

void SimulatedPlant::deactivate() {
  apply_valve_command(0.0);
  active_ = false;
}

ReadStatus SimulatedPlant::read(std::int64_t now_ns, BackendFrame& frame) {
  if (!active_) return ReadStatus::kLost;
  const auto periods = static_cast<std::int64_t>(period_);
  const bool first = !origin_set_;
  if (first) {
    origin_ns_ = now_ns - periods * period_ns_;
    origin_set_ = true;
  }
  // Whole periods only, in integers: exact however long it runs.
  const std::int64_t elapsed_ns = now_ns - origin_ns_;
  const std::uint64_t due =
      elapsed_ns > 0 ? static_cast<std::uint64_t>(elapsed_ns / period_ns_) : 0;
  while (period_ < due) advance();
  const bool fresh = first || period_ != last_read_period_;
  last_read_period_ = period_;
  frame.sensors = frame_;
  frame.receipt_ns = origin_ns_ + static_cast<std::int64_t>(period_) * period_ns_;
  frame.device_sequence = static_cast<std::uint32_t>(period_);
  frame.device_status = 0;
  frame.frames_lost = 0;
  return fresh ? ReadStatus::kFresh : ReadStatus::kStale;
}

void SimulatedPlant::set_state(const StateVector& state) {
  state_ = state;
  sample_sensors();
}

PlantSignals SimulatedPlant::signals() const {
  PlantSignals signals;
  model_.derivatives(state_, inputs_, &signals);
  return signals;
}

void SimulatedPlant::sample_sensors() {
  PlantSignals signals;
  model_.derivatives(state_, inputs_, &signals);
  const PlantParams& p = model_.params();
  // Torque motor current: assumed proportional to the commanded spool position (the pilot
  // stage's current leads the spool; the paper gives no current model).
  const double current = command_m_ / p.valve.spool_range_m * p.sensors.motor_current.max;
  const SensedQuantities q{state_[kPistonPosition],    state_[kSpoolPosition],
                           signals.rod_force_N,        inputs_.supply_pressure_Pa,
                           p.fluid.return_pressure_Pa, state_[kChamberPressure1],
                           state_[kChamberPressure2],  current};
  sensors_.sample(q, period_, time_s(), frame_);
}

}  // namespace isa::plant
