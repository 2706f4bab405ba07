// Bit-identical comparison of sensor and backend frames, for the backend tests.
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>

#include "isa/plant/actuator_backend.hpp"

namespace isa::plant::testing {

inline std::uint64_t bits(double value) {
  return std::bit_cast<std::uint64_t>(value);
}

// Every field of the two sensor frames bit-identical (a NaN equals the same NaN).
inline ::testing::AssertionResult same_sensors(const SensorFrame& a, const SensorFrame& b) {
  const double da[] = {a.time_s,
                       a.piston_position_m,
                       a.spool_position_m,
                       a.force_N,
                       a.supply_pressure_Pa,
                       a.return_pressure_Pa,
                       a.chamber_pressure_1_Pa,
                       a.chamber_pressure_2_Pa,
                       a.motor_current_A};
  const double db[] = {b.time_s,
                       b.piston_position_m,
                       b.spool_position_m,
                       b.force_N,
                       b.supply_pressure_Pa,
                       b.return_pressure_Pa,
                       b.chamber_pressure_1_Pa,
                       b.chamber_pressure_2_Pa,
                       b.motor_current_A};
  for (int i = 0; i < 9; ++i) {
    if (bits(da[i]) != bits(db[i])) {
      return ::testing::AssertionFailure()
             << "field " << i << " differs: " << da[i] << " vs " << db[i];
    }
  }
  if (a.position_sample_count != b.position_sample_count || a.saturated != b.saturated) {
    return ::testing::AssertionFailure() << "sample count or saturation bits differ";
  }
  return ::testing::AssertionSuccess();
}

inline ::testing::AssertionResult same_frame(const BackendFrame& a, const BackendFrame& b) {
  if (a.receipt_ns != b.receipt_ns || a.device_sequence != b.device_sequence ||
      a.device_status != b.device_status || a.frames_lost != b.frames_lost) {
    return ::testing::AssertionFailure()
           << "receipt " << a.receipt_ns << " vs " << b.receipt_ns << ", sequence "
           << a.device_sequence << " vs " << b.device_sequence << ", status " << a.device_status
           << " vs " << b.device_status << ", lost " << a.frames_lost << " vs " << b.frames_lost;
  }
  return same_sensors(a.sensors, b.sensors);
}

}  // namespace isa::plant::testing
