// The one interface between a controller host and an actuator, real or simulated: apply a
// valve command, advance one control period, read the sensor frame. Nothing else of the
// plant is visible through it. All three calls are RT-safe in every implementation.
#pragma once

#include "isa/plant/sensor_frame.hpp"

namespace isa::plant {

class ActuatorBackend {
 public:
  virtual ~ActuatorBackend() = default;

  // Spool position demand x_sd [m] for the coming period; clamped to the spool range, and a
  // non-finite value is taken as valve null (0).
  virtual void apply_valve_command(double spool_demand_m) = 0;
  // Runs one control period (simulation: integrates it; hardware: exchanges one frame).
  virtual void advance() = 0;
  // The frame sampled at the end of the last period.
  virtual const SensorFrame& sensor_frame() const = 0;
  virtual double control_period_s() const = 0;
};

}  // namespace isa::plant
