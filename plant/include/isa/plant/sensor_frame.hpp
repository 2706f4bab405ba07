// The sensor frame: everything a controller ever sees of the actuator (Table 4). Produced by
// the simulated plant's sensor model or, later, by the hardware link.
#pragma once

#include <cstdint>

namespace isa::plant {

// Bit per channel, set when the reading sits at an end of its range (clipped, not wrapped).
enum SensorSaturation : std::uint32_t {
  kSaturatedPosition = 1u << 0,
  kSaturatedSpool = 1u << 1,
  kSaturatedForce = 1u << 2,
  kSaturatedSupplyPressure = 1u << 3,
  kSaturatedReturnPressure = 1u << 4,
  kSaturatedChamberPressure1 = 1u << 5,
  kSaturatedChamberPressure2 = 1u << 6,
  kSaturatedMotorCurrent = 1u << 7,
};

// The measured channels of a SensorFrame, in its order (the fault monitor checks them, the
// fault-injecting backend corrupts them).
enum class SensorChannel : std::uint8_t {
  kPosition,
  kSpool,
  kForce,
  kSupplyPressure,
  kReturnPressure,
  kChamberPressure1,
  kChamberPressure2,
};
inline constexpr int kSensorChannelCount = 7;

struct SensorFrame {
  double time_s = 0.0;                      // sample time on the plant's clock
  double piston_position_m = 0.0;           // absolute encoder, held between its samples
  std::uint32_t position_sample_count = 0;  // increments with each new encoder sample
  double spool_position_m = 0.0;            // Hall sensor
  double force_N = 0.0;                     // load cell, positive pushes the load (extension)
  double supply_pressure_Pa = 0.0;
  double return_pressure_Pa = 0.0;
  double chamber_pressure_1_Pa = 0.0;  // piston side
  double chamber_pressure_2_Pa = 0.0;  // annulus side
  double motor_current_A = 0.0;        // torque motor
  std::uint32_t saturated = 0;         // SensorSaturation bits
};

}  // namespace isa::plant
