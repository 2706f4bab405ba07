// The simulated ISA behind the ActuatorBackend interface: PlantModel integrated with RK4
// sub-steps inside each control period, the valve's transport delay, and the Table 4 sensor
// model. Deterministic: same parameters, seed and commands give the same frames.
//
// As a backend: the first read() after activate() puts the plant's time 0 at that loop
// time; each read() integrates the whole periods up to its time with the command last
// written (a late wake-up is caught up here, so plant time stays exact) and returns the
// frame sampled at the end of them: kFresh if at least one period ran (or it is the first
// frame), else kStale. The frame's receipt time is the end of its period on the loop's clock,
// its device sequence the period count. The simulated device never loses a frame nor faults.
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

  // ActuatorBackend.
  BackendResult configure() override { return BackendResult::kOk; }
  BackendResult activate() override;
  void deactivate() override;
  std::string_view error() const override { return {}; }
  ReadStatus read(std::int64_t now_ns, BackendFrame& frame) override;
  void write(double spool_demand_m, std::int64_t) override { apply_valve_command(spool_demand_m); }
  double control_period_s() const override { return period_s_; }

  // --- the plant itself, one period at a time (plant tests, tools) ---
  // Clamped to the spool range; non-finite: null.
  void apply_valve_command(double spool_demand_m);
  // Integrates one control period with the command applied.
  void advance();
  // The frame sampled at the end of the last period.
  const SensorFrame& sensor_frame() const { return frame_; }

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
  // The period on the loop's clock, in whole nanoseconds as the loop counts it (a period of
  // 1/3000 s runs 333333.33 ns of plant time per 333333 ns of loop time: the two stay in step).
  std::int64_t period_ns_;
  int substeps_;
  double command_m_ = 0.0;
  PlantInputs inputs_;
  StateVector state_;
  std::uint64_t period_ = 0;
  SensorFrame frame_;
  // Backend clock: the loop time of plant time 0 (set by the first read after activate()).
  std::int64_t origin_ns_ = 0;
  bool origin_set_ = false;
  bool active_ = false;  // between activate() and deactivate(): reads give frames
  std::uint64_t last_read_period_ = 0;
};

}  // namespace isa::plant
