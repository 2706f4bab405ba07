// Table 4 sensors: range (clipping, never wrapping), resolution (1 um encoder, 12-bit ADCs),
// sample rate (position 1 kHz held between samples, everything else every control period),
// optional seeded Gaussian noise added before quantisation. "Ideal" turns all of that off:
// every channel exact at the control rate (still no velocity or acceleration channel).
// RT-safe.
#pragma once

#include <cstdint>
#include <random>

#include "isa/plant/parameters.hpp"
#include "isa/plant/sensor_frame.hpp"

namespace isa::plant {

// The physical quantities the sensors look at.
struct SensedQuantities {
  double piston_position_m;
  double spool_position_m;
  double rod_force_N;
  double supply_pressure_Pa;
  double return_pressure_Pa;
  double chamber_pressure_1_Pa;
  double chamber_pressure_2_Pa;
  double motor_current_A;
};

class SensorModel {
 public:
  SensorModel(const SensorParams& params, double stroke_m, double control_period_s);

  // Samples the quantities at control period `period` (0-based) taken at `time_s`.
  void sample(const SensedQuantities& q, std::uint64_t period, double time_s, SensorFrame& out);

 private:
  struct Reading {
    double value;
    bool saturated;
  };
  Reading adc(const AnalogChannelParams& channel, double value);
  Reading encoder(double position_m);
  double noise(double std_dev);

  SensorParams params_;
  double stroke_m_;
  std::uint64_t position_decimation_;
  std::mt19937_64 rng_;
};

}  // namespace isa::plant
