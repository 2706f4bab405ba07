// The simulated ISA behind the ActuatorBackend interface: PlantModel integrated with RK4
// sub-steps inside each control period, the valve's transport delay, and the Table 4 sensor
// model. Deterministic: same parameters, seed and commands give the same frames.
//
// The true state and the disturbance inputs are for tests and tools only; a controller gets
// the SensorFrame and nothing else.
#pragma once

#include <cstdint>

#include "isa/plant/actuator_backend.hpp"
#include "isa/plant/plant_model.hpp"
#include "isa/plant/sensor_model.hpp"
#include "isa/plant/spool_dynamics.hpp"
#include "isa/plant/transport_delay.hpp"

namespace isa::plant {

class SimulatedPlant final : public ActuatorBackend {
 public:
  // Starts at rest at `initial_position_m` (negative: mid-stroke). Throws on invalid parameters.
  explicit SimulatedPlant(const PlantParams& params, double initial_position_m = -1.0);

  void apply_valve_command(double spool_demand_m) override;
  void advance() override;
  const SensorFrame& sensor_frame() const override { return frame_; }
  double control_period_s() const override { return period_s_; }

  // --- tests and tools only ---
  void set_external_force(double force_N) { inputs_.external_force_N = force_N; }
  void set_supply_pressure(double pressure_Pa) { inputs_.supply_pressure_Pa = pressure_Pa; }
  const StateVector& state() const { return state_; }
  void set_state(const StateVector& state);
  PlantSignals signals() const;
  double time_s() const { return static_cast<double>(period_) * period_s_; }
  std::uint64_t period_count() const { return period_; }
  const PlantModel& model() const { return model_; }

 private:
  void sample_sensors();

  PlantModel model_;
  SpoolDynamics spool_;  // built for half a sub-step (RK4 stage spacing)
  TransportDelay delay_;
  SensorModel sensors_;
  double period_s_;
  int substeps_;
  double command_m_ = 0.0;
  PlantInputs inputs_;
  StateVector state_;
  std::uint64_t period_ = 0;
  SensorFrame frame_;
};

}  // namespace isa::plant
